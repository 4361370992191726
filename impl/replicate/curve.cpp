#include "replicate/curve.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rlrepro::replicate {

namespace {
std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

double parse_cell(const std::string& cell, const std::string& source, size_t line, const std::string& column) {
  if (cell == "nan" || cell == "-nan" || cell.empty()) return std::nan("");
  try {
    size_t used = 0;
    const double v = std::stod(cell, &used);
    if (used != cell.size()) throw std::invalid_argument(cell);
    return v;
  } catch (const std::logic_error&) {
    if (cell == "inf") return INFINITY;
    if (cell == "-inf") return -INFINITY;
    fail(source, ":", line, ": column ", column, ": '", cell, "' is not a number");
  }
}

// Values of a column at rows after step 0 that are finite (diagnostics are NaN before updates).
std::vector<double> finite_after_start(const Curve& c, const std::string& name) {
  const auto& steps = c.column("env_step");
  const auto& v = c.column(name);
  std::vector<double> out;
  for (size_t i = 0; i < v.size(); ++i)
    if (steps[i] > 0 && std::isfinite(v[i])) out.push_back(v[i]);
  return out;
}

double mean_of(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

double last_k_mean(const std::vector<double>& v, int k, const std::string& what) {
  std::vector<double> tail;
  for (size_t i = v.size(); i-- > 0 && static_cast<int>(tail.size()) < k;)
    if (std::isfinite(v[i])) tail.push_back(v[i]);
  if (tail.empty()) fail("no finite ", what, " values in the curve");
  return mean_of(tail);
}
}  // namespace

bool Curve::has(const std::string& name) const { return std::find(names.begin(), names.end(), name) != names.end(); }

const std::vector<double>& Curve::column(const std::string& name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) fail("curve has no column '", name, "'; columns: ", join(names));
  return columns[static_cast<size_t>(it - names.begin())];
}

Curve parse_curve_csv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  Curve c;
  if (!std::getline(in, line)) fail(source, ": empty curve file");
  c.names = split(line);
  c.columns.assign(c.names.size(), {});
  size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const auto cells = split(line);
    if (cells.size() != c.names.size())
      fail(source, ":", line_no, ": ", cells.size(), " cells, the header has ", c.names.size());
    for (size_t i = 0; i < cells.size(); ++i) c.columns[i].push_back(parse_cell(cells[i], source, line_no, c.names[i]));
  }
  return c;
}

Curve read_curve(const std::filesystem::path& csv) { return parse_curve_csv(read_file(csv), csv.string()); }

double run_metric(const Curve& c, const MetricSpec& m) {
  if (c.rows() == 0) fail("curve has no evaluations");
  const auto& ret = c.column("eval_return_mean");
  const auto& steps = c.column("env_step");
  if (m.metric == "final_return") return last_k_mean(ret, m.final_k, "eval_return_mean");
  if (m.metric == "max_return") {
    double best = -INFINITY;
    for (double v : ret)
      if (std::isfinite(v)) best = std::max(best, v);
    if (!std::isfinite(best)) fail("no finite eval_return_mean values in the curve");
    return best;
  }
  if (m.metric == "auc") {
    if (c.rows() < 2 || steps.back() <= steps.front()) fail("area under the curve needs two evaluations at different steps");
    double area = 0;
    for (size_t i = 1; i < c.rows(); ++i) area += 0.5 * (ret[i] + ret[i - 1]) * (steps[i] - steps[i - 1]);
    return area / (steps.back() - steps.front());
  }
  if (m.metric == "steps_to_threshold") {
    if (!m.threshold) fail("steps_to_threshold needs a threshold");
    for (size_t i = 0; i < c.rows(); ++i)
      if (ret[i] >= *m.threshold) return steps[i];
    return static_cast<double>(std::max<int64_t>(m.total_steps, static_cast<int64_t>(steps.back())));
  }
  if (m.metric == "mean_q") {
    const auto v = finite_after_start(c, m.column);
    if (v.empty()) fail("no finite ", m.column, " values after step 0");
    return mean_of(v);
  }
  if (m.metric == "loss_variance") {
    const auto v = finite_after_start(c, m.column);
    if (v.size() < 2) fail("variance of ", m.column, " needs two finite values after step 0");
    const double mu = mean_of(v);
    double ss = 0;
    for (double x : v) ss += (x - mu) * (x - mu);
    return ss / static_cast<double>(v.size() - 1);
  }
  if (m.metric == "return_jitter") {
    // The second half of the run, plus the evaluation just before it so that its first change counts.
    const double half = 0.5 * static_cast<double>(std::max<int64_t>(m.total_steps, static_cast<int64_t>(steps.back())));
    size_t first = 0;
    while (first < c.rows() && steps[first] <= half) ++first;
    if (first > 0) --first;
    double sum = 0;
    int changes = 0;
    for (size_t i = first + 1; i < c.rows(); ++i)
      if (std::isfinite(ret[i]) && std::isfinite(ret[i - 1])) {
        sum += std::fabs(ret[i] - ret[i - 1]);
        ++changes;
      }
    if (changes == 0) fail("return_jitter needs two consecutive finite evaluations in the second half of the run");
    return sum / changes;
  }
  const std::string prefix = "diagnostic:";
  if (m.metric.rfind(prefix, 0) == 0) {
    const std::string col = m.metric.substr(prefix.size());
    return last_k_mean(c.column(col), m.final_k, col);
  }
  fail("unknown metric '", m.metric, "'");
}

}  // namespace rlrepro::replicate
