#pragma once
// The save/load round trip of an Agent (every registered algorithm: tests/train; with more settings
// in tests/spac and tests/eac), through the interface the
// trainer's checkpoints and --save-agent use. The expected values come from the original agent
// itself: after a short training, the loaded copy (built from another seed, so nothing it needs can
// come from its own construction) must save to the same bytes, give bit-identical deterministic and
// exploring actions, and after one more update on both from the same replay and RNG state, both
// saved states (parameters, optimiser moments, replay, generators) must be byte for byte equal,
// with equal diagnostics. differing_entries names the keys behind a failed byte comparison.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "algos/agent.hpp"
#include "core/archive.hpp"

namespace rlrepro::testing_round_trip {

template <typename T>
bool same_array(const ArchiveReader& ra, const ArchiveReader& rb, const std::string& key) {
  const auto x = ra.get_vector<T>(key), y = rb.get_vector<T>(key);
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(T)) == 0;
}

// Keys whose entries differ (bitwise), or that one archive lacks: names what a failed byte
// comparison of two saved agents is about.
inline std::vector<std::string> differing_entries(const ArchiveWriter& a, const ArchiveWriter& b) {
  const auto ra = ArchiveReader::from_bytes(a.serialize(), "a"), rb = ArchiveReader::from_bytes(b.serialize(), "b");
  std::vector<std::string> out;
  for (const auto& key : rb.keys())
    if (!ra.has(key)) out.push_back(key + " (only in the second)");
  for (const auto& key : ra.keys()) {
    if (!rb.has(key) || rb.kind(key) != ra.kind(key)) {
      out.push_back(key + " (missing or of another kind)");
      continue;
    }
    bool same = true;
    switch (ra.kind(key)) {
      case ArchiveKind::Array:
        if (ra.dtype(key) != rb.dtype(key) || ra.shape(key) != rb.shape(key)) {
          same = false;
          break;
        }
        switch (ra.dtype(key)) {
          case ArchiveDtype::F32: same = same_array<float>(ra, rb, key); break;
          case ArchiveDtype::F64: same = same_array<double>(ra, rb, key); break;
          case ArchiveDtype::I32: same = same_array<int32_t>(ra, rb, key); break;
          case ArchiveDtype::I64: same = same_array<int64_t>(ra, rb, key); break;
          case ArchiveDtype::U8: same = same_array<uint8_t>(ra, rb, key); break;
          case ArchiveDtype::U64: same = same_array<uint64_t>(ra, rb, key); break;
        }
        break;
      case ArchiveKind::U64: same = ra.get_u64(key) == rb.get_u64(key); break;
      case ArchiveKind::I64: same = ra.get_i64(key) == rb.get_i64(key); break;
      case ArchiveKind::F64: {
        const double x = ra.get_f64(key), y = rb.get_f64(key);
        same = std::memcmp(&x, &y, sizeof x) == 0;
        break;
      }
      case ArchiveKind::String: same = ra.get_string(key) == rb.get_string(key); break;
      case ArchiveKind::Bytes: same = ra.get_bytes(key) == rb.get_bytes(key); break;
    }
    if (!same) out.push_back(key);
  }
  return out;
}

inline std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& k : v) s += k + " ";
  return s;
}

// Random observations and rewards, the agent's own exploring actions, an update after every step.
inline void train_a_little(Agent& agent, int obs_dim, int steps, Rng& world, Diagnostics& diag) {
  Vec obs(obs_dim), next(obs_dim), action;
  for (int i = 0; i < obs_dim; ++i) obs[i] = world.normal();
  for (int64_t step = 1; step <= steps; ++step) {
    agent.act(obs, action, true);
    for (int i = 0; i < obs_dim; ++i) next[i] = world.normal();
    const bool terminated = world.bernoulli(0.05);
    agent.observe({obs, action, world.normal(), next, terminated, false});
    agent.update(step, diag);
    obs = next;
  }
}

// The whole check; make(seed) builds a fresh agent of the algorithm under test, with settings whose
// first update comes before env step 200 and a batch the replay fills by then.
// updates_every_step: the algorithm updates its networks at every env step (off-policy learners);
// PPO updates at the end of a rollout and the DQN family every few steps, so for them the last
// update may change nothing, and only its equality between the two copies is checked.
inline void expect_round_trip(const std::function<std::unique_ptr<Agent>(uint64_t seed)>& make, int obs_dim,
                              bool updates_every_step = true) {
  auto original = make(7);
  Diagnostics diag_original(original->diagnostic_names());
  Rng world(3);
  train_a_little(*original, obs_dim, 200, world, diag_original);

  ArchiveWriter checkpoint;
  original->save(checkpoint);
  auto loaded = make(1234);
  auto untouched = make(1234);
  loaded->load(ArchiveReader::from_bytes(checkpoint.serialize(), "checkpoint"));
  ArchiveWriter reloaded;
  loaded->save(reloaded);
  ASSERT_TRUE(checkpoint.serialize() == reloaded.serialize()) << "differs: " << joined(differing_entries(checkpoint, reloaded));

  Rng probe(11);
  Vec obs(obs_dim), a, b, c;
  bool untouched_differs = false;
  for (int k = 0; k < 6; ++k) {
    for (int i = 0; i < obs_dim; ++i) obs[i] = 2 * probe.normal();
    const bool explore = k >= 4;  // the last two draw from the action generator
    original->act(obs, a, explore);
    loaded->act(obs, b, explore);
    untouched->act(obs, c, explore);
    ASSERT_EQ(a.size(), b.size());
    for (Eigen::Index i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "observation " << k << ", action entry " << i;
    untouched_differs = untouched_differs || a != c;
  }
  // The comparison can fail: an agent of the loaded one's seed, not loaded, acts otherwise.
  EXPECT_TRUE(untouched_differs);

  // One more update on both, from the same replay and generators.
  ArchiveWriter before;
  original->save(before);
  Diagnostics diag_a(original->diagnostic_names()), diag_b(loaded->diagnostic_names());
  original->update(1000, diag_a);
  loaded->update(1000, diag_b);
  ArchiveWriter after_a, after_b;
  original->save(after_a);
  loaded->save(after_b);
  if (updates_every_step) {
    int changed_entries = 0;
    for (const auto& key : differing_entries(before, after_a))
      changed_entries += key.find("param") != std::string::npos || key.find(".policy.") != std::string::npos ||
                         key.find("layer") != std::string::npos;
    EXPECT_GT(changed_entries, 0) << "the update left the networks unchanged";
  }
  EXPECT_TRUE(after_a.serialize() == after_b.serialize()) << "differs after one update: "
                                                          << joined(differing_entries(after_a, after_b));
  for (size_t i = 0; i < diag_a.names().size(); ++i) {
    const double a = diag_a.mean(int(i)), b = diag_b.mean(int(i));
    if (updates_every_step) {
      EXPECT_FALSE(std::isnan(a)) << diag_a.names()[i];
    }
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << diag_a.names()[i] << ": " << a << " vs " << b;  // NaN == NaN
  }
}

}  // namespace rlrepro::testing_round_trip
