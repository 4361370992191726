// Sequential: flat parameter storage, copies re-pointing their maps, workspace checks,
// save/load through the archive.
#include <gtest/gtest.h>

#include "core/error.hpp"

#include "core/archive.hpp"
#include "nn/init.hpp"
#include "nn/sequential.hpp"
#include "tests/nn/gradcheck.hpp"

namespace rlrepro::nn {
namespace {

bool maps_point_into(const Sequential<float>& net) {
  const float* p0 = net.params().data();
  const float* p1 = p0 + net.params().size();
  const float* g0 = net.grads().data();
  for (size_t i = 0; i < net.layer_count(); ++i)
    if (const auto* l = std::get_if<Linear<float>>(&net.layer(i))) {
      if (l->weight.data() < p0 || l->bias.data() + l->bias.size() > p1) return false;
      if (l->weight_grad.data() - g0 != l->weight.data() - p0) return false;
    }
  return true;
}

TEST(NnSequential, FlatParametersCoverEveryLayer) {
  Sequential<float> net = make_mlp<float>(17, {256, 256}, 6);
  EXPECT_EQ(net.param_count(), 17 * 256 + 256 + 256 * 256 + 256 + 256 * 6 + 6);
  EXPECT_EQ(net.describe(), "17 -> linear 256 -> relu -> linear 256 -> relu -> linear 6");
  // Writing through the flat vector is visible through the layer's map, and vice versa.
  net.params().setZero();
  auto& l2 = std::get<Linear<float>>(net.layer(2));
  net.params()(17 * 256 + 256 + 3) = 5.0f;  // second Linear, W(3, 0) (column-major)
  EXPECT_EQ(l2.weight(3, 0), 5.0f);
  l2.bias(1) = 7.0f;
  EXPECT_EQ(net.params()(17 * 256 + 256 + 256 * 256 + 1), 7.0f);
}

TEST(NnSequential, CopyRepointsMapsToItsOwnStorage) {
  Sequential<float> net = make_mlp<float>(4, {8}, 2);
  Rng rng(1);
  init_pytorch_default(net, rng);
  Sequential<float> target = net;  // a target network
  EXPECT_TRUE(maps_point_into(target));
  EXPECT_NE(target.params().data(), net.params().data());
  EXPECT_EQ(target.params(), net.params());
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(4, 3);
  auto ws = net.make_workspace(3), wt = target.make_workspace(3);
  const Eigen::MatrixXf y_before = target.forward(x, wt);
  // Changing the online network must not change the copy's outputs ...
  net.params().array() += 1.0f;
  EXPECT_EQ(Eigen::MatrixXf(target.forward(x, wt)), y_before);
  EXPECT_NE(Eigen::MatrixXf(net.forward(x, ws)), y_before);
  // ... and assignment (hard target update) and move keep maps right too.
  target = net;
  EXPECT_TRUE(maps_point_into(target));
  EXPECT_EQ(Eigen::MatrixXf(target.forward(x, wt)), Eigen::MatrixXf(net.forward(x, ws)));
  Sequential<float> moved = std::move(target);
  EXPECT_TRUE(maps_point_into(moved));
  EXPECT_EQ(Eigen::MatrixXf(moved.forward(x, wt)), Eigen::MatrixXf(net.forward(x, ws)));
  std::vector<Sequential<float>> many(3, net);  // vectors of networks (ensembles) copy correctly
  many.push_back(net);
  for (const auto& n : many) EXPECT_TRUE(maps_point_into(n));
}

TEST(NnSequential, ForwardIsDeterministicAndBatchIndependent) {
  Sequential<float> net = make_mlp<float>(5, {16}, 3);
  Rng rng(2);
  init_pytorch_default(net, rng);
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(5, 9);
  auto ws = net.make_workspace(9);
  const Eigen::MatrixXf all = net.forward(x, ws);
  EXPECT_EQ(Eigen::MatrixXf(net.forward(x, ws)), all);
  // Column j of a batch equals the output of that sample alone (up to GEMM vs GEMV rounding).
  for (int j = 0; j < 9; ++j) EXPECT_LT((Eigen::MatrixXf(net.forward(x.col(j), ws)) - all.col(j)).cwiseAbs().maxCoeff(), 1e-5f);
}

TEST(NnSequential, WorkspaceAndShapeErrorsNameTheProblem) {
  Sequential<float> net = make_mlp<float>(5, {4}, 2);
  auto ws = net.make_workspace(4);
  const Eigen::MatrixXf too_big = Eigen::MatrixXf::Zero(5, 5), wrong_rows = Eigen::MatrixXf::Zero(6, 2);
  try {
    net.forward(too_big, ws);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("batch 5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(net.forward(wrong_rows, ws), Error);
  Sequential<float> other = make_mlp<float>(5, {4, 4}, 2);
  EXPECT_THROW(other.forward(Eigen::MatrixXf::Zero(5, 2), ws), Error);
  net.forward(Eigen::MatrixXf::Zero(5, 2), ws);
  EXPECT_THROW(net.backward(ws, Eigen::MatrixXf::Zero(2, 3)), Error);
}

TEST(NnSequential, SaveLoadRoundTripIsExact) {
  const Conv2dSpec s{.in_channels = 2, .in_height = 5, .in_width = 5, .out_channels = 3, .kernel = 3, .padding = 1};
  Sequential<float> net(s.input_size());
  net.conv2d(s).activation(Activation::ReLU).linear(7).activation(Activation::Tanh).linear(2);
  Rng rng(3);
  init_pytorch_default(net, rng);
  ArchiveWriter w;
  net.save(w, "actor.");
  const auto reader = ArchiveReader::from_bytes(w.serialize(), "test.rlrp");
  Sequential<float> restored(s.input_size());
  restored.conv2d(s).activation(Activation::ReLU).linear(7).activation(Activation::Tanh).linear(2);
  restored.load(reader, "actor.");
  EXPECT_EQ(restored.params(), net.params());  // bit-exact
  // Stored in PyTorch's layout: Linear weight [out, in] row-major, conv [OC, C, k, k].
  EXPECT_EQ(reader.shape("actor.layer2.weight"), (std::vector<int64_t>{7, 75}));
  EXPECT_EQ(reader.shape("actor.layer0.weight"), (std::vector<int64_t>{3, 2, 3, 3}));
  const auto w2 = reader.get_vector<float>("actor.layer2.weight");
  const auto& l2 = std::get<Linear<float>>(net.layer(2));
  EXPECT_EQ(w2[1 * 75 + 4], l2.weight(1, 4));
  const auto w0 = reader.get_vector<float>("actor.layer0.weight");
  const auto& c0 = std::get<Conv2d<float>>(net.layer(0));
  EXPECT_EQ(w0[((2 * 2 + 1) * 3 + 0) * 3 + 2], c0.weight(2, (1 * 3 + 0) * 3 + 2));  // [oc=2, c=1, ky=0, kx=2]
}

TEST(NnSequential, LoadShapeMismatchNamesLayerAndBothShapes) {
  Sequential<float> saved = make_mlp<float>(4, {8}, 2);
  ArchiveWriter w;
  saved.save(w, "q.");
  const auto reader = ArchiveReader::from_bytes(w.serialize(), "ckpt.rlrp");
  Sequential<float> other = make_mlp<float>(4, {9}, 2);
  Rng rng(4);
  init_pytorch_default(other, rng);
  const Eigen::VectorXf before = other.params();
  try {
    other.load(reader, "q.");
    FAIL() << "load accepted a mismatched shape";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("ckpt.rlrp"), std::string::npos) << m;
    EXPECT_NE(m.find("layer 0"), std::string::npos) << m;
    EXPECT_NE(m.find("[8,4]"), std::string::npos) << m;
    EXPECT_NE(m.find("[9,4]"), std::string::npos) << m;
  }
  EXPECT_EQ(other.params(), before);  // untouched
  Sequential<float> deeper = make_mlp<float>(4, {8, 8}, 2);
  EXPECT_THROW(deeper.load(reader, "q."), Error);
  EXPECT_THROW(saved.load(reader, "missing."), Error);
  Sequential<double> wrong_dtype = make_mlp<double>(4, {8}, 2);
  EXPECT_THROW(wrong_dtype.load(reader, "q."), Error);
}

}  // namespace
}  // namespace rlrepro::nn
