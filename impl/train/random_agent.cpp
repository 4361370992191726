#include "train/random_agent.hpp"

#include <cmath>

namespace rlrepro {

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
