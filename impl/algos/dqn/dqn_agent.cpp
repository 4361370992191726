#include "algos/dqn/dqn_agent.hpp"

#include <cmath>

#include "algos/common/finite.hpp"
#include "core/error.hpp"

namespace rlrepro::algos {

namespace {

QNetworkSpec network_spec(const DqnSettings& s, const Space& obs_space, const Space& act_space) {
  if (obs_space.is_discrete()) fail("dqn: the observation space is discrete; DQN needs a Box (vector or C,H,W image)");
  if (!act_space.is_discrete()) fail("dqn: the action space is a Box; the DQN family needs Discrete actions");
  QNetworkSpec n;
  n.obs_shape = obs_space.shape;
  if (n.obs_shape.empty()) n.obs_shape = {obs_space.flat_dim()};
  n.n_actions = act_space.n;
  n.hidden = s.hidden;
  n.conv_channels = s.conv_channels;
  n.conv_kernel = s.conv_kernel;
  n.dueling = s.dueling;
  return n;
}

const DqnSettings& validated(const DqnSettings& s) {
  s.validate();
  return s;
}

}  // namespace

DqnAgent::DqnAgent(const DqnSettings& settings, const Space& obs_space, const Space& act_space, uint64_t seed)
    : s_(validated(settings).scaled()), obs_dim_(obs_space.flat_dim()), n_actions_(act_space.n),
      init_rng_(seed, 1), act_rng_(seed, 2), eval_rng_(seed, 3), replay_rng_(seed, 4),
      core_(s_, network_spec(s_, obs_space, act_space), s_.batch_size, init_rng_),
      schedule_{s_.eps_start, s_.eps_end, s_.eps_decay_start, s_.eps_decay_steps},
      replay_(obs_dim_, 1, static_cast<size_t>(s_.buffer_size)), batch_(obs_dim_, 1, s_.batch_size) {
  act_pass_ = core_.online().make_pass(1);
  obs1_ = nn::Mat<float>::Zero(obs_dim_, 1);
  if (s_.heldout_states > 0) {
    heldout_pass_ = core_.online().make_pass(s_.heldout_states);
    heldout_ = nn::Mat<float>::Zero(obs_dim_, s_.heldout_states);
  }
}

std::vector<std::string> DqnAgent::diagnostic_names() const {
  return {"loss", "q_mean", "target_mean", "grad_norm", "epsilon", "heldout_max_q"};
}

void DqnAgent::act(const Vec& obs, Vec& action, bool explore) {
  if (obs.size() != obs_dim_) fail("dqn: observation has ", obs.size(), " entries, expected ", obs_dim_);
  action.resize(1);
  const double eps = explore ? schedule_(observed_) : s_.eval_epsilon;
  Rng& rng = explore ? act_rng_ : eval_rng_;
  if (eps > 0 && rng.uniform() < eps) {
    action(0) = static_cast<double>(rng.uniform_int(static_cast<uint64_t>(n_actions_)));
    return;
  }
  obs1_.col(0) = obs.cast<float>();
  const auto q = core_.online().forward(obs1_, act_pass_);
  require_all_finite(q, "dqn Q-values of the acting state");
  Eigen::Index a = 0;
  q.col(0).maxCoeff(&a);
  action(0) = static_cast<double>(a);
}

void DqnAgent::observe(const Transition& t) {
  if (t.action.size() != 1) fail("dqn: action has ", t.action.size(), " entries; expected the index as a 1-vector");
  const double a = t.action(0);
  if (!(a >= 0 && a < n_actions_) || a != std::floor(a))
    fail("dqn: action ", a, " at step ", observed_ + 1, " is not an index in [0, ", n_actions_, ")");
  // Only `terminated` is stored: a truncated step bootstraps from next_obs.
  replay_.add(t.obs, t.action, t.reward, t.next_obs, t.terminated);
  if (heldout_count_ < s_.heldout_states) heldout_.col(heldout_count_++) = t.obs.cast<float>();
  ++observed_;
}

void DqnAgent::update(int64_t env_step, Diagnostics& diag) {
  const int B = s_.batch_size;
  if (env_step % s_.train_every == 0 && env_step >= s_.learning_starts && replay_.size() >= static_cast<size_t>(B)) {
    for (int g = 0; g < s_.gradient_steps; ++g) {
      replay_.sample(B, replay_rng_, batch_);
      const DqnBatch<float> view{batch_.obs.leftCols(B), batch_.action.leftCols(B), batch_.next_obs.leftCols(B),
                                 batch_.reward.head(B), batch_.terminated.head(B)};
      core_.update(view, stats_);
      diag.add("loss", stats_.loss);
      diag.add("q_mean", stats_.q_mean);
      diag.add("target_mean", stats_.target_mean);
      diag.add("grad_norm", stats_.grad_norm);
      diag.add("epsilon", schedule_(observed_));
    }
  }
  if (env_step % s_.target_update_every == 0) {
    core_.sync_target();
    ++target_syncs_;
  }
}

double DqnAgent::heldout_max_q() {
  if (s_.heldout_states <= 0 || heldout_count_ < s_.heldout_states) return std::nan("");
  const auto q = core_.online().forward(heldout_, heldout_pass_);
  double sum = 0;
  for (Eigen::Index j = 0; j < q.cols(); ++j) sum += q.col(j).maxCoeff();
  return sum / static_cast<double>(q.cols());
}

void DqnAgent::evaluation_diagnostics(Diagnostics& diag) {
  const double v = heldout_max_q();
  if (std::isfinite(v)) diag.add("heldout_max_q", v);
}

UpdateCost DqnAgent::update_cost() const {
  UpdateCost c;
  const int B = s_.batch_size;
  const auto& net = core_.online().net();
  add_forward(core_.target().net(), B, c);
  if (s_.double_q) add_forward(net, B, c);
  add_forward(net, B, c);
  add_backward(net, B, true, 0, c);
  UpdateCost total;
  for (int g = 0; g < s_.gradient_steps; ++g) total.gemms.insert(total.gemms.end(), c.gemms.begin(), c.gemms.end());
  return total;
}

void DqnAgent::save(ArchiveWriter& w) const {
  core_.save(w, "agent.dqn.");
  replay_.save(w, "agent.replay");
  put_rng_state(w, "agent.rng.init", init_rng_.state());
  put_rng_state(w, "agent.rng.act", act_rng_.state());
  put_rng_state(w, "agent.rng.eval", eval_rng_.state());
  put_rng_state(w, "agent.rng.replay", replay_rng_.state());
  w.put_i64("agent.observed", observed_);
  w.put_i64("agent.target_syncs", target_syncs_);
  w.put_i64("agent.heldout_count", heldout_count_);
  if (s_.heldout_states > 0)
    w.put_array("agent.heldout_states", heldout_.data(), {heldout_.cols(), heldout_.rows()});
}

void DqnAgent::load(const ArchiveReader& r) {
  core_.load(r, "agent.dqn.");
  replay_.load(r, "agent.replay");
  init_rng_.set_state(get_rng_state(r, "agent.rng.init"));
  act_rng_.set_state(get_rng_state(r, "agent.rng.act"));
  eval_rng_.set_state(get_rng_state(r, "agent.rng.eval"));
  replay_rng_.set_state(get_rng_state(r, "agent.rng.replay"));
  observed_ = r.get_i64("agent.observed");
  target_syncs_ = r.get_i64("agent.target_syncs");
  const int64_t count = r.get_i64("agent.heldout_count");
  if (count < 0 || count > s_.heldout_states)
    fail(r.source_name(), ": agent.heldout_count = ", count, " but this agent keeps ", s_.heldout_states, " states");
  heldout_count_ = static_cast<int>(count);
  if (s_.heldout_states > 0)
    r.get_array("agent.heldout_states", heldout_.data(), {heldout_.cols(), heldout_.rows()});
}

std::unique_ptr<Agent> make_dqn_agent(const DqnSettings& settings, const Space& obs, const Space& act, uint64_t seed) {
  return std::make_unique<DqnAgent>(settings, obs, act, seed);
}

}  // namespace rlrepro::algos

namespace rlrepro {

void register_dqn_algos(std::vector<AlgoEntry>& registry) {
  using algos::DqnConfig;
  using algos::DqnSettings;
  const auto add = [&](std::string name, std::string description, DqnSettings defaults) {
    registry.push_back(algo_entry<DqnConfig>(std::move(name), std::move(description), defaults, algos::make_dqn_agent));
  };
  const auto variant = [](DqnSettings s, bool double_q, bool dueling) {
    s.double_q = double_q;
    s.dueling = dueling;
    return s;
  };
  const DqnSettings nature = algos::nature_dqn_settings();
  const DqnSettings minatar = algos::minatar_dqn_settings();
  const std::string nature_src = " (defaults: Nature DQN, Mnih et al. 2015)";
  const std::string minatar_src = " (defaults: MinAtar's example DQN, Young & Tian 2019)";
  add("dqn", "DQN: max of the target net" + nature_src, variant(nature, false, false));
  add("ddqn", "Double DQN (van Hasselt et al. 2016): online argmax, target value" + nature_src, variant(nature, true, false));
  add("dueling", "Dueling DQN (Wang et al. 2016): V + A - mean A" + nature_src, variant(nature, false, true));
  add("d3qn", "D3QN: dueling head and Double DQN target" + nature_src, variant(nature, true, true));
  add("dqn-minatar", "DQN" + minatar_src, variant(minatar, false, false));
  add("ddqn-minatar", "Double DQN" + minatar_src, variant(minatar, true, false));
  add("dueling-minatar", "Dueling DQN" + minatar_src, variant(minatar, false, true));
  add("d3qn-minatar", "D3QN" + minatar_src, variant(minatar, true, true));
  add("dqn-zoo-cartpole", "DQN with RL Baselines3 Zoo's tuned CartPole-v1 settings (hyperparams/dqn.yml)",
      algos::zoo_cartpole_dqn_settings());
}

}  // namespace rlrepro
