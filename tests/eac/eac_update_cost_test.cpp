// The GEMM list behind `rlrepro bench update --algo eac`'s FLOP figure, against an independent count:
// per network, 2 m n k per product from the layer sizes the settings imply (not from the networks
// or gemm_cost.hpp), summed over the passes that EacCore::update runs; and the same total by hand.
#include <vector>

#include <gtest/gtest.h>

#include "algos/eac/eac_core.hpp"
#include "support.hpp"

namespace rlrepro::algos {
namespace {

// FLOPs per batch column of an MLP with layer widths dims (input first, output last).
double forward_flops(const std::vector<int>& dims) {
  double f = 0;
  for (size_t i = 0; i + 1 < dims.size(); ++i) f += 2.0 * dims[i] * dims[i + 1];
  return f;
}
// dL/dW of every layer equals the forward count; dL/dx of the layers above the first likewise,
// without layer 0's term; layer 0's input gradient restricted to `rows` input rows.
double weight_grad_flops(const std::vector<int>& dims) { return forward_flops(dims); }
double hidden_input_grad_flops(const std::vector<int>& dims) { return forward_flops(dims) - 2.0 * dims[0] * dims[1]; }
double first_layer_input_grad_flops(const std::vector<int>& dims, int rows) { return 2.0 * rows * dims[1]; }

TEST(EacUpdateCost, CountsEveryGemmOfTheFiveNetworksAndBothModels) {
  const int obs = 3, act = 2, B = 6;
  EacSettings s = eac_testing::tiny_settings();  // hidden 5,4; model_hidden 6,5; twin Q
  ASSERT_EQ(s.hidden, (std::vector<int>{5, 4}));
  ASSERT_EQ(s.model_hidden, (std::vector<int>{6, 5}));
  Rng init(1);
  EacCore<double> core(s, obs, act, B, init);

  const std::vector<int> pi = {obs, 5, 4, 2 * act}, q = {obs + act, 5, 4, 1}, v = {obs, 5, 4, 1};
  const std::vector<int> model = {obs + act, 6, 5, 2 * obs}, inverse = {2 * obs, 6, 5, 2 * act};
  const auto full_backward = [](const std::vector<int>& d) { return weight_grad_flops(d) + hidden_input_grad_flops(d); };
  const auto input_backward = [](const std::vector<int>& d, int rows) {
    return hidden_input_grad_flops(d) + first_layer_input_grad_flops(d, rows);
  };
  const double per_column =
      forward_flops(model) + full_backward(model)                                   // J_P (eq. 12)
      + forward_flops(pi) + forward_flops(model) + forward_flops(inverse)          // u, s^, p_chi(u|s, s^)
      + 2 * forward_flops(q)                                                        // Q_1, Q_2 at a~
      // dJ_pi/da~: each sample's gradient passes through its minimum critic only, so the two critics'
      // action-gradient passes cover the B columns once between them
      + input_backward(q, act) + input_backward(inverse, obs) + input_backward(model, act)
      + full_backward(pi)                                                           // J_pi (eq. 13)
      + full_backward(inverse)                                                      // J_p (eq. 14)
      + forward_flops(v) + full_backward(v) + forward_flops(v)                      // J_V, Vbar(s')
      + 2 * (forward_flops(q) + full_backward(q));                                  // J_Q_1, J_Q_2
  // By hand, per column: J_P 180 + 300; sampling 102 + 180 + 172 + 196; dJ_pi/da~ 68 + 136 + 144;
  // policy 174; inverse 272; V 78 + 126 + 78; critics 2 * 244: 2694.
  EXPECT_DOUBLE_EQ(per_column, 2694.0);
  EXPECT_DOUBLE_EQ(core.update_cost(B).flops(), per_column * B);
}

TEST(EacUpdateCost, OneCriticDropsTheSecondCriticsPasses) {
  const int obs = 3, act = 2, B = 4;
  EacSettings s = eac_testing::tiny_settings();
  Rng init(2);
  EacCore<double> twin(s, obs, act, B, init);
  s.twin_q = false;
  EacCore<double> single(s, obs, act, B, init);
  // Q 5-5-4-1: forward 98 at a~ and its own loss 98 + 98 + 48, per column; the action gradient (48 + 20)
  // runs once per column with one critic or two.
  EXPECT_DOUBLE_EQ(twin.update_cost(B).flops() - single.update_cost(B).flops(), (98.0 + 244.0) * B);
}

}  // namespace
}  // namespace rlrepro::algos
