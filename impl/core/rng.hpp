#pragma once
// The only source of randomness in rlrepro. One generator per run, seeded explicitly; independent
// sub-streams (env, exploration, replay sampling, network init, ...) are derived from (seed, stream)
// through SplitMix64, so adding a consumer never shifts the numbers another consumer sees.
// Generator: xoshiro256** (Blackman & Vigna). Normals: Box-Muller with the spare kept in the state,
// so a checkpointed generator resumes bit-identically.
#include <array>
#include <cstdint>

namespace rlrepro {

// SplitMix64 step: advances x and returns a well-mixed 64-bit value.
uint64_t splitmix64(uint64_t& x);

class Rng {
 public:
  struct State {
    std::array<uint64_t, 4> s{};
    bool has_spare = false;
    double spare = 0.0;
    bool operator==(const State&) const = default;
  };

  explicit Rng(uint64_t seed = 0, uint64_t stream = 0);

  uint64_t next_u64();
  double uniform();                          // [0, 1), 53 random bits
  double uniform(double lo, double hi);      // [lo, hi)
  double normal();                           // N(0, 1)
  double normal(double mean, double stddev);
  uint64_t uniform_int(uint64_t n);          // [0, n), unbiased (Lemire); n > 0
  bool bernoulli(double p);

  // A new generator whose stream is independent of this one's and of every other stream id.
  Rng derive(uint64_t stream) const;

  const State& state() const { return state_; }
  void set_state(const State& s) { state_ = s; }

 private:
  State state_;
  uint64_t seed_key_ = 0;  // what derive() mixes with the stream id
};

}  // namespace rlrepro
