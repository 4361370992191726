// Check 7: prioritized replay on the sum-tree. Expected values: P(i) = p_i^alpha / sum_j p_j^alpha
// computed directly from the TD errors (not through the tree), tested by a chi-square goodness of fit
// on 10^6 draws; importance weights from the defining formula with the max over all N slots by brute
// force; the beta schedule's hand values; tree sums against a leaf-by-leaf recomputation and a
// long-double sum.
#include <cmath>
#include <vector>

#include <boost/math/special_functions/gamma.hpp>

#include "checks/checks.hpp"
#include "checks/common.hpp"
#include "replay/per_weights.hpp"
#include "replay/sum_tree.hpp"

namespace rlrepro::checks {

using namespace replay;

namespace {

struct ChiSquare {
  double statistic = 0.0;
  int dof = 0;
  double p_value = 0.0;
};

// Pearson chi-square of counts against expected probabilities; cells with an expected count below 5
// are pooled into one cell so the chi-square approximation holds.
ChiSquare chi_square(const std::vector<long>& counts, const std::vector<double>& prob, long draws) {
  ChiSquare out;
  double pooled_expected = 0.0, pooled_count = 0.0;
  int cells = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    const double e = prob[i] * double(draws);
    if (e < 5.0) {
      pooled_expected += e;
      pooled_count += double(counts[i]);
      continue;
    }
    out.statistic += (counts[i] - e) * (counts[i] - e) / e;
    ++cells;
  }
  if (pooled_expected > 0.0) {
    out.statistic += (pooled_count - pooled_expected) * (pooled_count - pooled_expected) / pooled_expected;
    ++cells;
  }
  out.dof = cells - 1;
  out.p_value = boost::math::gamma_q(0.5 * out.dof, 0.5 * out.statistic);  // upper tail of chi2(dof)
  return out;
}

std::vector<double> probabilities(const std::vector<double>& td, double alpha, double epsilon) {
  std::vector<double> p(td.size());
  long double total = 0.0L;
  for (size_t i = 0; i < td.size(); ++i) total += p[i] = std::pow(std::abs(td[i]) + epsilon, alpha);
  for (auto& x : p) x = double(x / total);
  return p;
}

}  // namespace

CheckResult check_per(const PerCheckOptions& o) {
  CheckResult r = begin_check("per-sum-tree");
  PerConfig config;
  config.alpha = o.alpha;
  Rng rng(o.seed);
  constexpr size_t kSlots = 1000;
  constexpr long kDraws = 1000000;
  constexpr double kRejectAt = 1e-3;

  // TD errors: mostly |N(0,1)|, every 100th exactly 0 (must keep a positive priority).
  std::vector<double> td(kSlots);
  for (size_t i = 0; i < kSlots; ++i) td[i] = i % 100 == 0 ? 0.0 : rng.normal();
  SumTree tree(kSlots);
  for (size_t i = 0; i < kSlots; ++i) tree.set(i, per_priority(td[i], config));

  // (a) zero TD error: positive priority, and every slot owns its prefix interval.
  double zero_priority = INFINITY;
  for (size_t i = 0; i < kSlots; i += 100) zero_priority = std::min(zero_priority, tree.get(i));
  r.holds("zero TD error gets priority epsilon^alpha > 0", zero_priority > 0.0);
  int misplaced = 0;
  long double prefix = 0.0L;
  for (size_t i = 0; i < kSlots; ++i) {
    misplaced += tree.find_prefix(double(prefix) + 0.5 * tree.get(i)) != i;
    prefix += tree.get(i);
  }
  r.near("slots whose interval midpoint (sequential prefix sum + p_i/2) is not mapped to them", 0.0, misplaced, 0.0);

  // (b) sampling distribution: chi-square on 10^6 draws with u uniform in [0, total).
  std::vector<long> counts(kSlots, 0);
  for (long k = 0; k < kDraws; ++k) ++counts[tree.find_prefix(rng.uniform() * tree.total())];
  const auto fit = chi_square(counts, probabilities(td, o.alpha_assumed, config.epsilon), kDraws);
  r.at_least(cat("chi-square p-value against P(i) = p_i^", num(o.alpha_assumed), " / sum (not rejected at 1e-3)"), kRejectAt, fit.p_value, 0.0);
  const double wrong_alpha = o.alpha_assumed - 0.1;
  const auto wrong = chi_square(counts, probabilities(td, wrong_alpha, config.epsilon), kDraws);
  r.at_most(cat("chi-square p-value against a wrong alpha = ", num(wrong_alpha), " (rejected at 1e-3)"), kRejectAt, wrong.p_value, 0.0);

  // (c) importance weights against the definition, max over all N slots by brute force.
  {
    const std::vector<double> prob = probabilities(td, o.alpha, config.epsilon);
    const double beta = 0.4;
    double max_w = 0.0;
    for (double p : prob) max_w = std::max(max_w, std::pow(double(kSlots) * p, -beta));
    std::vector<size_t> idx(256);
    for (auto& i : idx) i = tree.find_prefix(rng.uniform() * tree.total());
    idx[0] = 0;  // a zero-TD slot: the largest weight, exactly 1
    std::vector<double> w(idx.size());
    importance_weights(tree, idx, beta, w);
    double rel = 0.0;
    for (size_t k = 0; k < idx.size(); ++k) {
      const double expected = std::pow(double(kSlots) * prob[idx[k]], -beta) / max_w;
      rel = std::max(rel, std::abs(w[k] - expected) / expected);
    }
    r.near("max relative error of w_i vs (N P(i))^-beta / max_j (N P(j))^-beta", 0.0, rel, 1e-12);
  }

  // (d) beta annealing: 0.4 + 0.001 per env step, capped at 1 (hand values).
  {
    PerConfig c;
    const std::pair<long, double> table[] = {{0, 0.4}, {1, 0.401}, {100, 0.5}, {599, 0.999}, {600, 1.0}, {100000, 1.0}};
    double err = 0.0;
    for (auto [step, expected] : table) err = std::max(err, std::abs(per_beta(step, c) - expected));
    r.near("max |beta(step) - hand value| at steps 0, 1, 100, 599, 600, 1e5", 0.0, err, 1e-12);
  }

  // (e) sums stay exact under many updates, on a capacity that is not a power of two.
  {
    constexpr size_t kCap = (1u << 17) + 3;
    SumTree big(kCap);
    for (size_t i = 0; i < kCap; ++i) big.set(i, per_priority(rng.normal(), config));
    for (int k = 0; k < 200000; ++k) big.set(rng.uniform_int(kCap), per_priority(3.0 * rng.normal(), config));
    long double exact = 0.0L;
    for (size_t i = 0; i < kCap; ++i) exact += big.get(i);
    r.holds("after 2e5 updates every internal node equals the sum (and min) of its children exactly", big.consistent());
    r.near("total - leaf-by-leaf recomputation in tree order (bitwise)", 0.0, big.total() - big.recompute_total(), 0.0);
    r.near("relative |total - long-double sum of leaves|", 0.0, double(std::abs(big.total() - exact) / exact), 1e-12);
  }

  r.detail = {{"slots", kSlots}, {"draws", kDraws}, {"alpha", o.alpha}, {"epsilon", config.epsilon},
              {"chi_square", {{"statistic", fit.statistic}, {"dof", fit.dof}, {"p_value", fit.p_value}}},
              {"chi_square_wrong_alpha", {{"alpha", wrong_alpha}, {"statistic", wrong.statistic}, {"p_value", wrong.p_value}}}};
  return r;
}

}  // namespace rlrepro::checks
