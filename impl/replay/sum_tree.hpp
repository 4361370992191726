#pragma once
// A binary sum-tree over `capacity` non-negative priorities (the prioritized replay buffer's index):
// O(log n) update, O(log n) prefix-sum sampling, the total and the minimum over used slots in O(1).
// Internal nodes are recomputed as left + right along the updated path (never by adding deltas),
// so every node is exactly the sum its children give; no rounding drift accumulates over updates.
#include <cstddef>
#include <vector>

namespace rlrepro::replay {

class SumTree {
 public:
  explicit SumTree(size_t capacity);

  size_t capacity() const { return capacity_; }
  size_t size() const { return used_; }  // slots set at least once (0..size-1 when filled in order)

  // priority must be finite and >= 0; throws Error naming the slot otherwise.
  void set(size_t index, double priority);
  double get(size_t index) const { return sum_[leaves_ + index]; }

  double total() const { return sum_[1]; }
  // Smallest priority among the slots set so far (+inf if none): gives max_j w_j of PER.
  double min_priority() const { return min_[1]; }

  // The slot i with prefix(i) <= u < prefix(i) + p_i, prefix(i) = sum_{j<i} p_j, for u in [0, total).
  // Never returns a slot of priority 0. Throws Error when the total is 0.
  size_t find_prefix(double u) const;

  // Total recomputed from the leaves in the tree's own pairing order: equal (bit for bit) to
  // total() when the internal nodes are consistent. For checks.
  double recompute_total() const;
  // True when every internal node equals the sum (and min) of its two children exactly.
  bool consistent() const;

 private:
  size_t capacity_ = 0, leaves_ = 1, used_ = 0;
  std::vector<double> sum_;  // heap layout: root 1, children 2i and 2i+1, leaves at leaves_ + index
  std::vector<double> min_;
};

}  // namespace rlrepro::replay
