#include "algos/common/update_bench.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <limits>

#include "algos/common/gemm_cost.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "nn/float_products.hpp"
#include "nn/fma_peak.hpp"
#include "nn/gemm.hpp"
#include "nn/gemm_tally.hpp"

namespace rlrepro::algos {

namespace {

using Clock = std::chrono::steady_clock;
using FMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// CPU seconds of the calling thread: what the update costs even when other processes share the core.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// The update's GEMMs as nn::Linear performs them (nn/gemm.hpp), each on its own operands so caches
// see what they would in the update: the update's ceiling on this machine.
struct GemmBench {
  struct Op {
    GemmShape shape;
    FMat a, b, c;
  };
  std::vector<Op> ops;
  explicit GemmBench(const UpdateCost& cost, Rng& rng) {
    for (const auto& g : cost.gemms) {
      Op op{g, {}, {}, {}};
      op.a = g.lhs_transposed ? FMat(g.k, g.m) : FMat(g.m, g.k);
      op.b = g.rhs_transposed ? FMat(g.n, g.k) : FMat(g.k, g.n);
      op.c = FMat::Zero(g.m, g.n);
      for (Eigen::Index i = 0; i < op.a.size(); ++i) op.a.data()[i] = float(rng.uniform(-1, 1));
      for (Eigen::Index i = 0; i < op.b.size(); ++i) op.b.data()[i] = float(rng.uniform(-1, 1));
      ops.push_back(std::move(op));
    }
  }
  static void run(Op& op) {
    using nn::Trans;
    const auto& g = op.shape;
    // A weight gradient (rhs transposed) accumulates, as Linear::backward does.
    nn::gemm(g.lhs_transposed ? Trans::yes : Trans::no, g.rhs_transposed ? Trans::yes : Trans::no, g.m, g.n, g.k,
             op.a.data(), int(op.a.rows()), op.b.data(), int(op.b.rows()), op.c.data(), g.m, g.rhs_transposed);
  }
  void run_once() {
    for (auto& op : ops) run(op);
  }
  // Each distinct shape alone, repeated on its own operands (warm caches: an upper bound for it);
  // with `schedules`, round by round under the chosen schedule and each of the eight forced ones
  // (variant v runs plan v - 1 of nn::detail::gemm_force_plan_for_testing, -1 = the chosen one).
  std::vector<GemmShapeRate> per_shape(double seconds, bool schedules) {
    std::vector<GemmShapeRate> out;
    const int variants = schedules ? 9 : 1;
    for (auto& op : ops) {
      const auto& g = op.shape;
      auto it = std::find_if(out.begin(), out.end(), [&](const GemmShapeRate& r) { return r.shape == g; });
      if (it != out.end()) {
        ++it->count;
        continue;
      }
      std::vector<double> best(variants, 1e300);
      for (int round = 0; round < 3; ++round)
        for (int v = 0; v < variants; ++v) {
          nn::detail::gemm_force_plan_for_testing(v - 1);
          int64_t n = 0;
          const auto t0 = Clock::now();
          do {
            run(op);
            ++n;
          } while (seconds_since(t0) < seconds / (3 * variants));
          best[v] = std::min(best[v], seconds_since(t0) / double(n));
        }
      nn::detail::gemm_force_plan_for_testing(-1);
      GemmShapeRate r{g, 1, g.flops() / best[0] / 1e9, {}};
      for (int v = 1; v < variants; ++v) r.schedule_gflops.push_back(g.flops() / best[v] / 1e9);
      out.push_back(std::move(r));
    }
    return out;
  }
};

}  // namespace

UpdateBenchResult bench_update(const AgentFactory& make_agent, const UpdateBenchOptions& o) {
  if (o.obs_dim <= 0 || o.action_dim <= 0) fail("bench update: --obs and --act must be positive");
  if (!(o.seconds > 0)) fail("bench update: --seconds must be positive, got ", o.seconds);
  const Space obs_space = Space::box(o.obs_shape.empty() ? std::vector<int>{o.obs_dim} : o.obs_shape,
                                     -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity());
  const int obs_dim = obs_space.flat_dim();
  const bool discrete = o.discrete_actions > 0;
  const Space act_space =
      discrete ? Space::discrete(o.discrete_actions) : Space::box(std::vector<int>{o.action_dim}, -1.0, 1.0);
  auto agent = make_agent(obs_space, act_space);
  Rng rng(o.seed, 77);
  Vec obs(obs_dim), next(obs_dim), action(discrete ? 1 : o.action_dim);
  for (int i = 0; i < obs_dim; ++i) obs[i] = rng.normal();
  for (int t = 0; t < o.fill; ++t) {
    for (int i = 0; i < obs_dim; ++i) next[i] = rng.normal();
    if (discrete)
      action[0] = static_cast<double>(rng.uniform_int(static_cast<uint64_t>(o.discrete_actions)));
    else
      for (int i = 0; i < o.action_dim; ++i) action[i] = rng.uniform(-1, 1);
    const bool term = rng.bernoulli(0.01);
    agent->observe({obs, action, rng.normal(), next, term, false});
    obs = next;
  }
  Diagnostics diag(agent->diagnostic_names());
  for (int k = 0; k < o.warmup_updates; ++k) agent->update(o.env_step, diag);

  UpdateBenchResult r;
  const HasUpdateCost* costed = dynamic_cast<const HasUpdateCost*>(agent.get());
  const UpdateCost cost = costed ? costed->update_cost() : UpdateCost{};
  GemmBench gemm(cost, rng);
  if (costed)
    for (int k = 0; k < 5; ++k) gemm.run_once();
  // Updates (on our GEMM, then on Eigen's product when compared), GEMMs and the FMA peak alternate
  // in short chunks and the fastest chunk of each counts, so load from other processes on a shared
  // machine hurts all figures alike instead of skewing their ratios.
  const int rounds = 5;
  const double chunk = o.seconds / rounds;
  double best_update_s = 1e300, best_gemm_s = 1e300, best_update_cpu = 1e300, best_gemm_cpu = 1e300,
         best_eigen_s = 1e300;
  for (int round = 0; round < rounds; ++round) {
    const nn::FmaPeak peak = nn::measure_fma_peak(std::min(0.2, chunk), 1);
    r.peak_gflops = std::max(r.peak_gflops, peak.gflops);
    r.peak_what = peak.what;
    int64_t n = 0;
    auto t0 = Clock::now();
    double c0 = thread_cpu_seconds();
    do {
      agent->update(o.env_step, diag);
      ++n;
    } while (seconds_since(t0) < chunk);
    const double s = seconds_since(t0);
    best_update_cpu = std::min(best_update_cpu, (thread_cpu_seconds() - c0) / double(n));
    r.updates += n;
    r.seconds += s;
    best_update_s = std::min(best_update_s, s / double(n));
    if (o.compare_eigen) {  // the same update with the layers' float products on Eigen's kernel
      const nn::ScopedFloatProducts eigen(nn::FloatProducts::eigen);
      n = 0;
      t0 = Clock::now();
      do {
        agent->update(o.env_step, diag);
        ++n;
      } while (seconds_since(t0) < chunk);
      best_eigen_s = std::min(best_eigen_s, seconds_since(t0) / double(n));
    }
    if (!costed) continue;
    n = 0;
    t0 = Clock::now();
    c0 = thread_cpu_seconds();
    do {
      gemm.run_once();
      ++n;
    } while (seconds_since(t0) < chunk);
    best_gemm_s = std::min(best_gemm_s, seconds_since(t0) / double(n));
    best_gemm_cpu = std::min(best_gemm_cpu, (thread_cpu_seconds() - c0) / double(n));
  }
  {  // the same updates once more, timing the GEMMs inside them (gemm_tally.hpp)
    nn::GemmTally tally;
    int64_t n = 0;
    const auto t0 = Clock::now();
    {
      const nn::ScopedGemmTally on(tally);
      // An even number of updates: a learner that updates its actor every second step (TD3's policy
      // delay 2; its UpdateCost lists the average) then counts exactly its average.
      do {
        agent->update(o.env_step, diag);
        ++n;
      } while (seconds_since(t0) < chunk || n % 2);
    }
    const double s = seconds_since(t0);
    r.in_update_gemm_share = tally.seconds / s;
    r.in_update_gemm_gflops = tally.seconds > 0 ? tally.flops / tally.seconds / 1e9 : 0;
    r.in_update_gemm_flops_per_update = tally.flops / double(n);
  }
  if (costed && o.per_gemm_seconds > 0) r.per_gemm = gemm.per_shape(o.per_gemm_seconds, o.per_gemm_schedules);
  r.updates_per_s = 1.0 / best_update_s;
  if (o.compare_eigen) r.eigen_updates_per_s = 1.0 / best_eigen_s;
  r.updates_per_cpu_s = 1.0 / best_update_cpu;
  if (costed) {
    r.flops_per_update = cost.flops();
    r.gflops = r.flops_per_update * r.updates_per_s / 1e9;
    r.gemm_count = static_cast<int>(cost.gemms.size());
    r.gemm_gflops = cost.flops() / best_gemm_s / 1e9;
    r.gflops_cpu = r.flops_per_update * r.updates_per_cpu_s / 1e9;
    r.gemm_gflops_cpu = cost.flops() / best_gemm_cpu / 1e9;
  }
  return r;
}

}  // namespace rlrepro::algos
