// rlrepro stats calibrate-sequential: the sequential design (AdaStop over a family of
// comparisons) against the fixed design with the same maximum seeds, on simulated experiments
// whose per-seed scores have real shapes (stats/sequential_calibration.hpp). Prints, per shape
// and effect, the family-wise error with its Monte Carlo interval, power and runs used.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "command_registry.hpp"
#include "core/atomic_file.hpp"
#include "replicate/claim_samples.hpp"
#include "stats/sequential_calibration.hpp"

namespace {

namespace st = rlrepro::stats;

struct Args {
  st::SequentialCalibrationConfig cfg;
  std::vector<std::string> shapes = {"gaussian", "lognormal", "bimodal", "student-t3"};
  std::vector<double> effects = {0.0, 0.5, 1.0, 2.0};
  std::vector<std::string> pool_files;
  std::string spending = "obrien-fleming", boundary = "two-sided";
};

void register_sequential(CLI::App* cmd, std::shared_ptr<Args> a) {
  auto& c = a->cfg;
  c.adastop.n = 5;
  c.adastop.K = 3;
  cmd->add_option("-N,--size-group", c.adastop.n, "Runs per agent and stage")->capture_default_str();
  cmd->add_option("-K,--n-groups", c.adastop.K, "At most this many stages")->capture_default_str();
  cmd->add_option("-B,--n-permutations", c.adastop.B, "Random permutations when not enumerated")->capture_default_str();
  cmd->add_option("--alpha", c.adastop.alpha, "Family-wise error of both designs")->capture_default_str();
  cmd->add_option("--beta", c.adastop.beta, "AdaStop early-accept level (0: none)")->capture_default_str();
  cmd->add_option("--spending", a->spending, "linear or obrien-fleming")
      ->check(CLI::IsMember({"linear", "obrien-fleming"}))->capture_default_str();
  cmd->add_option("--boundary", a->boundary, "two-sided or reference (the reference code's signed boundary)")
      ->check(CLI::IsMember({"two-sided", "reference"}))->capture_default_str();
  cmd->add_option("--comparisons", c.comparisons, "Comparisons in the family (rows of a paper)")->capture_default_str();
  cmd->add_option("--experiments", c.experiments, "Simulated experiments per shape and effect")->capture_default_str();
  cmd->add_option("--shape", a->shapes, "Score shapes: gaussian lognormal bimodal student-t3 pool")->capture_default_str();
  cmd->add_option("--effect", a->effects, "Shifts in standard deviations (0: the null)")->capture_default_str();
  cmd->add_option("--fraction-with-effect", c.fraction_with_effect, "Of the comparisons, those with the shift")
      ->capture_default_str();
  cmd->add_option("--pool", a->pool_files, "claims.json files whose per-seed samples the pool shape resamples")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seed", c.seed, "Seed of the simulation")->capture_default_str();
  cmd->add_flag("!--no-scale", c.adastop.scale_by_pooled_sd,
                "Leave the comparisons' statistics unscaled (replicate divides each by its pooled standard deviation so far)");
}

void run(Args& a) {
  a.cfg.adastop.spending = a.spending == "linear" ? st::AdaStopSpending::linear : st::AdaStopSpending::obrien_fleming;
  a.cfg.adastop.boundary = a.boundary == "reference" ? st::AdaStopBoundary::reference : st::AdaStopBoundary::two_sided;
  for (const auto& f : a.pool_files) {
    const auto more = rlrepro::replicate::samples_in_claims(rlrepro::replicate::load_claims_document(f));
    a.cfg.pool.insert(a.cfg.pool.end(), more.begin(), more.end());
  }
  const auto& o = a.cfg.adastop;
  std::printf("sequential: AdaStop (%s boundary, %s spending, beta %g, %s), n = %d per stage, K = %d, B = %lld; "
              "fixed: %d seeds per agent, two-sided Welch, Holm; alpha %g over %d comparisons; %d experiments each; "
              "%.0f%% of comparisons shifted%s\n",
              a.boundary.c_str(), a.spending.c_str(), o.beta,
              o.scale_by_pooled_sd ? "each comparison in pooled standard deviations" : "unscaled", o.n, o.K, static_cast<long long>(o.B), o.n * o.K, o.alpha,
              a.cfg.comparisons, a.cfg.experiments, 100 * a.cfg.fraction_with_effect,
              a.pool_files.empty() ? "" : (", pool of " + std::to_string(a.cfg.pool.size()) + " real samples").c_str());
  std::printf("%-11s %6s  %-24s %-24s %-7s %-7s %-9s %-9s %-8s %s\n", "shape", "effect", "FWER seq [95% MC]",
              "FWER fixed [95% MC]", "pow seq", "pow fix", "runs seq", "runs fix", "saved", "interims");
  for (const auto& shape : a.shapes)
    for (double effect : a.effects) {
      auto cfg = a.cfg;
      cfg.shape = shape;
      cfg.effect = effect;
      const auto r = st::run_sequential_calibration(cfg);
      char fs[64], ff[64];
      std::snprintf(fs, sizeof fs, "%.4f [%.4f, %.4f]", r.sequential.fwer, r.sequential.fwer_low, r.sequential.fwer_high);
      std::snprintf(ff, sizeof ff, "%.4f [%.4f, %.4f]", r.fixed.fwer, r.fixed.fwer_low, r.fixed.fwer_high);
      std::printf("%-11s %6.2f  %-24s %-24s %-7.3f %-7.3f %-9.1f %-9.1f %-8.3f %.2f\n", shape.c_str(), effect, fs, ff,
                  r.sequential.power, r.fixed.power, r.sequential.mean_runs, r.fixed.mean_runs, r.runs_saved,
                  r.sequential.mean_interims);
      std::fflush(stdout);
    }
}

rlrepro::cli::CommandRegistrar reg("stats", 2, [](CLI::App& stats) {
  auto* cmd = stats.add_subcommand(
      "calibrate-sequential",
      "Simulate families of comparisons: AdaStop's family-wise error, power and runs against the fixed design");
  auto a = std::make_shared<Args>();
  register_sequential(cmd, a);
  cmd->callback([a] { run(*a); });
});

}  // namespace
