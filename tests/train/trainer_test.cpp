// The training loop's contract, exercised with the random agent on Pendulum-v1 (fast, and its
// env state and RNGs are all that a resume must restore).
#include "train/trainer.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "train/training_loop.hpp"

namespace rlrepro {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("rlrepro_train_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

TrainSpec small_spec() {
  TrainSpec s;
  s.algo = "random";
  s.env = "Pendulum-v1";
  s.seed = 5;
  s.steps = 3000;
  s.eval_every = 1000;
  s.eval_episodes = 2;
  s.checkpoint_every = 1000;
  return s;
}

TrainOptions quiet() {
  TrainOptions o;
  o.progress = ProgressMode::Quiet;
  return o;
}

std::vector<std::string> lines(const fs::path& p) {
  std::vector<std::string> out;
  std::istringstream in(read_file(p));
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Trainer, WritesCurveConfigAndFinal) {
  const fs::path dir = fresh_dir("basic");
  const TrainResult r = train(small_spec(), dir, quiet());
  EXPECT_EQ(r.status, "complete");
  EXPECT_EQ(r.env_steps, 3000);
  const auto curve = lines(dir / "curve.csv");
  ASSERT_EQ(curve.size(), 5u);  // header + evaluations at 0, 1000, 2000, 3000
  EXPECT_EQ(curve[0].rfind("env_step,eval_return_mean,eval_return_std", 0), 0u);
  EXPECT_EQ(curve[1].rfind("0,", 0), 0u);
  EXPECT_EQ(curve[4].rfind("3000,", 0), 0u);
  // Pendulum episodes last 200 steps: 1000 steps finish exactly 5 training episodes.
  EXPECT_NE(curve[2].find(",5"), std::string::npos) << curve[2];
  const auto final_json = nlohmann::json::parse(read_file(dir / "final.json"));
  EXPECT_EQ(final_json["status"], "complete");
  EXPECT_EQ(final_json["env_steps"], 3000);
  EXPECT_TRUE(final_json.contains("final_eval_return"));
  EXPECT_TRUE(final_json.contains("wall_s"));
  const auto config = nlohmann::json::parse(read_file(dir / "config.json"));
  EXPECT_EQ(config["spec"]["env"], "Pendulum-v1");
  EXPECT_TRUE(config["build"].contains("git_commit"));
  EXPECT_TRUE(config["build"].contains("mujoco_version"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint.bin"));  // a complete run needs no resume point
  // Each evaluation return of a 200-step Pendulum episode lies in [-16.27 * 200, 0].
  for (size_t i = 1; i < curve.size(); ++i) {
    const double mean = std::stod(curve[i].substr(curve[i].find(',') + 1));
    EXPECT_LE(mean, 0.0);
    EXPECT_GE(mean, -16.2736044 * 200);
  }
}

TEST(Trainer, SameSpecGivesBitIdenticalCurve) {
  const fs::path a = fresh_dir("same_a"), b = fresh_dir("same_b");
  train(small_spec(), a, quiet());
  train(small_spec(), b, quiet());
  EXPECT_EQ(read_file(a / "curve.csv"), read_file(b / "curve.csv"));
  TrainSpec other = small_spec();
  other.seed = 6;
  const fs::path c = fresh_dir("same_c");
  train(other, c, quiet());
  EXPECT_NE(read_file(a / "curve.csv"), read_file(c / "curve.csv"));
}

TEST(Trainer, ResumeFromMidEpisodeCheckpointIsBitIdentical) {
  TrainSpec spec = small_spec();
  spec.checkpoint_every = 700;  // 700 is mid-episode (episodes are 200 steps) and between evaluations
  const fs::path full = fresh_dir("resume_full"), cut = fresh_dir("resume_cut");
  train(spec, full, quiet());
  TrainOptions stop = quiet();
  stop.stop_after_checkpoint_at = 1400;
  EXPECT_EQ(train(spec, cut, stop).status, "interrupted");
  EXPECT_FALSE(fs::exists(cut / "final.json"));
  ASSERT_TRUE(fs::exists(cut / "checkpoint.bin"));
  TrainOptions resume = quiet();
  resume.resume = true;
  EXPECT_EQ(train(spec, cut, resume).status, "complete");
  EXPECT_EQ(read_file(full / "curve.csv"), read_file(cut / "curve.csv"));
  // Resuming a complete run does nothing and reports it.
  EXPECT_EQ(train(spec, cut, resume).message, "already complete");
}

TEST(Trainer, RefusesToOverwriteOrMixSpecs) {
  const fs::path dir = fresh_dir("refuse");
  train(small_spec(), dir, quiet());
  EXPECT_THROW(train(small_spec(), dir, quiet()), Error);  // complete, and no --resume
  TrainSpec other = small_spec();
  other.seed = 99;
  try {
    train(other, dir, quiet());
    FAIL() << "a different spec in the same folder must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("different spec"), std::string::npos) << e.what();
  }
}

TEST(Trainer, BadSpecsNameTheProblem) {
  TrainSpec s = small_spec();
  s.algo = "nope";
  try {
    train(s, fresh_dir("bad_algo"), quiet());
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown algorithm 'nope'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("random"), std::string::npos) << e.what();
  }
  s = small_spec();
  s.steps = 0;
  EXPECT_THROW(train(s, fresh_dir("bad_steps"), quiet()), Error);
  s = small_spec();
  s.overrides = {"lr=0.1"};  // the random agent has no parameters
  EXPECT_THROW(train(s, fresh_dir("bad_key"), quiet()), Error);
}

// The one reader of spec files (`rlrepro train --spec`, the executors' spec.json): algo and env
// required, every other field TrainSpec's default, and a misspelt field an error, never a default.
TEST(Trainer, ASpecFileNamesItsUnknownMissingOrMistypedField) {
  const TrainSpec minimal = TrainSpec::from_json(nlohmann::json{{"algo", "random"}, {"env", "Pendulum-v1"}});
  EXPECT_EQ(minimal.to_json(), [] {
    TrainSpec d;
    d.algo = "random";
    d.env = "Pendulum-v1";
    return d.to_json();
  }());
  EXPECT_EQ(TrainSpec::from_json(small_spec().to_json()).to_json(), small_spec().to_json());
  auto error_of = [](const nlohmann::json& j) {
    try {
      TrainSpec::from_json(j);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of({{"algo", "random"}, {"env", "Pendulum-v1"}, {"eval_evry", 5}}).find("unknown field 'eval_evry'"),
            std::string::npos);
  EXPECT_NE(error_of({{"env", "Pendulum-v1"}}).find("'algo' is required"), std::string::npos);
  EXPECT_NE(error_of({{"algo", "random"}, {"env", "Pendulum-v1"}, {"steps", "many"}}).find("'steps' must be an integer"),
            std::string::npos);
  // Numbers nlohmann would convert silently: 2.5 episodes is not 2, seed -1 is not 2^64 - 1.
  EXPECT_NE(error_of({{"algo", "random"}, {"env", "Pendulum-v1"}, {"eval_episodes", 2.5}})
                .find("'eval_episodes' must be an integer, got 2.5"),
            std::string::npos);
  EXPECT_NE(error_of({{"algo", "random"}, {"env", "Pendulum-v1"}, {"seed", -1}}).find("'seed' must be a non-negative integer"),
            std::string::npos);
  EXPECT_NE(error_of({{"algo", "random"}, {"env", "Pendulum-v1"}, {"overrides", "lr=1"}}).find("'overrides' has the wrong type"),
            std::string::npos);
  EXPECT_NE(error_of(nlohmann::json::array()).find("JSON object"), std::string::npos);
}

// train() is file I/O around the loop component: driving the component by hand gives the curve's
// evaluation returns, at the schedule's steps (0, every eval_every, and the last step when it is
// not a multiple: 0, 1000, 2000, 2500 here).
TEST(Trainer, TheLoopComponentEvaluatesOnTheScheduleThatTrainRecords) {
  TrainSpec s = small_spec();
  s.steps = 2500;
  const fs::path dir = fresh_dir("component");
  ASSERT_EQ(train(s, dir, quiet()).status, "complete");
  std::vector<std::string> rows = lines(dir / "curve.csv");
  rows.erase(rows.begin());

  TrainingLoop loop(s);
  std::vector<int64_t> steps;
  std::vector<double> means;
  auto evaluate = [&] {
    const EvaluationRecord r = loop.evaluate();
    steps.push_back(r.step);
    means.push_back(r.eval.mean);
    EXPECT_FALSE(loop.evaluation_due());
  };
  ASSERT_TRUE(loop.evaluation_due());
  evaluate();
  while (!loop.finished()) {
    loop.step_once();
    if (loop.evaluation_due()) evaluate();
  }
  EXPECT_EQ(steps, (std::vector<int64_t>{0, 1000, 2000, 2500}));
  ASSERT_EQ(rows.size(), means.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::string step = rows[i].substr(0, rows[i].find(','));
    const size_t a = rows[i].find(',') + 1;
    EXPECT_EQ(step, std::to_string(steps[i]));
    EXPECT_EQ(std::stod(rows[i].substr(a, rows[i].find(',', a) - a)), means[i]) << rows[i];
  }
  EXPECT_EQ(loop.evaluations(), 4);
  s.eval_every = 0;  // the component checks its spec itself, rather than divide by zero
  EXPECT_THROW(TrainingLoop{s}, Error);
}

}  // namespace
}  // namespace rlrepro
