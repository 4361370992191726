// Once workspaces exist, a training step's network work (forward, loss, backward with dL/dx,
// dueling) performs no heap allocation: counted with the replaced allocator at batch 256.
#include <vector>

#include <gtest/gtest.h>

#include "core/cpu_cache.hpp"
#include "nn/dueling.hpp"
#include "nn/init.hpp"
#include "nn/loss.hpp"
#include "nn/sequential.hpp"
#include "tests/support/heap_counter.hpp"

namespace rlrepro::nn {
namespace {

using rlrepro::testing::start_counting_allocations;
using rlrepro::testing::stop_counting_allocations;

TEST(NnNoAlloc, CounterSeesAllocations) {
  // Positive control: the counter must see an ordinary allocation, or a zero below means nothing.
  start_counting_allocations();
  std::vector<float>* v = new std::vector<float>(1000, 1.0f);
  Eigen::MatrixXf m = Eigen::MatrixXf::Ones(64, 64);
  const long n = stop_counting_allocations();
  EXPECT_GE(n, 3) << "new + vector storage + Eigen matrix";
  EXPECT_EQ(m.sum() + (*v)[3], 64 * 64 + 1.0f);
  delete v;
}

// One off-policy-style update: forward, Huber/MSE loss, backward with input gradients.
template <typename Net>
long allocations_of_updates(Net& net, int batch, int repeats) {
  Rng rng(1);
  init_pytorch_default(net, rng);
  auto ws = net.make_workspace(256);
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(net.input_dim(), batch);
  const Eigen::MatrixXf target = Eigen::MatrixXf::Random(net.output_dim(), batch);
  const Eigen::RowVectorXf weights = Eigen::RowVectorXf::Constant(batch, 0.5f);
  Eigen::MatrixXf dy(net.output_dim(), batch), dx(net.input_dim(), batch);
  float total = 0;
  auto step = [&] {
    net.zero_grad();
    auto y = net.forward(x, ws);
    total += huber_loss<float>(y, target, weights, dy);
    total += mse_loss<float>(y, target, dy);
    net.backward(ws, dy, dx);
    net.backward(ws, dy);
  };
  step();  // warm-up outside the count (nothing is expected to be lazily allocated, but be fair)
  start_counting_allocations();
  for (int i = 0; i < repeats; ++i) step();
  const long n = stop_counting_allocations();
  EXPECT_TRUE(std::isfinite(total));
  return n;
}

TEST(NnNoAlloc, MlpForwardBackwardBatch256) {
  configure_eigen_caches();
  Sequential<float> net = make_mlp<float>(17, {256, 256}, 6);
  EXPECT_EQ(allocations_of_updates(net, 256, 3), 0);
  Sequential<float> small = make_mlp<float>(17, {64, 64}, 6, Activation::Tanh, Activation::Tanh);
  EXPECT_EQ(allocations_of_updates(small, 100, 3), 0);  // batch below the workspace's maximum
  EXPECT_EQ(allocations_of_updates(small, 1, 3), 0);    // acting: a single observation
}

TEST(NnNoAlloc, ConvNetForwardBackwardBatch256) {
  configure_eigen_caches();
  // The MinAtar DQN: 10x10x4 -> conv 3x3 16 -> relu -> 128 -> relu -> 6.
  const Conv2dSpec s{.in_channels = 4, .in_height = 10, .in_width = 10, .out_channels = 16, .kernel = 3};
  Sequential<float> net = make_conv_net<float>(s, {128}, 6);
  EXPECT_EQ(allocations_of_updates(net, 256, 2), 0);
}

TEST(NnNoAlloc, DuelingBatch256) {
  const Eigen::MatrixXf value = Eigen::MatrixXf::Random(1, 256), adv = Eigen::MatrixXf::Random(6, 256);
  Eigen::MatrixXf q(6, 256), dv(1, 256), da(6, 256);
  start_counting_allocations();
  for (DuelingMode mode : {DuelingMode::Mean, DuelingMode::Max}) {
    dueling_forward<float>(value, adv, mode, q);
    dueling_backward<float>(adv, q, mode, dv, da);
  }
  EXPECT_EQ(stop_counting_allocations(), 0);
  EXPECT_TRUE(q.allFinite() && da.allFinite());
}

}  // namespace
}  // namespace rlrepro::nn
