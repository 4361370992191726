// step(), clipping and target updates must not touch the heap once buffers exist: a training
// update runs them hundreds of thousands of times. Checked with the malloc-counting replacement in
// heap_counter.cpp, whose own sensitivity is checked first.
#include <gtest/gtest.h>

#include <string>

#include "tests/support/heap_counter.hpp"
#include "optim/adam.hpp"
#include "optim/grad_clip.hpp"
#include "optim/rmsprop.hpp"
#include "optim/target_update.hpp"

namespace rlrepro::optim {
namespace {

using testing::HeapCounter;

TEST(NoAllocation, CounterSeesEigenAndOperatorNew) {
  {
    HeapCounter counter;
    Vector<float> v(1000);
    v.setZero();
    EXPECT_GE(counter.allocations(), 1);
  }
  {
    HeapCounter counter;
    auto s = std::make_unique<std::string>(100, 'x');
    EXPECT_GE(counter.allocations(), 1);
  }
}

template <typename T>
void expect_updates_allocation_free() {
  const Eigen::Index n = 70000;  // about a 256-256 MLP
  Vector<T> params = Vector<T>::Constant(n, T(0.1)), grads = Vector<T>::Constant(n, T(0.5));
  Vector<T> second_grads = Vector<T>::Constant(100, T(2));
  Vector<T> target = Vector<T>::Zero(n);
  Adam<T> adam(n, AdamConfig{.weight_decay = 1e-2});
  Rmsprop<T> rms(n, minatar_dqn_rmsprop());
  Rmsprop<T> rms_plain(n);
  Optimizer<T>& through_base = adam;
  const T* params_storage = params.data();
  const T* m_storage = adam.exp_avg().data();

  HeapCounter counter;
  for (int s = 0; s < 3; ++s) {
    adam.step(params, grads);
    through_base.step(params, grads);
    rms.step(params, grads);
    rms_plain.step(params, grads);
    clip_grad_norm(1.0, grads);
    clip_grad_norm(1.0, grads, second_grads);
    clip_grad_norm(1.0, Eigen::Map<Vector<T>>(grads.data(), 10), grads.segment(10, 20));
    soft_update(target, params, 0.005);
    soft_update(target.head(10), params.tail(10), 0.5);
    hard_update(target, params);
  }
  EXPECT_EQ(counter.allocations(), 0);
  EXPECT_EQ(params.data(), params_storage);
  EXPECT_EQ(adam.exp_avg().data(), m_storage);
}

TEST(NoAllocation, UpdatesFloat) { expect_updates_allocation_free<float>(); }
TEST(NoAllocation, UpdatesDouble) { expect_updates_allocation_free<double>(); }

}  // namespace
}  // namespace rlrepro::optim
