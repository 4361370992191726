// A completed run keeps its final agent with --save-agent, and `env render --policy RUN` replays
// that agent's deterministic policy (through the real binary).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

#include "algos/agent.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/image.hpp"
#include "train/trainer.hpp"

namespace rlrepro {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("rlrepro_policy_test_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d.parent_path());
  return d;
}

int run(const std::string& args, const fs::path& log) {
  const char* bin = std::getenv("RLREPRO_BINARY");
  const std::string exe = bin ? bin : "rlrepro";
  return std::system((exe + " " + args + " > " + log.string() + " 2>&1").c_str());
}

TEST(PolicyRender, SavedAgentIsReloadedAndDrivesTheRender) {
  const fs::path run_dir = scratch("sac_run"), log = scratch("log.txt");
  ASSERT_EQ(run("train --algo sac --env Pendulum-v1 --steps 300 --eval-every 300 --eval-episodes 1 --quiet "
                "--set hidden=16,16 --set batch_size=16 --set start_steps=100 --save-agent --out " +
                    run_dir.string(),
                log),
            0)
      << read_file(log);
  ASSERT_TRUE(fs::exists(run_dir / "agent.bin"));

  std::string env_name;
  auto agent = load_trained_agent(run_dir, &env_name);
  EXPECT_EQ(env_name, "Pendulum-v1");
  // Its deterministic action is a function of the observation alone.
  Vec obs(3), a1, a2;
  obs << 1.0, 0.0, 0.5;
  agent->act(obs, a1, false);
  agent->act(obs, a2, false);
  ASSERT_EQ(a1.size(), 1);
  EXPECT_EQ(a1[0], a2[0]);

  const fs::path with_policy = scratch("frames_policy"), with_random = scratch("frames_random");
  ASSERT_EQ(run("env render --env Pendulum-v1 --policy " + run_dir.string() + " --steps 40 --every 20 --out " +
                    with_policy.string(),
                log),
            0)
      << read_file(log);
  ASSERT_EQ(run("env render --env Pendulum-v1 --steps 40 --every 20 --out " + with_random.string(), log), 0);
  ASSERT_TRUE(fs::exists(with_policy / "frame_00040.png"));
  // Same reset seed, so the first frames agree; after 40 steps the policy and random actions differ.
  EXPECT_EQ(read_png(with_policy / "frame_00000.png").rgb, read_png(with_random / "frame_00000.png").rgb);
  EXPECT_NE(read_png(with_policy / "frame_00040.png").rgb, read_png(with_random / "frame_00040.png").rgb);

  EXPECT_NE(run("env render --env CartPole-v1 --policy " + run_dir.string() + " --out " + scratch("bad").string(), log),
            0);
  EXPECT_NE(read_file(log).find("was trained on Pendulum-v1"), std::string::npos) << read_file(log);
}

TEST(PolicyRender, RunWithoutSavedAgentSaysHowToGetOne) {
  TrainSpec s;
  s.algo = "random";
  s.env = "Pendulum-v1";
  s.steps = 200;
  s.eval_every = 200;
  s.eval_episodes = 1;
  TrainOptions o;
  o.progress = ProgressMode::Quiet;
  const fs::path dir = scratch("no_agent");
  train(s, dir, o);
  try {
    load_trained_agent(dir);
    FAIL() << "a run without agent.bin must be refused";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--save-agent"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rlrepro
