#pragma once
// k-step empowerment (Klyubin et al. 2005): E_k(s) = max over distributions of action sequences
// a^k of I(A^k; S_{t+k} | s_t = s), in bits, by Blahut-Arimoto on the k-step channel
// P(s_{t+k} | s, a^k) with its upper/lower-bound stopping rule.
#include <vector>

#include <Eigen/Core>

#include "tabular/mdp.hpp"

namespace rlrepro::tabular {

// Rows: the A^k action sequences (first action most significant); columns: final states.
// Throws Error if A^k exceeds max_sequences (the dense channel holds A^k x S doubles).
Eigen::MatrixXd k_step_channel(const Mdp& mdp, int state, int horizon, long max_sequences = 1L << 16);

struct Empowerment {
  std::vector<double> bits;  // per state
  double max_gap_bits = 0.0;  // largest Blahut-Arimoto bound gap over the states
};
Empowerment empowerment(const Mdp& mdp, int horizon, double tolerance_bits = 1e-9);

}  // namespace rlrepro::tabular
