// rlrepro tabular: solve finite MDPs with the hard/soft/sparse/empowered operators, compute k-step
// empowerment, and generate MDP files (chain, grid, garnet).
#include <iostream>
#include <optional>

#include "command_registry.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "tabular/empowerment.hpp"
#include "tabular/generators.hpp"
#include "tabular/operators.hpp"

namespace {

namespace tb = rlrepro::tabular;

nlohmann::json matrix_json(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    std::vector<double> row(size_t(m.cols()));
    for (Eigen::Index j = 0; j < m.cols(); ++j) row[size_t(j)] = m(i, j);
    out.push_back(row);
  }
  return out;
}

rlrepro::cli::CommandRegistrar reg_parent("", 20, [](CLI::App& app) {
  auto* cmd = app.add_subcommand("tabular", "Finite MDPs: Bellman operators, empowerment, generators");
  cmd->require_subcommand(1);
});

rlrepro::cli::CommandRegistrar reg_solve("tabular", 0, [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand("solve", "Value iteration with one operator; prints {V, Q, pi, iterations, residual}");
  struct Opts {
    std::string mdp, op = "hard";
    std::optional<double> gamma;
    double alpha = 1.0, beta = 1.0, tol = 1e-10;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--mdp", o->mdp, "MDP JSON file")->required();
  cmd->add_option("--operator", o->op, "hard | soft | sparse | empowered")->check(CLI::IsMember({"hard", "soft", "sparse", "empowered"}));
  cmd->add_option("--gamma", o->gamma, "Discount (overrides the file)");
  cmd->add_option("--alpha", o->alpha, "soft/sparse: temperature; empowered: reward scale");
  cmd->add_option("--beta", o->beta, "empowered: empowerment scale");
  cmd->add_option("--tol", o->tol, "Stop when sup |V - V*| is provably below this");
  cmd->callback([o] {
    tb::Mdp mdp = tb::load_mdp(o->mdp);
    if (o->gamma) {
      mdp.gamma = *o->gamma;
      tb::validate(mdp);
    }
    const tb::OperatorParams params{tb::parse_operator(o->op), o->alpha, o->beta, std::min(1e-12, o->tol * 1e-2)};
    const tb::Solution s = tb::value_iteration(mdp, params, o->tol);
    nlohmann::json out = {{"V", std::vector<double>(s.V.data(), s.V.data() + s.V.size())},
                          {"Q", matrix_json(s.Q)}, {"pi", matrix_json(s.pi)},
                          {"iterations", s.iterations}, {"residual", s.residual}};
    std::cout << out.dump(2) << "\n";
  });
});

rlrepro::cli::CommandRegistrar reg_emp("tabular", 1, [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand("empowerment", "k-step empowerment of every state (Blahut-Arimoto, bits)");
  struct Opts {
    std::string mdp;
    int horizon = 1;
    double tol = 1e-9;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("--mdp", o->mdp, "MDP JSON file")->required();
  cmd->add_option("--horizon", o->horizon, "Number of steps k")->check(CLI::PositiveNumber);
  cmd->add_option("--tol", o->tol, "Bound-gap tolerance in bits");
  cmd->callback([o] {
    const auto e = tb::empowerment(tb::load_mdp(o->mdp), o->horizon, o->tol);
    std::cout << nlohmann::json{{"empowerment_bits", e.bits}, {"gap", e.max_gap_bits}}.dump(2) << "\n";
  });
});

rlrepro::cli::CommandRegistrar reg_gen("tabular", 2, [](CLI::App& parent) {
  auto* cmd = parent.add_subcommand("generate", "Write an MDP file: chain | grid | garnet");
  struct Opts {
    std::string kind, out;
    int states = 5, actions = 3, branching = 2, width = 4, height = 4;
    double slip = 0.0, gamma = 0.9;
    uint64_t seed = 0;
    bool torus = false;
  };
  auto o = std::make_shared<Opts>();
  cmd->add_option("kind", o->kind, "chain | grid | garnet")->required()->check(CLI::IsMember({"chain", "grid", "garnet"}));
  cmd->add_option("--out", o->out, "Output file (default: standard output)");
  cmd->add_option("--states", o->states, "chain, garnet: number of states");
  cmd->add_option("--actions", o->actions, "garnet: number of actions");
  cmd->add_option("--branching", o->branching, "garnet: next states per (s, a)");
  cmd->add_option("--seed", o->seed, "garnet: seed");
  cmd->add_option("--width", o->width, "grid: width");
  cmd->add_option("--height", o->height, "grid: height");
  cmd->add_option("--slip", o->slip, "grid: probability that a random action replaces the chosen one");
  cmd->add_flag("--torus", o->torus, "grid: wrap around the edges");
  cmd->add_option("--gamma", o->gamma, "Discount");
  cmd->callback([o] {
    tb::Mdp mdp = o->kind == "chain"  ? tb::make_chain(o->states, o->gamma)
                  : o->kind == "grid" ? tb::make_grid(o->width, o->height, o->slip, o->gamma, o->torus)
                                      : tb::make_garnet(o->states, o->actions, o->branching, o->seed, o->gamma);
    if (o->out.empty()) {
      std::cout << tb::to_json(mdp).dump() << "\n";
    } else {
      tb::save_mdp(o->out, mdp);
    }
  });
});

}  // namespace
