// The DQN agent around its update: epsilon schedule, the hard target-update period, replay flags
// for terminal vs truncated steps, budget scaling, parameter errors, no allocation once warm, and a
// bit-identical resume through the training loop.
#include "algos/dqn/dqn_agent.hpp"

#include <unistd.h>

#include <filesystem>

#include <gtest/gtest.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "tests/support/heap_counter.hpp"
#include "train/trainer.hpp"

namespace rlrepro::algos {
namespace {

namespace fs = std::filesystem;

const Space kObs4 = Space::box(std::vector<int>{4}, -10.0, 10.0);
const Space kTwoActions = Space::discrete(2);

// Feeds the agent `steps` synthetic transitions (random obs, alternating actions) and calls update
// after each, as the training loop does. `each` runs after every update with the step number.
template <typename Each>
void drive(DqnAgent& agent, int64_t first, int64_t steps, uint64_t seed, Each each) {
  Rng rng(seed);
  Vec obs(4), next(4), action(1);
  Diagnostics diag(agent.diagnostic_names());
  for (int64_t t = first; t < first + steps; ++t) {
    for (int i = 0; i < 4; ++i) obs(i) = rng.normal(), next(i) = rng.normal();
    action(0) = static_cast<double>(t % 2);
    agent.observe({obs, action, rng.normal(), next, t % 5 == 4, t % 7 == 6});
    agent.update(t + 1, diag);
    each(t + 1);
  }
}

// A small agent that learns from the fourth transition: Adam, epsilon decaying from step 0 and greedy
// evaluation, set here rather than inherited from the library's (Nature DQN) defaults.
DqnSettings small_settings() {
  DqnSettings s;
  s.optimizer = "adam";
  s.eps_decay_start = 0;
  s.eval_epsilon = 0.0;
  s.hidden = {8};
  s.batch_size = 4;
  s.buffer_size = 100;
  s.learning_starts = 4;
  s.train_every = 1;
  s.lr = 1e-2;
  s.heldout_states = 5;
  return s;
}

TEST(DqnEpsilon, LinearScheduleValues) {
  // Closed form: 1 until decay_start, then 1 + (t - start)/steps * (0.1 - 1), then 0.1.
  const EpsilonSchedule paper{1.0, 0.1, 0, 1000000};
  EXPECT_DOUBLE_EQ(paper(0), 1.0);
  EXPECT_DOUBLE_EQ(paper(250000), 0.775);
  EXPECT_DOUBLE_EQ(paper(500000), 0.55);
  EXPECT_DOUBLE_EQ(paper(1000000), 0.1);
  EXPECT_DOUBLE_EQ(paper(5000000), 0.1);
  const EpsilonSchedule minatar{1.0, 0.1, 5000, 100000};  // decays over t - replay start
  EXPECT_DOUBLE_EQ(minatar(4999), 1.0);
  EXPECT_DOUBLE_EQ(minatar(5000), 1.0);
  EXPECT_DOUBLE_EQ(minatar(55000), 0.55);
  EXPECT_DOUBLE_EQ(minatar(105000), 0.1);
  const EpsilonSchedule none{1.0, 0.04, 0, 0};
  EXPECT_DOUBLE_EQ(none(1), 0.04);
}

TEST(DqnEpsilon, AgentFollowsTheScheduleInObservedSteps) {
  DqnSettings s = small_settings();
  s.eps_decay_steps = 40;
  s.eps_end = 0.2;
  DqnAgent agent(s, kObs4, kTwoActions, 3);
  EXPECT_DOUBLE_EQ(agent.epsilon(), 1.0);
  drive(agent, 0, 10, 1, [](int64_t) {});
  EXPECT_DOUBLE_EQ(agent.epsilon(), 1.0 - 10.0 / 40.0 * 0.8);
  drive(agent, 10, 40, 1, [](int64_t) {});
  EXPECT_DOUBLE_EQ(agent.epsilon(), 0.2);
}

TEST(DqnEpsilon, GreedyEvaluationAndFullyRandomExploration) {
  DqnSettings s = small_settings();
  s.eps_start = s.eps_end = 1.0;
  DqnAgent agent(s, kObs4, kTwoActions, 3);
  Vec obs = Vec::Constant(4, 0.3), action;
  // Greedy: the argmax of the online net's Q-values, every time.
  nn::Mat<float> x = obs.cast<float>();
  auto pass = agent.core().online().make_pass(1);
  Eigen::Index best = 0;
  agent.core().online().forward(x, pass).col(0).maxCoeff(&best);
  for (int i = 0; i < 20; ++i) {
    agent.act(obs, action, false);
    EXPECT_EQ(action(0), static_cast<double>(best));
  }
  // epsilon 1: uniform over both actions (400 draws: each count within 5 sd of 200).
  int ones = 0;
  for (int i = 0; i < 400; ++i) {
    agent.act(obs, action, true);
    ones += action(0) == 1.0;
  }
  EXPECT_GT(ones, 200 - 50);
  EXPECT_LT(ones, 200 + 50);
}

TEST(DqnTarget, HardUpdateEveryCStepsAndFrozenBetween) {
  DqnSettings s = small_settings();
  s.target_update_every = 7;
  DqnAgent agent(s, kObs4, kTwoActions, 5);
  Eigen::VectorXf last_copy = agent.core().online().net().params();
  int copies = 0, frozen_checks = 0;
  drive(agent, 0, 30, 2, [&](int64_t t) {
    const auto& online = agent.core().online().net().params();
    const auto& target = agent.core().target().net().params();
    if (t % 7 == 0) {
      EXPECT_EQ(target, online) << "step " << t;
      last_copy = online;
      ++copies;
    } else {
      EXPECT_EQ(target, last_copy) << "step " << t;
      if (t > s.learning_starts) {
        EXPECT_NE(target, online) << "online net should have moved since the copy, step " << t;
        ++frozen_checks;
      }
    }
  });
  EXPECT_EQ(copies, 4);
  EXPECT_EQ(agent.target_syncs(), 4);
  EXPECT_GT(frozen_checks, 15);
  EXPECT_EQ(agent.core().updates(), 30 - s.learning_starts + 1);  // steps 4..30, one update each
}

TEST(DqnReplay, TerminalIsStoredTruncatedIsNot) {
  DqnAgent agent(small_settings(), kObs4, kTwoActions, 5);
  drive(agent, 0, 14, 2, [](int64_t) {});
  // drive(): terminated at t % 5 == 4, truncated at t % 7 == 6; only terminated stops bootstrapping.
  for (size_t t = 0; t < 14; ++t) EXPECT_EQ(agent.replay().terminated(t), t % 5 == 4) << "slot " << t;
  EXPECT_FALSE(agent.replay().terminated(6));  // truncated only
  EXPECT_FALSE(agent.replay().terminated(13));
}

TEST(DqnSettingsTest, PlainNamesDefaultToNatureDqn) {
  // Mnih et al. 2015, Extended Data Table 1, and the released code (deepmind/dqn): minibatch 32,
  // replay memory 1,000,000, target update 10,000 (agent steps in the code), discount 0.99, update
  // frequency 4, RMSProp learning rate 0.00025 with squared gradient momentum 0.95 and min squared
  // gradient 0.01, epsilon 1 -> 0.1 over 1,000,000 frames starting at the replay start size 50,000,
  // which is also when learning starts; evaluation at epsilon 0.05.
  for (const char* name : {"dqn", "ddqn", "dueling", "d3qn"}) {
    SCOPED_TRACE(name);
    TrainSpec spec;
    spec.algo = name;
    spec.env = "CartPole-v1";
    const nlohmann::json p = resolved_algo_params(spec);
    EXPECT_EQ(p.at("batch_size"), 32);
    EXPECT_EQ(p.at("buffer_size"), 1000000);
    EXPECT_EQ(p.at("target_update_every"), 10000);
    EXPECT_DOUBLE_EQ(p.at("gamma").get<double>(), 0.99);
    EXPECT_EQ(p.at("train_every"), 4);
    EXPECT_EQ(p.at("optimizer"), "rmsprop");
    EXPECT_DOUBLE_EQ(p.at("lr").get<double>(), 2.5e-4);
    EXPECT_DOUBLE_EQ(p.at("rmsprop_alpha").get<double>(), 0.95);
    EXPECT_DOUBLE_EQ(p.at("rmsprop_eps").get<double>(), 0.01);
    EXPECT_EQ(p.at("rmsprop_centered"), true);
    EXPECT_DOUBLE_EQ(p.at("rmsprop_momentum").get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(p.at("eps_start").get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(p.at("eps_end").get<double>(), 0.1);
    EXPECT_EQ(p.at("eps_decay_steps"), 1000000);
    EXPECT_EQ(p.at("eps_decay_start"), 50000);
    EXPECT_EQ(p.at("learning_starts"), 50000);
    EXPECT_DOUBLE_EQ(p.at("eval_epsilon").get<double>(), 0.05);
    EXPECT_DOUBLE_EQ(p.at("smooth_l1_beta").get<double>(), 1.0);  // error clipped to [-1, 1]
    EXPECT_DOUBLE_EQ(p.at("max_grad_norm").get<double>(), 0.0);
  }
}

TEST(DqnSettingsTest, BudgetScaleScalesExactlyTheScheduleLengths) {
  DqnSettings s = nature_dqn_settings();
  s.budget_scale = 0.01;
  const DqnSettings e = s.scaled();
  EXPECT_EQ(e.buffer_size, 10000);
  EXPECT_EQ(e.learning_starts, 500);
  EXPECT_EQ(e.target_update_every, 100);
  EXPECT_EQ(e.eps_decay_steps, 10000);
  EXPECT_EQ(e.random_start_steps, 0);
  EXPECT_EQ(e.eps_decay_start, 500);
  EXPECT_EQ(e.batch_size, 32);
  EXPECT_EQ(e.train_every, 4);
  EXPECT_EQ(e.gradient_steps, 1);
  EXPECT_DOUBLE_EQ(e.lr, 2.5e-4);
  EXPECT_DOUBLE_EQ(e.gamma, 0.99);
  DqnSettings m = minatar_dqn_settings();
  m.budget_scale = 0.1;
  EXPECT_EQ(m.scaled().eps_decay_start, 500);
  EXPECT_EQ(m.scaled().random_start_steps, 500);
  m.budget_scale = 1e-6;
  EXPECT_EQ(m.scaled().target_update_every, 1);  // a period never drops to zero
  EXPECT_EQ(m.scaled().buffer_size, 1);
}

TEST(DqnSettingsTest, BadValuesNameTheKey) {
  DqnConfig config("dqn", nature_dqn_settings());
  config.params().set("train_every", "0");
  try {
    make_dqn_agent(config.settings, kObs4, kTwoActions, 1);
    FAIL() << "train_every = 0 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("train_every"), std::string::npos) << e.what();
  }
  EXPECT_THROW(config.params().set("no_such_key", "1"), Error);
  EXPECT_THROW(make_dqn_agent(nature_dqn_settings(), kObs4, Space::box(std::vector<int>{1}, -1, 1), 1), Error);
}

TEST(DqnHeldout, FirstStatesKeptAndMeanMaxQComputedFromThem) {
  DqnSettings s = small_settings();
  DqnAgent agent(s, kObs4, kTwoActions, 9);
  drive(agent, 0, 3, 4, [](int64_t) {});
  EXPECT_TRUE(std::isnan(agent.heldout_max_q())) << "not all 5 states collected yet";
  drive(agent, 3, 20, 4, [](int64_t) {});
  // Independent computation: regenerate drive()'s observations (each call restarts its generator,
  // so the five held-out states are draws 0, 1, 2 of the first call and 0, 1 of the second) and
  // evaluate them one at a time.
  std::vector<nn::Mat<float>> draws;
  Rng rng(4);
  for (int t = 0; t < 3; ++t) {
    nn::Mat<float> x(4, 1);
    for (int i = 0; i < 4; ++i) x(i, 0) = static_cast<float>(rng.normal()), rng.normal();
    rng.normal();  // the reward draw
    draws.push_back(x);
  }
  auto pass = agent.core().online().make_pass(1);
  double sum = 0;
  for (int k : {0, 1, 2, 0, 1}) sum += agent.core().online().forward(draws[k], pass).col(0).maxCoeff();
  EXPECT_NEAR(agent.heldout_max_q(), sum / 5, 1e-5);
}

TEST(DqnNoAlloc, UpdateAndActAllocateNothingOnceWarm) {
  for (bool dueling : {false, true}) {
    DqnSettings s = small_settings();
    s.double_q = true;
    s.dueling = dueling;
    s.hidden = {64, 64};
    s.batch_size = 32;
    s.learning_starts = 32;
    DqnAgent agent(s, kObs4, kTwoActions, 5);
    drive(agent, 0, 40, 2, [](int64_t) {});  // warm: replay past a batch, updates running
    Diagnostics diag(agent.diagnostic_names());
    Vec obs = Vec::Constant(4, 0.1), next = Vec::Constant(4, 0.2), action(1);
    action(0) = 1;
    const Transition tr{obs, action, 1.0, next, false, false};
    testing::start_counting_allocations();
    std::vector<int>* control = new std::vector<int>(16);  // positive control: the counter is live
    const long seen = testing::stop_counting_allocations();
    delete control;
    ASSERT_GE(seen, 2);
    testing::start_counting_allocations();
    for (int64_t t = 41; t < 61; ++t) {
      agent.act(obs, action, true);
      agent.observe(tr);
      agent.update(t, diag);
    }
    agent.evaluation_diagnostics(diag);
    const long n = testing::stop_counting_allocations();
    EXPECT_EQ(n, 0) << (dueling ? "dueling" : "plain");
    EXPECT_EQ(agent.core().updates(), 40 - 32 + 1 + 20);
  }
}

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("rlrepro_dqn_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

TEST(DqnResume, KilledAndResumedRunMatchesUninterruptedBitForBit) {
  TrainSpec spec;
  spec.algo = "d3qn";
  spec.env = "CartPole-v1";
  spec.seed = 3;
  spec.steps = 2000;
  spec.eval_every = 500;
  spec.eval_episodes = 2;
  spec.checkpoint_every = 650;  // mid-episode, between evaluations, mid-way in the epsilon decay
  spec.overrides = {"hidden=16", "budget_scale=0.001", "learning_starts=100", "eval_epsilon=0.05"};
  TrainOptions quiet;
  quiet.progress = ProgressMode::Quiet;
  const fs::path full = fresh_dir("full"), cut = fresh_dir("cut");
  ASSERT_EQ(train(spec, full, quiet).status, "complete");
  TrainOptions stop = quiet;
  stop.stop_after_checkpoint_at = 1300;
  ASSERT_EQ(train(spec, cut, stop).status, "interrupted");
  TrainOptions resume = quiet;
  resume.resume = true;
  ASSERT_EQ(train(spec, cut, resume).status, "complete");
  const std::string curve = read_file(full / "curve.csv");
  EXPECT_EQ(curve, read_file(cut / "curve.csv"));
  EXPECT_NE(curve.find("heldout_max_q"), std::string::npos);
}

}  // namespace
}  // namespace rlrepro::algos
