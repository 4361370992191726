// The PPO agent's rollout: advantages come from compute_gae (the analytic check's implementation)
// with V(true final observation) at a truncation; a checkpoint taken mid-rollout resumes
// bit-identically, both for the agent alone and through the training loop.
#include "algos/ppo/ppo_agent.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <span>
#include <sstream>

#include <gtest/gtest.h>

#include "algos/gae.hpp"
#include "core/atomic_file.hpp"
#include "envs/registry.hpp"
#include "train/trainer.hpp"

namespace rlrepro::algos {
namespace {

Space box(int d, double lo, double hi) { return Space::box(std::vector<int>{d}, lo, hi); }

PpoSettings small_settings() {
  PpoSettings s;
  s.n_steps = 8;
  s.batch_size = 4;
  s.n_epochs = 2;
  s.hidden = {8, 8};
  return s;
}

Eigen::Map<const nn::Mat<float>> column(const nn::Vec<float>& v) { return {v.data(), v.size(), 1}; }

TEST(PpoAgent, AdvantagesAreComputeGaeWithTheTruncationBootstrap) {
  PpoSettings s = small_settings();
  s.normalize_reward = false;
  PpoAgent agent(s, box(3, -INFINITY, INFINITY), box(1, -2, 2), 7);
  // Steps 0..7: a truncation at step 2 (its final observation differs from the next reset
  // observation), a termination at step 5, and the rollout ends mid-episode after step 7.
  Rng rng(3);
  auto random_obs = [&] {
    Vec o(3);
    for (int i = 0; i < 3; ++i) o[i] = rng.normal();
    return o;
  };
  Vec obs = random_obs(), action;
  float v_final_truncated = 0, v_after_last = 0;
  nn::Vec<float> scratch(3);
  for (int t = 0; t < 8; ++t) {
    agent.act(obs, action, true);
    const bool truncated = t == 2, terminated = t == 5;
    const Vec next = random_obs();
    agent.observe({obs, action, 0.5 * t - 1.0, next, terminated, truncated});
    // The networks do not change during a rollout, so V(next) now is what GAE must use.
    agent.normalized(next, scratch);
    if (t == 2) v_final_truncated = agent.core().value(column(scratch));
    if (t == 7) v_after_last = agent.core().value(column(scratch));
    Diagnostics diag(agent.diagnostic_names());
    if (t < 7) agent.update(t + 1, diag);  // not full yet: nothing happens
    obs = (truncated || terminated) ? random_obs() : next;  // reset observation after an episode end
  }
  const RolloutBuffer<float>& ro = agent.rollout();
  ASSERT_TRUE(ro.full());
  std::vector<float> next_values(8);
  for (int t = 0; t < 8; ++t) next_values[t] = t + 1 < 8 ? ro.values[t + 1] : v_after_last;
  next_values[2] = v_final_truncated;
  next_values[5] = 0;  // ignored at a termination
  EXPECT_NE(v_final_truncated, ro.values[3]) << "the test needs V(final obs) != V(reset obs) to tell them apart";
  std::vector<float> adv(8), ret(8);
  const std::span<const float> r(ro.rewards.data(), 8), v(ro.values.data(), 8);
  compute_gae<float>(r, v, next_values, std::span<const uint8_t>(ro.terminated.data(), 8),
                     std::span<const uint8_t>(ro.truncated.data(), 8), float(s.gamma), float(s.gae_lambda), adv, ret);
  EXPECT_EQ(ro.truncated[2], 1);
  EXPECT_EQ(ro.terminated[5], 1);
  EXPECT_FLOAT_EQ(ro.rewards[3], 0.5f);  // raw rewards kept (normalize_reward = false)

  Diagnostics diag(agent.diagnostic_names());
  agent.update(8, diag);
  EXPECT_EQ(agent.updates(), 1);
  for (int t = 0; t < 8; ++t) {
    EXPECT_EQ(ro.advantages[t], adv[t]) << "step " << t;
    EXPECT_EQ(ro.returns[t], ret[t]) << "step " << t;
  }
  EXPECT_EQ(ro.size(), 0);  // the next rollout starts empty
}

// Runs `steps` env steps of `agent` on `env` from `obs`, appending every action taken.
void run(Agent& agent, Env& env, Vec& obs, int steps, std::vector<Vec>& actions) {
  Diagnostics diag(agent.diagnostic_names());
  Vec action;
  for (int i = 0; i < steps; ++i) {
    agent.act(obs, action, true);
    const StepResult r = env.step(action);
    agent.observe({obs, action, r.reward, r.obs, r.terminated, r.truncated});
    agent.update(0, diag);
    actions.push_back(action);
    obs = (r.terminated || r.truncated) ? env.reset() : r.obs;
  }
}

void expect_resume_identical(const std::string& env_name) {
  PpoSettings s = small_settings();
  s.n_steps = 64;
  s.batch_size = 16;
  const auto env_a = make_env(env_name);
  const auto env_b = make_env(env_name);
  PpoAgent a(s, env_a->observation_space(), env_a->action_space(), 21);
  Vec obs = env_a->reset(5);
  std::vector<Vec> first, cont_a, cont_b;
  run(a, *env_a, obs, 100, first);  // one update at 64, then 36 steps into the next rollout
  ASSERT_EQ(a.updates(), 1);
  ArchiveWriter w;
  a.save(w);
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "checkpoint");
  env_b->load_state(env_a->save_state());
  Vec obs_b = obs;
  PpoAgent b(s, env_b->observation_space(), env_b->action_space(), 999);  // another seed: all must come from the file
  b.load(r);
  run(a, *env_a, obs, 150, cont_a);  // two more updates
  run(b, *env_b, obs_b, 150, cont_b);
  ASSERT_EQ(a.updates(), 3);
  ASSERT_EQ(b.updates(), 3);
  for (size_t i = 0; i < cont_a.size(); ++i) ASSERT_EQ(cont_a[i], cont_b[i]) << env_name << " step " << i;
  EXPECT_EQ(a.core().policy_net().params(), b.core().policy_net().params());
  EXPECT_EQ(a.core().value_net().params(), b.core().value_net().params());
  EXPECT_EQ(a.core().log_std(), b.core().log_std());
  EXPECT_EQ(a.obs_stats().mean(), b.obs_stats().mean());
}

TEST(PpoAgent, CheckpointMidRolloutResumesBitIdenticallyBox) { expect_resume_identical("Pendulum-v1"); }
TEST(PpoAgent, CheckpointMidRolloutResumesBitIdenticallyDiscrete) { expect_resume_identical("CartPole-v1"); }

// Trains `spec` whole and again stopped at the checkpoint at step 600 and resumed; returns both curves.
std::pair<std::string, std::string> full_and_resumed_curves(const TrainSpec& spec, const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path root = fs::temp_directory_path() / ("rlrepro_ppo_test_" + std::to_string(::getpid()) + tag);
  fs::remove_all(root);
  TrainOptions quiet;
  quiet.progress = ProgressMode::Quiet;
  const TrainResult full = train(spec, root / "full", quiet);
  EXPECT_EQ(full.status, "complete") << full.message;
  TrainOptions stop = quiet;
  stop.stop_after_checkpoint_at = 600;
  EXPECT_EQ(train(spec, root / "cut", stop).status, "interrupted");
  TrainOptions resume = quiet;
  resume.resume = true;
  EXPECT_EQ(train(spec, root / "cut", resume).status, "complete");
  std::pair<std::string, std::string> curves{read_file(root / "full" / "curve.csv"), read_file(root / "cut" / "curve.csv")};
  fs::remove_all(root);
  return curves;
}

TrainSpec resume_spec() {
  TrainSpec spec;
  spec.algo = "ppo";
  spec.env = "Pendulum-v1";
  spec.seed = 4;
  spec.steps = 1200;
  spec.eval_every = 400;
  spec.eval_episodes = 1;
  spec.checkpoint_every = 300;  // mid-rollout (n_steps 256) and mid-episode (200 steps)
  spec.overrides = {"n_steps=256", "batch_size=64", "n_epochs=2"};
  return spec;
}

TEST(PpoAgent, TrainerResumeMidRolloutGivesTheSameCurve) {
  const auto [full, resumed] = full_and_resumed_curves(resume_spec(), "mean");
  EXPECT_EQ(full, resumed);
}

// Sampled evaluation draws from its own checkpointed stream: a resumed run evaluates the same
// samples, and training (its losses, hence every later parameter) is that of the mean-action run.
TEST(PpoAgent, SampledEvaluationResumesBitIdenticallyAndLeavesTrainingAsItWas) {
  TrainSpec sampled = resume_spec();
  sampled.overrides.push_back("eval_sample=true");
  const auto [full, resumed] = full_and_resumed_curves(sampled, "sampled");
  EXPECT_EQ(full, resumed);
  const auto [mean_curve, unused] = full_and_resumed_curves(resume_spec(), "mean2");
  const auto column = [](const std::string& csv, const std::string& name) {
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    std::stringstream hs(line);
    for (std::string c; std::getline(hs, c, ',');) header.push_back(c);
    const size_t at = static_cast<size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    EXPECT_LT(at, header.size()) << "no column " << name << " in " << line;
    std::vector<std::string> values;
    while (std::getline(in, line)) {
      std::stringstream ls(line);
      std::string c;
      for (size_t i = 0; i <= at && std::getline(ls, c, ','); ++i) {}
      values.push_back(c);
    }
    return values;
  };
  EXPECT_EQ(column(full, "loss"), column(mean_curve, "loss"));
  EXPECT_EQ(column(full, "policy_loss"), column(mean_curve, "policy_loss"));
  EXPECT_NE(column(full, "eval_return_mean"), column(mean_curve, "eval_return_mean"));
}

// The sampled evaluation action is a draw from the policy: at a fixed observation its mean is the
// mean action and its variance exp(2 log_std) = 1 (log_std_init 0), within 5 standard errors over
// 4000 draws (the box [-10, 10] clips none in practice).
TEST(PpoAgent, SampledEvaluationDrawsFromThePolicy) {
  PpoSettings s = small_settings();
  PpoSettings sampled = s;
  sampled.eval_sample = true;
  PpoAgent mean_agent(s, box(3, -1, 1), box(2, -10, 10), 7);
  PpoAgent sample_agent(sampled, box(3, -1, 1), box(2, -10, 10), 7);
  const Vec obs = (Vec(3) << 0.3, -0.2, 0.5).finished();
  Vec mean_action, a;
  mean_agent.act(obs, mean_action, false);
  const int n = 4000;
  Eigen::Vector2d sum = Eigen::Vector2d::Zero(), sq = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    sample_agent.act(obs, a, false);
    sum += a;
    sq += a.cwiseProduct(a);
  }
  const Eigen::Vector2d m = sum / n;
  const Eigen::Vector2d var = (sq - n * m.cwiseProduct(m)) / (n - 1);
  for (int d = 0; d < 2; ++d) {
    EXPECT_NEAR(m[d], mean_action[d], 5.0 / std::sqrt(double(n))) << "dimension " << d;
    EXPECT_NEAR(var[d], 1.0, 5.0 * std::sqrt(2.0 / (n - 1))) << "dimension " << d;
  }
  // The mean-action agent's evaluation is the same action every time.
  mean_agent.act(obs, a, false);
  EXPECT_EQ(a, mean_action);
}

TEST(PpoAgent, ObserveWithoutActIsAnError) {
  PpoAgent agent(small_settings(), box(3, -1, 1), box(1, -1, 1), 1);
  Vec o = Vec::Zero(3), a = Vec::Zero(1);
  EXPECT_THROW(agent.observe({o, a, 0.0, o, false, false}), Error);
}

TEST(PpoSettings, BadValuesNameTheKey) {
  PpoSettings s;
  s.batch_size = 5000;
  try {
    s.validate();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("batch_size"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlrepro::algos
