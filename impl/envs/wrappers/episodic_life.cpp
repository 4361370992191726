#include "envs/wrappers/episodic_life.hpp"

#include <vector>

#include "core/error.hpp"
#include "envs/classic/state_blob.hpp"

namespace rlrepro {

const Vec& EpisodicLife::reset(uint64_t seed) {
  lives_ = -1;
  game_over_ = false;
  last_obs_ = inner_->reset(seed);
  return last_obs_;
}

const Vec& EpisodicLife::reset() {
  if (game_over_) {
    lives_ = -1;
    game_over_ = false;
    last_obs_ = inner_->reset();
  }
  return last_obs_;
}

StepResult EpisodicLife::step(const Vec& action) {
  const StepResult r = inner_->step(action);
  const double* lives = find_info(r.info, "lives");
  if (!lives) fail("EpisodicLife on ", name(), ": the env reports no \"lives\" in its step info");
  const bool lost = lives_ >= 0 && *lives < lives_;
  lives_ = *lives;
  game_over_ = r.terminated || r.truncated;
  last_obs_ = r.obs;
  info_ = r.info;
  info_.emplace_back("life_lost", lost ? 1.0 : 0.0);
  return {last_obs_, r.reward, r.terminated || lost, r.truncated, info_};
}

std::string EpisodicLife::save_own() const {
  StateWriter w("EpisodicLife");
  w.put(lives_);
  w.put(game_over_);
  w.put_vector(std::vector<double>(last_obs_.data(), last_obs_.data() + last_obs_.size()));
  return w.bytes();
}

void EpisodicLife::load_own(const std::string& bytes) {
  StateReader r(bytes, "EpisodicLife");
  lives_ = r.get<double>();
  game_over_ = r.get<bool>();
  const auto v = r.get_vector<double>();
  r.expect_end();
  last_obs_ = Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace rlrepro
