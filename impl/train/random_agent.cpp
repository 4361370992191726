#include "train/random_agent.hpp"

#include <cmath>

namespace rlrepro {

void sample_uniform_action(const Space& space, Rng& rng, Vec& action) {
  if (space.is_discrete()) {
    action.resize(1);
    action[0] = static_cast<double>(rng.uniform_int(static_cast<uint64_t>(space.n)));
    return;
  }
  action.resize(space.flat_dim());
  for (int i = 0; i < action.size(); ++i) {
    if (!std::isfinite(space.low[i]) || !std::isfinite(space.high[i]))
      fail("cannot sample a uniform action: action bound ", i, " is not finite");
    action[i] = rng.uniform(space.low[i], space.high[i]);
  }
}

namespace {

struct RandomConfig : AgentConfig {
  ParamSet ps{"random"};
  ParamSet& params() override { return ps; }
};

class RandomAgent : public Agent {
 public:
  RandomAgent(const Space& act, uint64_t seed) : act_(act), rng_(seed, 0) {}
  void act(const Vec&, Vec& action, bool) override { sample_uniform_action(act_, rng_, action); }
  void observe(const Transition&) override {}
  void update(int64_t, Diagnostics&) override {}
  void save(ArchiveWriter& w) const override { put_rng_state(w, "agent.rng", rng_.state()); }
  void load(const ArchiveReader& r) override { rng_.set_state(get_rng_state(r, "agent.rng")); }

 private:
  Space act_;
  Rng rng_;
};

}  // namespace

std::unique_ptr<AgentConfig> make_random_agent_config() { return std::make_unique<RandomConfig>(); }

std::unique_ptr<Agent> make_random_agent(AgentConfig&, const Space&, const Space& act, uint64_t seed) {
  return std::make_unique<RandomAgent>(act, seed);
}

}  // namespace rlrepro
