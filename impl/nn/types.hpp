#pragma once
// Matrix aliases of the nn module. A batch is a matrix of shape features x batch (one sample per
// column); layers read and write through Eigen::Ref so workspace blocks (leftCols(batch)) pass
// without copies, and parameters are Eigen::Map views into one flat vector per network.
#include <Eigen/Core>

namespace rlrepro::nn {

template <typename T> using Mat = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
template <typename T> using Vec = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T> using RowVec = Eigen::Matrix<T, 1, Eigen::Dynamic>;
template <typename T> using MatRef = Eigen::Ref<Mat<T>>;
template <typename T> using ConstMatRef = Eigen::Ref<const Mat<T>>;
template <typename T> using MatMap = Eigen::Map<Mat<T>>;
template <typename T> using VecMap = Eigen::Map<Vec<T>>;
// Per-sample weights (importance weights of prioritized replay): any 1 x B row, strided or not.
template <typename T> using ConstWeightsRef = Eigen::Ref<const RowVec<T>, 0, Eigen::InnerStride<>>;

}  // namespace rlrepro::nn
