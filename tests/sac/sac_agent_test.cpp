// SAC as the training loop sees it: checkpoints that resume bit for bit, the replay contents
// (truncation bootstraps, unit-box actions), action bounds, and the registered presets.
#include <cmath>

#include <gtest/gtest.h>

#include "algos/sac/sac_agent.hpp"
#include "core/archive.hpp"
#include "envs/registry.hpp"
#include "train/algo_registry.hpp"

namespace rlrepro::algos {
namespace {

SacSettings small_settings() {
  SacSettings s;
  s.hidden = {16, 16};
  s.batch_size = 32;
  s.buffer_size = 500;  // wraps around during the test
  s.start_steps = 100;
  return s;
}

// Drives an agent through `steps` Pendulum steps from the env's current state, as the trainer
// does (random actions before start_steps, observe, update), and returns every action taken.
std::vector<double> drive(Agent& agent, Env& env, Vec& obs, int64_t& step, int steps, Rng& explore, Diagnostics& diag) {
  std::vector<double> actions;
  Vec action;
  for (int k = 0; k < steps; ++k) {
    if (step < agent.random_start_steps()) {
      action.resize(1);
      action[0] = explore.uniform(-2, 2);
    } else {
      agent.act(obs, action, true);
    }
    actions.push_back(action[0]);
    const StepResult r = env.step(action);
    agent.observe({obs, action, r.reward, r.obs, r.terminated, r.truncated});
    ++step;
    agent.update(step, diag);
    obs = (r.terminated || r.truncated) ? env.reset() : r.obs;
  }
  return actions;
}

void expect_resume_is_bit_identical(const SacSettings& s) {
  auto env_a = make_env("Pendulum-v1");
  auto agent_a = make_sac_agent(s, env_a->observation_space(), env_a->action_space(), 42);
  Diagnostics diag_a(agent_a->diagnostic_names());
  Rng explore(1);
  Vec obs = env_a->reset(7);
  int64_t step = 0;
  drive(*agent_a, *env_a, obs, step, 300, explore, diag_a);

  ArchiveWriter w;
  agent_a->save(w);
  const std::string env_state = env_a->save_state();
  const Vec obs_at_checkpoint = obs;
  const int64_t step_at_checkpoint = step;
  const Rng explore_at_checkpoint = explore;

  const auto continued = drive(*agent_a, *env_a, obs, step, 250, explore, diag_a);
  ArchiveWriter end_a;
  agent_a->save(end_a);

  // A fresh process: another agent built from the same seed, then the checkpoint loaded.
  auto env_b = make_env("Pendulum-v1");
  env_b->load_state(env_state);
  auto agent_b = make_sac_agent(s, env_b->observation_space(), env_b->action_space(), 42);
  agent_b->load(ArchiveReader::from_bytes(w.serialize(), "checkpoint"));
  Diagnostics diag_b(agent_b->diagnostic_names());
  Vec obs_b = obs_at_checkpoint;
  int64_t step_b = step_at_checkpoint;
  Rng explore_b = explore_at_checkpoint;
  const auto resumed = drive(*agent_b, *env_b, obs_b, step_b, 250, explore_b, diag_b);
  ArchiveWriter end_b;
  agent_b->save(end_b);

  ASSERT_EQ(resumed.size(), continued.size());
  for (size_t i = 0; i < resumed.size(); ++i) ASSERT_EQ(resumed[i], continued[i]) << "step " << i;
  EXPECT_TRUE(end_a.serialize() == end_b.serialize()) << "agent states differ after resuming";
}

TEST(SacAgent, CheckpointResumesBitIdenticallyV2) { expect_resume_is_bit_identical(small_settings()); }

TEST(SacAgent, CheckpointResumesBitIdenticallyV1) {
  SacSettings s = small_settings();
  s.variant = SacVariant::V1;
  s.auto_alpha = false;
  expect_resume_is_bit_identical(s);
}

TEST(SacAgent, CheckpointResumesBitIdenticallyWithPrioritizedReplay) {
  SacSettings s = small_settings();
  s.per = true;
  expect_resume_is_bit_identical(s);
}

TEST(SacAgent, TruncationIsStoredAsNonTerminalAndActionsInTheUnitBox) {
  auto env = make_env("Pendulum-v1");  // actions in [-2, 2]
  auto agent = make_sac_agent(small_settings(), env->observation_space(), env->action_space(), 1);
  Vec obs = Vec::Zero(3), next = Vec::Ones(3), action(1);
  action[0] = 2.0;
  agent->observe({obs, action, -1.0, next, false, true});  // time limit: bootstrap
  action[0] = -1.0;
  agent->observe({obs, action, -1.0, next, true, false});  // a real termination
  ArchiveWriter w;
  agent->save(w);
  const auto r = ArchiveReader::from_bytes(w.serialize(), "test");
  const auto terminated = r.get_vector<uint8_t>("agent.replay.terminated");
  ASSERT_EQ(terminated.size(), 2u);
  EXPECT_EQ(terminated[0], 0);
  EXPECT_EQ(terminated[1], 1);
  const auto stored = r.get_vector<float>("agent.replay.action");
  EXPECT_EQ(stored[0], 1.0f);   // 2 / scale 2
  EXPECT_EQ(stored[1], -0.5f);  // -1 / 2
}

TEST(SacAgent, ActionsLieInTheEnvBox) {
  auto env = make_env("Pendulum-v1");
  auto agent = make_sac_agent(small_settings(), env->observation_space(), env->action_space(), 3);
  Vec obs = env->reset(1), action;
  for (int k = 0; k < 50; ++k) {
    agent->act(obs, action, k % 2 == 0);
    ASSERT_EQ(action.size(), 1);
    EXPECT_LE(std::abs(action[0]), 2.0);
  }
}

TEST(SacAgent, PresetsAreRegisteredWithTheirDefaults) {
  const auto params = [](const std::string& name) { return find_algo(name).make_config()->params().to_json(); };
  const auto sac = params("sac");
  EXPECT_EQ(sac["variant"], "v2");
  EXPECT_EQ(sac["auto_alpha"], true);
  EXPECT_EQ(sac["lr"], 3e-4);
  EXPECT_EQ(sac["gamma"], 0.99);
  EXPECT_EQ(sac["batch_size"], 256);
  EXPECT_EQ(sac["buffer_size"], 1000000);
  EXPECT_EQ(sac["tau"], 0.005);
  EXPECT_EQ(sac["start_steps"], 10000);
  EXPECT_EQ(sac["hidden"], nlohmann::json::array({256, 256}));
  EXPECT_EQ(params("sac-v1")["variant"], "v1");
  EXPECT_EQ(params("sac-per")["per"], true);
}

TEST(SacAgent, BadSettingsNameTheKey) {
  auto env = make_env("Pendulum-v1");
  auto config = find_algo("sac").make_config();
  try {
    config->params().set("variant", "v3");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'variant' must be one of v2, v1"), std::string::npos) << e.what();
  }
  SacSettings s = small_settings();
  s.batch_size = 0;
  try {
    make_sac_agent(s, env->observation_space(), env->action_space(), 1);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'batch_size'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(config->params().set("no_such_key", "1"), Error);
  EXPECT_THROW(config->params().set("batch_size", "many"), Error);
}

}  // namespace
}  // namespace rlrepro::algos
