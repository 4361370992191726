#include "replay/sum_tree.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.hpp"

namespace rlrepro::replay {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

SumTree::SumTree(size_t capacity) : capacity_(capacity) {
  if (capacity == 0) fail("SumTree: capacity must be positive");
  while (leaves_ < capacity) leaves_ *= 2;
  sum_.assign(2 * leaves_, 0.0);
  min_.assign(2 * leaves_, kInf);
}

void SumTree::set(size_t index, double priority) {
  if (index >= capacity_) fail("SumTree: slot ", index, " outside capacity ", capacity_);
  if (!(priority >= 0.0) || !std::isfinite(priority)) fail("SumTree: priority of slot ", index, " must be finite and >= 0, got ", priority);
  size_t node = leaves_ + index;
  if (min_[node] == kInf) used_ = std::max(used_, index + 1);
  sum_[node] = priority;
  min_[node] = priority;
  for (node /= 2; node >= 1; node /= 2) {
    sum_[node] = sum_[2 * node] + sum_[2 * node + 1];
    min_[node] = std::min(min_[2 * node], min_[2 * node + 1]);
  }
}

size_t SumTree::find_prefix(double u) const {
  if (!(total() > 0.0)) fail("SumTree: cannot sample, total priority is ", total());
  u = std::clamp(u, 0.0, total());
  size_t node = 1;
  while (node < leaves_) {
    const size_t left = 2 * node, right = left + 1;
    // Rounding can leave u >= the left sum while the right subtree is empty: stay left then.
    if (u < sum_[left] || sum_[right] == 0.0) {
      node = left;
    } else {
      u -= sum_[left];
      node = right;
    }
  }
  return node - leaves_;
}

double SumTree::recompute_total() const {
  std::vector<double> level(sum_.begin() + leaves_, sum_.end());
  while (level.size() > 1) {
    std::vector<double> up(level.size() / 2);
    for (size_t i = 0; i < up.size(); ++i) up[i] = level[2 * i] + level[2 * i + 1];
    level.swap(up);
  }
  return level[0];
}

bool SumTree::consistent() const {
  for (size_t node = 1; node < leaves_; ++node)
    if (sum_[node] != sum_[2 * node] + sum_[2 * node + 1] || min_[node] != std::min(min_[2 * node], min_[2 * node + 1]))
      return false;
  return true;
}

}  // namespace rlrepro::replay
