#pragma once
// The random streams and the update counter every replay-based actor-critic agent (SAC, SPAC, EAC)
// keeps, with their checkpoint entries, so each agent's save/load names only its own parts:
//   init    network initialisation (stream 1 of the agent seed)
//   act     exploration samples of the policy (stream 2)
//   replay  minibatch indices (stream 3)
//   noise   reparameterisation noise of the updates (stream 4)
// Entries: agent.rng.{init,act,replay,noise} and agent.updates, as the agents wrote them before
// this helper, so older checkpoints still load.
#include <cstdint>

#include "core/archive.hpp"
#include "core/rng.hpp"

namespace rlrepro::algos {

struct AgentStreams {
  Rng init, act, replay, noise;
  int64_t updates = 0;

  explicit AgentStreams(uint64_t seed) : init(seed, 1), act(seed, 2), replay(seed, 3), noise(seed, 4) {}

  void save(ArchiveWriter& w) const {
    put_rng_state(w, "agent.rng.init", init.state());
    put_rng_state(w, "agent.rng.act", act.state());
    put_rng_state(w, "agent.rng.replay", replay.state());
    put_rng_state(w, "agent.rng.noise", noise.state());
    w.put_i64("agent.updates", updates);
  }

  void load(const ArchiveReader& r) {
    init.set_state(get_rng_state(r, "agent.rng.init"));
    act.set_state(get_rng_state(r, "agent.rng.act"));
    replay.set_state(get_rng_state(r, "agent.rng.replay"));
    noise.set_state(get_rng_state(r, "agent.rng.noise"));
    updates = r.get_i64("agent.updates");
  }
};

}  // namespace rlrepro::algos
