// A paper's own hyperparameters live in its reference file, not in the library's defaults (the
// registry names keep their algorithms' authors' values). These tests resolve the D3QN/PPO/SAC
// study's groups at its full budget, as `replicate` would, and compare every setting its appendix
// states with the value read off the paper's text (Appendix A.1 for the DQN family, A.2 for PPO;
// each expectation quotes it). A group that stopped setting one of them would silently inherit
// the library default (Nature DQN, Stable-Baselines3 PPO), which differs in each value checked here
// that the test marks "differs".
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "replicate/engine.hpp"
#include "replicate/reference.hpp"
#include "replicate/run_grid.hpp"
#include "train/trainer.hpp"

namespace rp = rlrepro::replicate;
namespace fs = std::filesystem;

namespace {

nlohmann::json resolved_group(const std::string& group) {
  const fs::path source = rp::locate_source_dir();
  const rp::Reference ref = rp::load_reference(source / "reference" / "d3qn-sac-per.toml");
  const rp::GridPlan plan = rp::expand_grid(ref, "full", fs::temp_directory_path() / "rlrepro_paper_groups_runs");
  for (const rp::PlannedRun& run : plan.runs)
    if (run.group == group) return rlrepro::resolved_algo_params(run.spec);
  ADD_FAILURE() << "group " << group << " is not in the full grid";
  return {};
}

}  // namespace

TEST(PaperGroups, TheD3qnStudysDqnGroupsResolveToItsAppendixA1) {
  for (const std::string group : {"dqn", "ddqn", "dueling", "d3qn"}) {
    SCOPED_TRACE(group);
    const nlohmann::json p = resolved_group(group);
    EXPECT_EQ(p.at("optimizer"), "adam");              // "The Adam optimizer is adopted" (differs)
    EXPECT_DOUBLE_EQ(p.at("lr").get<double>(), 6.25e-5);  // "learning rate is set as 6.25e-5" (differs)
    EXPECT_DOUBLE_EQ(p.at("gamma").get<double>(), 0.99);  // "discounted factor gamma is set as 0.99"
    EXPECT_EQ(p.at("batch_size"), 32);                  // "the batch size is 32"
    EXPECT_DOUBLE_EQ(p.at("smooth_l1_beta").get<double>(), 1.0);  // "smooth L1 loss" (torch's beta)
    EXPECT_EQ(p.at("buffer_size"), 200000);             // "size of the replay buffer is 200,000" (differs)
    EXPECT_EQ(p.at("learning_starts"), 500);            // "starts when the replay buffer owns 500" (differs)
    EXPECT_EQ(p.at("train_every"), 4);                  // "one batch after every 4 environment steps"
    EXPECT_EQ(p.at("gradient_steps"), 1);
    EXPECT_EQ(p.at("target_update_every"), 10000);      // "update the target network for every 10,000 steps"
    EXPECT_DOUBLE_EQ(p.at("eps_start").get<double>(), 1.0);  // "initialized as 1.0"
    EXPECT_DOUBLE_EQ(p.at("eps_end").get<double>(), 0.1);    // "linearly drop to 0.1"
    EXPECT_EQ(p.at("eps_decay_start"), 0);              // from the first step (differs)
    EXPECT_EQ(p.at("eps_decay_steps"), 1000000);        // "after 1,000,000 steps"
    EXPECT_EQ(p.at("random_start_steps"), 0);
    EXPECT_DOUBLE_EQ(p.at("eval_epsilon").get<double>(), 0.0);  // "we greedily rollout 10 episodes" (differs)
    EXPECT_DOUBLE_EQ(p.at("budget_scale").get<double>(), 1.0);  // full budget: the paper's own schedule
    EXPECT_EQ(p.at("double_q"), group == "ddqn" || group == "d3qn");
    EXPECT_EQ(p.at("dueling"), group == "dueling" || group == "d3qn");
  }
}

TEST(PaperGroups, TheD3qnStudysPpoGroupResolvesToItsAppendixA2) {
  const nlohmann::json p = resolved_group("ppo");
  EXPECT_EQ(p.at("hidden"), nlohmann::json::array({256, 256}));  // "hidden_size=256", fc1, fc2 (differs)
  EXPECT_EQ(p.at("activation"), "tanh");               // "The activation function is Tanh"
  EXPECT_EQ(p.at("init"), "pytorch");                  // plain nn.Linear layers (differs)
  EXPECT_DOUBLE_EQ(p.at("log_std_init").get<double>(), 0.0);  // nn.Parameter(torch.zeros(1, action_dim))
  EXPECT_EQ(p.at("n_steps"), 2048);                    // "10 epochs after every 2048 steps"
  EXPECT_EQ(p.at("n_epochs"), 10);
  EXPECT_EQ(p.at("batch_size"), 64);                   // "the batch size is 64"
  EXPECT_DOUBLE_EQ(p.at("lr").get<double>(), 3e-4);    // "learning rate is set as 3e-4"
  EXPECT_DOUBLE_EQ(p.at("adam_eps").get<double>(), 1e-8);  // "The Adam optimizer": torch's default (differs)
  EXPECT_DOUBLE_EQ(p.at("gamma").get<double>(), 0.95);  // "discounted factor gamma is set as 0.95" (differs)
  EXPECT_DOUBLE_EQ(p.at("gae_lambda").get<double>(), 0.95);  // "lambda for GAE is set as 0.95"
  EXPECT_DOUBLE_EQ(p.at("clip_range").get<double>(), 0.2);   // "clipping ratio epsilon ... 0.2"
  EXPECT_DOUBLE_EQ(p.at("ent_coef").get<double>(), 0.1);     // "coefficient of entropy is 0.1" (differs)
  EXPECT_DOUBLE_EQ(p.at("vf_coef").get<double>(), 1.0);      // its own MSE critic loss (differs)
  EXPECT_DOUBLE_EQ(p.at("max_grad_norm").get<double>(), 0.0);  // no clipping named (differs)
  EXPECT_EQ(p.at("normalize_obs"), false);             // no normalisation named (differs)
  EXPECT_EQ(p.at("normalize_reward"), false);          // (differs)
}
