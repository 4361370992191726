#pragma once
// A finite MDP: S states, A actions, transition probabilities P(s'|s,a), rewards R(s,a), discount
// gamma. The JSON form is {"states", "actions", "gamma", "P": [S][A][S], "R": [S][A]}.
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

namespace rlrepro::tabular {

struct Mdp {
  int states = 0;
  int actions = 0;
  double gamma = 0.9;
  std::vector<double> transition;  // index (s * actions + a) * states + s'
  std::vector<double> reward;      // index s * actions + a

  Mdp() = default;
  Mdp(int num_states, int num_actions, double discount);

  double& P(int s, int a, int next) { return transition[(size_t(s) * actions + a) * states + next]; }
  double P(int s, int a, int next) const { return transition[(size_t(s) * actions + a) * states + next]; }
  const double* row(int s, int a) const { return &transition[(size_t(s) * actions + a) * states]; }
  double& R(int s, int a) { return reward[size_t(s) * actions + a]; }
  double R(int s, int a) const { return reward[size_t(s) * actions + a]; }
};

// Throws Error naming the first offending state/action: shapes, negative or non-finite entries,
// rows of P that do not sum to 1 within 1e-9, gamma outside [0, 1).
void validate(const Mdp& mdp);

nlohmann::json to_json(const Mdp& mdp);
Mdp mdp_from_json(const nlohmann::json& j);  // validates; errors name the field
Mdp load_mdp(const std::filesystem::path& path);
void save_mdp(const std::filesystem::path& path, const Mdp& mdp);

}  // namespace rlrepro::tabular
