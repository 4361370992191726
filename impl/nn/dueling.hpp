#pragma once
// Dueling aggregation of a value stream and an advantage stream into Q-values (Wang et al. 2016).
// The advantage is centred so that V and A are identifiable: Mean subtracts mean_a A (the D3QN
// paper's eq. 3, the variant used in practice); Max subtracts max_a A (the paper's eq. 2). With Max,
// ties go to the lowest action index (Eigen's maxCoeff), and the (sub)gradient flows through that one.
#include <Eigen/Core>

#include "core/error.hpp"

namespace rlrepro::nn {

enum class DuelingMode { Mean, Max };

// value: 1 x B, advantage: nA x B, q: nA x B (written). No heap allocation.
template <typename T>
void dueling_forward(const Eigen::Ref<const Eigen::Matrix<T, -1, -1>>& value,
                     const Eigen::Ref<const Eigen::Matrix<T, -1, -1>>& advantage, DuelingMode mode,
                     Eigen::Ref<Eigen::Matrix<T, -1, -1>> q) {
  const Eigen::Index n_actions = advantage.rows(), batch = advantage.cols();
  if (value.rows() != 1 || value.cols() != batch || q.rows() != n_actions || q.cols() != batch)
    fail("dueling_forward: shapes value ", value.rows(), "x", value.cols(), ", advantage ", n_actions, "x",
         batch, ", q ", q.rows(), "x", q.cols(), " (expected value 1xB, q nAxB)");
  for (Eigen::Index b = 0; b < batch; ++b) {
    const T centre = mode == DuelingMode::Mean ? advantage.col(b).mean() : advantage.col(b).maxCoeff();
    q.col(b) = advantage.col(b).array() + (value(0, b) - centre);
  }
}

// dq: nA x B (dL/dq); writes dvalue (1 x B) and dadvantage (nA x B). No heap allocation.
template <typename T>
void dueling_backward(const Eigen::Ref<const Eigen::Matrix<T, -1, -1>>& advantage,
                      const Eigen::Ref<const Eigen::Matrix<T, -1, -1>>& dq, DuelingMode mode,
                      Eigen::Ref<Eigen::Matrix<T, -1, -1>> dvalue,
                      Eigen::Ref<Eigen::Matrix<T, -1, -1>> dadvantage) {
  const Eigen::Index n_actions = advantage.rows(), batch = advantage.cols();
  if (dq.rows() != n_actions || dq.cols() != batch || dvalue.rows() != 1 || dvalue.cols() != batch ||
      dadvantage.rows() != n_actions || dadvantage.cols() != batch)
    fail("dueling_backward: shapes advantage ", n_actions, "x", batch, ", dq ", dq.rows(), "x", dq.cols(),
         ", dvalue ", dvalue.rows(), "x", dvalue.cols(), ", dadvantage ", dadvantage.rows(), "x",
         dadvantage.cols());
  for (Eigen::Index b = 0; b < batch; ++b) {
    const T total = dq.col(b).sum();  // every q_a depends on V with coefficient 1
    dvalue(0, b) = total;
    dadvantage.col(b) = dq.col(b);
    if (mode == DuelingMode::Mean) {
      dadvantage.col(b).array() -= total / T(n_actions);
    } else {
      Eigen::Index arg = 0;
      advantage.col(b).maxCoeff(&arg);
      dadvantage(arg, b) -= total;
    }
  }
}

}  // namespace rlrepro::nn
