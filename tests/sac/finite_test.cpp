// all_finite, the divergence check run on every parameter vector after every update: the
// vectorised loop for contiguous vectors and the element loop for everything else must agree with
// std::isfinite applied to each entry (the reference), wherever the bad value sits.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "algos/common/finite.hpp"

namespace rlrepro::algos {
namespace {

template <typename T>
void check_vector_kinds() {
  const T inf = std::numeric_limits<T>::infinity(), nan = std::numeric_limits<T>::quiet_NaN();
  for (Eigen::Index n : {1, 7, 16, 17, 100, 4545}) {
    Eigen::Matrix<T, Eigen::Dynamic, 1> v(n);
    for (Eigen::Index i = 0; i < n; ++i) v(i) = T(i % 5) - T(2);
    v(n / 2) = std::numeric_limits<T>::max();
    v(0) = -std::numeric_limits<T>::denorm_min();
    EXPECT_TRUE(all_finite(v)) << n;
    EXPECT_TRUE(all_finite(v.transpose())) << n;  // a row: not the contiguous-vector path's type
    for (Eigen::Index at : {Eigen::Index(0), n / 2, n - 1})
      for (T bad : {inf, -inf, nan}) {
        const T keep = v(at);
        v(at) = bad;
        EXPECT_FALSE(all_finite(v)) << n << " " << at << " " << bad;
        EXPECT_FALSE(all_finite(v.transpose())) << n << " " << at;
        EXPECT_THROW(require_all_finite(v, "test vector"), DivergenceError);
        v(at) = keep;
      }
  }
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic> m = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>::Ones(4, 3);
  EXPECT_TRUE(all_finite(m));
  m(3, 2) = nan;
  EXPECT_FALSE(all_finite(m));
}

TEST(AllFinite, AgreesWithIsfiniteFloat) { check_vector_kinds<float>(); }
TEST(AllFinite, AgreesWithIsfiniteDouble) { check_vector_kinds<double>(); }

}  // namespace
}  // namespace rlrepro::algos
