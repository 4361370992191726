#include "tabular/empowerment.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "tabular/blahut_arimoto.hpp"

namespace rlrepro::tabular {

Eigen::MatrixXd k_step_channel(const Mdp& mdp, int state, int horizon, long max_sequences) {
  if (horizon < 1) fail("empowerment: horizon must be at least 1, got ", horizon);
  if (state < 0 || state >= mdp.states) fail("empowerment: state ", state, " outside [0, ", mdp.states, ")");
  long sequences = 1;
  for (int k = 0; k < horizon; ++k) {
    sequences *= mdp.actions;
    if (sequences > max_sequences)
      fail("empowerment: horizon ", horizon, " with ", mdp.actions, " actions exceeds ", max_sequences, " action sequences");
  }
  // Row block of the sequences of length k, built from those of length k-1 by one more action.
  Eigen::MatrixXd dist = Eigen::MatrixXd::Zero(1, mdp.states);
  dist(0, state) = 1.0;
  for (int k = 0; k < horizon; ++k) {
    Eigen::MatrixXd next = Eigen::MatrixXd::Zero(dist.rows() * mdp.actions, mdp.states);
    for (Eigen::Index i = 0; i < dist.rows(); ++i)
      for (int s = 0; s < mdp.states; ++s) {
        const double w = dist(i, s);
        if (w == 0.0) continue;
        for (int a = 0; a < mdp.actions; ++a) {
          const double* row = mdp.row(s, a);
          for (int n = 0; n < mdp.states; ++n) next(i * mdp.actions + a, n) += w * row[n];
        }
      }
    dist = std::move(next);
  }
  return dist;
}

Empowerment empowerment(const Mdp& mdp, int horizon, double tolerance_bits) {
  validate(mdp);
  Empowerment out;
  for (int s = 0; s < mdp.states; ++s) {
    const Eigen::MatrixXd channel = k_step_channel(mdp, s, horizon);
    // Drop unreachable final states: they carry no information and only cost time.
    std::vector<Eigen::Index> reachable;
    for (Eigen::Index n = 0; n < channel.cols(); ++n) {
      bool reached = false;  // a plain loop: GCC 12 warns falsely on Eigen's AVX-512 maxCoeff
      for (Eigen::Index i = 0; i < channel.rows() && !reached; ++i) reached = channel(i, n) > 0.0;
      if (reached) reachable.push_back(n);
    }
    Eigen::MatrixXd w(channel.rows(), Eigen::Index(reachable.size()));
    for (size_t j = 0; j < reachable.size(); ++j) w.col(Eigen::Index(j)) = channel.col(reachable[j]);
    const auto c = channel_capacity_bits(w, tolerance_bits);
    out.bits.push_back(c.bits);
    out.max_gap_bits = std::max(out.max_gap_bits, c.gap_bits);
  }
  return out;
}

}  // namespace rlrepro::tabular
