// rlrepro env ...: generic over the Env interface (every registered env, small or MuJoCo):
// list, info, rollout, bench, render; and reward-map for the multi-goal worlds.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "algos/agent.hpp"
#include "command_registry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/image.hpp"
#include "core/number_text.hpp"
#include "core/rng.hpp"
#include "envs/env_server.hpp"
#include "envs/multigoal/multigoal.hpp"
#include "envs/registry.hpp"
#include "train/trainer.hpp"

namespace {

using rlrepro::Env;
using rlrepro::EnvOptions;
using rlrepro::fail;
using rlrepro::Vec;

std::string num(double v) { return rlrepro::number_text_17g(v); }

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return {};
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

bool parse_double(const std::string& text, double& out) {
  const std::string t = trim(text);
  if (t.empty()) return false;
  try {
    size_t used = 0;
    out = std::stod(t, &used);
    return used == t.size();
  } catch (const std::exception&) {
    return false;
  }
}

// What every env subcommand shares: the env name and its options.
struct EnvArgs {
  std::string env;
  std::vector<std::string> opts;
  double reset_noise_scale = std::nan("");

  void add_to(CLI::App* cmd, bool with_noise) {
    cmd->add_option("--env", env, "Environment name (see 'rlrepro env list')")->required();
    cmd->add_option("--opt", opts, "Env option key=value (repeatable)");
    if (with_noise) cmd->add_option("--reset-noise-scale", reset_noise_scale, "Reset noise scale (0 = nominal start)");
  }
  std::unique_ptr<Env> make() const {
    EnvOptions o;
    for (const auto& kv : opts) {
      const auto eq = kv.find('=');
      double v = 0;
      if (eq == std::string::npos || eq == 0 || !parse_double(kv.substr(eq + 1), v))
        fail("--opt '", kv, "': expected key=value with a numeric value");
      o.set(trim(kv.substr(0, eq)), v);
    }
    if (!std::isnan(reset_noise_scale)) o.set("reset_noise_scale", reset_noise_scale);
    return rlrepro::make_env(env, o);
  }
};

std::string space_text(const rlrepro::Space& s) {
  std::ostringstream out;
  if (s.is_discrete()) {
    out << "Discrete(" << s.n << ")";
    return out.str();
  }
  out << "Box shape (";
  for (size_t i = 0; i < s.shape.size(); ++i) out << (i ? ", " : "") << s.shape[i];
  out << ") dim " << s.flat_dim();
  const bool uniform = s.low.size() > 0 && (s.low.array() == s.low[0]).all() && (s.high.array() == s.high[0]).all();
  if (uniform) {
    out << " low " << num(s.low[0]) << " high " << num(s.high[0]);
  } else {
    out << "\n    low  [";
    for (Eigen::Index i = 0; i < s.low.size(); ++i) out << (i ? ", " : "") << num(s.low[i]);
    out << "]\n    high [";
    for (Eigen::Index i = 0; i < s.high.size(); ++i) out << (i ? ", " : "") << num(s.high[i]);
    out << "]";
  }
  return out.str();
}

// A uniformly random action of the space (envs/env.hpp's sampler).
Vec random_action(const rlrepro::Space& s, rlrepro::Rng& rng) {
  Vec a;
  rlrepro::sample_uniform_action(s, rng, a);
  return a;
}

std::vector<Vec> read_actions(const std::string& path) {
  std::istringstream in(rlrepro::read_file(path));
  std::vector<Vec> actions;
  std::string line;
  int line_no = 0;
  bool seen_data = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty()) continue;
    std::vector<double> row;
    std::stringstream cells(line);
    std::string cell;
    bool numeric = true;
    std::string bad;
    while (std::getline(cells, cell, ',')) {
      double v;
      if (!parse_double(cell, v)) {
        numeric = false;
        bad = trim(cell);
        break;
      }
      row.push_back(v);
    }
    if (!numeric) {
      if (!seen_data && actions.empty()) {  // the optional header
        seen_data = true;
        continue;
      }
      fail(path, " line ", line_no, ": '", bad, "' is not a number");
    }
    seen_data = true;
    actions.push_back(Eigen::Map<Vec>(row.data(), static_cast<Eigen::Index>(row.size())));
  }
  return actions;
}

void cmd_list() {
  for (const auto& e : rlrepro::env_registry().entries())
    std::printf("%-28s %-10s %s\n", e.name.c_str(), e.family.c_str(), e.description.c_str());
}

void cmd_info(const EnvArgs& args) {
  auto env = args.make();
  std::cout << "name: " << env->name() << "\n"
            << "observation: " << space_text(env->observation_space()) << "\n"
            << "action: " << space_text(env->action_space()) << "\n"
            << "dt: " << num(env->dt()) << "\n"
            << "frame_skip: " << env->frame_skip() << "\n"
            << "time_limit: " << env->max_episode_steps() << "\n";
}

void cmd_rollout(const EnvArgs& args, const std::string& actions_path, const std::string& out_path, uint64_t seed) {
  auto env = args.make();
  const auto actions = read_actions(actions_path);
  const int obs_dim = env->observation_space().flat_dim();
  std::string out = "step,reward,terminated,truncated";
  for (int i = 0; i < obs_dim; ++i) {
    out += ",obs_";
    out += std::to_string(i);
  }
  out += "\n";
  env->reset(seed);
  for (size_t t = 0; t < actions.size(); ++t) {
    const auto r = env->step(actions[t]);
    out += std::to_string(t + 1);
    out += ',';
    out += num(r.reward);
    out += r.terminated ? ",1" : ",0";
    out += r.truncated ? ",1" : ",0";
    for (int i = 0; i < obs_dim; ++i) {
      out += ',';
      out += num(r.obs[i]);
    }
    out += "\n";
    if (r.terminated || r.truncated) break;
  }
  rlrepro::write_file_atomic(out_path, out);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Alternates blocks of env steps and of the bare simulator, so that a change of machine load
// affects both sides alike; the figures are medians over the rounds.
void cmd_bench(const EnvArgs& args, int steps, int rounds) {
  if (steps <= 0) fail("env bench: --steps must be positive, got ", steps);
  if (rounds <= 0) fail("env bench: --rounds must be positive, got ", rounds);
  auto env = args.make();
  rlrepro::Rng rng(1);
  std::vector<Vec> actions;
  for (int i = 0; i < 1024; ++i) actions.push_back(random_action(env->action_space(), rng));
  env->reset(1);
  const int per_round = std::max(1, steps / rounds);
  std::vector<double> env_rates, raw_rates, ratios;
  size_t k = 0;
  for (int round = 0; round < rounds; ++round) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < per_round; ++i) {
      const auto r = env->step(actions[k++ & 1023]);
      if (r.terminated || r.truncated) env->reset();
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    env_rates.push_back(per_round / std::max(secs, 1e-12));
    const double raw_rate = env->bench_raw_steps_per_s(per_round);
    raw_rates.push_back(raw_rate > 0 ? raw_rate : std::nan(""));
    ratios.push_back(raw_rates.back() / env_rates.back());
    std::cout << "round " << round + 1 << ": env " << num(env_rates.back()) << " steps/s, raw "
              << num(raw_rates.back()) << " env steps/s, ratio " << num(ratios.back()) << "\n";
  }
  const double env_rate = median(env_rates);
  const bool has_raw = std::isfinite(raw_rates.front());
  const double raw = has_raw ? median(raw_rates) : std::nan("");
  std::cout << "env steps: " << rounds << " rounds of " << per_round
            << " (episodes reset as they end, random actions); rates below are medians over the rounds\n";
  if (has_raw)
    std::cout << "median of the per-round ratios: " << num(median(ratios)) << "\n";
  else
    std::cout << "raw simulator: none for this env (reported as nan)\n";
  const double ratio = raw / env_rate;
  std::cout << "env=" << env->name() << " env_steps_per_s=" << num(env_rate) << " raw_env_steps_per_s=" << num(raw)
            << " overhead_ratio=" << num(ratio) << "\n";
}

void cmd_render(const EnvArgs& args, int steps, int every, uint64_t seed, int width, int height,
                const std::string& out_dir, const std::string& policy_dir) {
  if (steps < 0 || every <= 0 || width <= 0 || height <= 0)
    fail("env render: --steps must be >= 0 and --every, --width, --height positive");
  auto env = args.make();
  std::unique_ptr<rlrepro::Agent> agent;
  if (!policy_dir.empty()) {
    std::string trained_on;
    agent = rlrepro::load_trained_agent(policy_dir, &trained_on);
    if (trained_on != env->name())
      fail("env render: the policy in ", policy_dir, " was trained on ", trained_on, ", not ", env->name());
  }
  Vec action;
  std::filesystem::create_directories(out_dir);
  rlrepro::Rng rng = rlrepro::Rng(seed).derive(1);
  Vec obs = env->reset(seed);
  std::vector<rlrepro::Image> frames;
  auto shoot = [&](int t) {
    frames.push_back(env->render(width, height));
    char name[64];
    std::snprintf(name, sizeof name, "frame_%05d.png", t);
    rlrepro::write_png(std::filesystem::path(out_dir) / name, frames.back());
  };
  shoot(0);
  for (int t = 1; t <= steps; ++t) {
    if (agent)
      agent->act(obs, action, false);  // the deterministic policy, as evaluations use it
    else
      action = random_action(env->action_space(), rng);
    const auto r = env->step(action);
    obs = r.obs;
    if (t % every == 0) shoot(t);
    if (r.terminated || r.truncated) obs = env->reset();
  }
  // The contact sheet shows at most 12 frames, evenly spread over the run.
  std::vector<rlrepro::Image> sheet;
  const size_t n = std::min<size_t>(12, frames.size());
  for (size_t i = 0; i < n; ++i) sheet.push_back(frames[n == 1 ? 0 : i * (frames.size() - 1) / (n - 1)]);
  rlrepro::write_png(std::filesystem::path(out_dir) / "contact_sheet.png", rlrepro::contact_sheet(sheet, 4));
  std::cout << "wrote " << frames.size() << " frames and contact_sheet.png to " << out_dir << "\n";
}

void cmd_reward_map(const EnvArgs& args, const std::string& out_path, int grid, double range) {
  auto env = args.make();
  const auto* mg = dynamic_cast<const rlrepro::MultiGoalEnv*>(env.get());
  if (!mg) fail("env reward-map: ", env->name(), " is not a multi-goal env (try MultiGoal-v0 or MultiGoalRepulsive-v0)");
  rlrepro::write_file_atomic(out_path, rlrepro::multigoal_reward_map_csv(*mg, grid, range));
}

rlrepro::cli::CommandRegistrar reg_env("", 20, [](CLI::App& app) {
  auto* env = app.add_subcommand("env", "Inspect, roll out, benchmark and render environments");
  env->require_subcommand(1);
});

rlrepro::cli::CommandRegistrar reg_env_cmds("env", 0, [](CLI::App& env) {
  env.add_subcommand("list", "List every registered environment")->callback(cmd_list);

  {
    auto* cmd = env.add_subcommand("info", "Observation/action spaces, dt, frame_skip and time limit of an env");
    auto args = std::make_shared<EnvArgs>();
    cmd->add_option("name", args->env, "Environment name")->required();
    cmd->add_option("--opt", args->opts, "Env option key=value (repeatable)");
    cmd->callback([args] { cmd_info(*args); });
  }
  {
    auto* cmd = env.add_subcommand("rollout", "Step an env through actions from a CSV; write the transitions as CSV");
    auto args = std::make_shared<EnvArgs>();
    auto actions = std::make_shared<std::string>(), out = std::make_shared<std::string>();
    auto seed = std::make_shared<uint64_t>(0);
    args->add_to(cmd, true);
    cmd->add_option("--actions", *actions, "CSV: one action per row, comma-separated, optional header")->required();
    cmd->add_option("--out", *out, "Output CSV: step,reward,terminated,truncated,obs_0..")->required();
    cmd->add_option("--seed", *seed, "Reset seed (default 0)");
    cmd->callback([=] { cmd_rollout(*args, *actions, *out, *seed); });
  }
  {
    auto* cmd = env.add_subcommand("bench", "Env steps/s against the bare simulator's rate, in one process");
    auto args = std::make_shared<EnvArgs>();
    auto steps = std::make_shared<int>(20000);
    args->add_to(cmd, true);
    auto rounds = std::make_shared<int>(9);
    cmd->add_option("--steps", *steps, "Steps to time in all (default 20000)");
    cmd->add_option("--rounds", *rounds, "Alternating env/raw rounds; medians are reported (default 9)");
    cmd->callback([=] { cmd_bench(*args, *steps, *rounds); });
  }
  {
    auto* cmd = env.add_subcommand(
        "serve", "Serve an env over JSON lines on stdin/stdout, for programs in other languages (replications/EXTERNAL.md)");
    auto args = std::make_shared<EnvArgs>();
    args->add_to(cmd, false);
    cmd->callback([=] {
      auto e = args->make();
      std::ios::sync_with_stdio(false);
      rlrepro::serve_env(*e, std::cin, std::cout);
    });
  }
  {
    auto* cmd = env.add_subcommand(
        "render", "PNG frames of a trained policy (--policy) or of seeded uniform-random actions, plus contact_sheet.png");
    auto args = std::make_shared<EnvArgs>();
    auto steps = std::make_shared<int>(100), every = std::make_shared<int>(10);
    auto width = std::make_shared<int>(256), height = std::make_shared<int>(256);
    auto seed = std::make_shared<uint64_t>(0);
    auto out = std::make_shared<std::string>(), policy = std::make_shared<std::string>();
    args->add_to(cmd, true);
    cmd->add_option("--policy", *policy, "Run folder of a run trained with 'rlrepro train --save-agent'");
    cmd->add_option("--steps", *steps, "Steps to run (default 100)");
    cmd->add_option("--every", *every, "Save a frame every K steps (default 10)");
    cmd->add_option("--seed", *seed, "Seed of the reset and of the random actions (default 0)");
    cmd->add_option("--width", *width, "Frame width in pixels (default 256)");
    cmd->add_option("--height", *height, "Frame height in pixels (default 256)");
    cmd->add_option("--out", *out, "Output folder")->required();
    cmd->callback([=] { cmd_render(*args, *steps, *every, *seed, *width, *height, *out, *policy); });
  }
  {
    auto* cmd = env.add_subcommand("reward-map", "State reward of a multi-goal world on a grid (SPAC Fig. 1), as CSV");
    auto args = std::make_shared<EnvArgs>();
    auto out = std::make_shared<std::string>();
    auto grid = std::make_shared<int>(141);
    auto range = std::make_shared<double>(7.0);
    args->add_to(cmd, false);
    cmd->add_option("--out", *out, "Output CSV: x,y,reward_distance,reward_repulsive,reward_goal,state_reward")
        ->required();
    cmd->add_option("--grid", *grid, "Points per axis (default 141: a 0.1 spacing over [-7, 7])");
    cmd->add_option("--range", *range, "The grid spans [-R, R]^2 (default 7, the walls)");
    cmd->callback([=] { cmd_reward_map(*args, *out, *grid, *range); });
  }
});

}  // namespace
