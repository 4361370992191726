// Instantiates the dueling aggregation for the two scalar types the project uses, so a change to
// the header is compiled once here even before any user exists.
#include "nn/dueling.hpp"

namespace rlrepro::nn {
template void dueling_forward<float>(const Eigen::Ref<const Eigen::MatrixXf>&, const Eigen::Ref<const Eigen::MatrixXf>&,
                                     DuelingMode, Eigen::Ref<Eigen::MatrixXf>);
template void dueling_forward<double>(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::MatrixXd>&,
                                      DuelingMode, Eigen::Ref<Eigen::MatrixXd>);
template void dueling_backward<float>(const Eigen::Ref<const Eigen::MatrixXf>&, const Eigen::Ref<const Eigen::MatrixXf>&,
                                      DuelingMode, Eigen::Ref<Eigen::MatrixXf>, Eigen::Ref<Eigen::MatrixXf>);
template void dueling_backward<double>(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::MatrixXd>&,
                                       DuelingMode, Eigen::Ref<Eigen::MatrixXd>, Eigen::Ref<Eigen::MatrixXd>);
}  // namespace rlrepro::nn
