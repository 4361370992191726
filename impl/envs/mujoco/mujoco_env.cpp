#include "envs/mujoco/mujoco_env.hpp"

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "core/error.hpp"
#include "envs/mujoco/assets.hpp"

namespace rlrepro {

namespace {

// MuJoCo's default handlers also write MUJOCO_LOG.TXT into the working directory; send its
// messages to stderr instead (set once per process, before the first model is loaded).
void install_mujoco_handlers() {
  static const bool installed = [] {
    mju_user_warning = [](const char* msg) { std::fprintf(stderr, "rlrepro: MuJoCo warning: %s\n", msg); };
    mju_user_error = [](const char* msg) {
      std::fprintf(stderr, "rlrepro: MuJoCo error: %s\n", msg);
      std::exit(1);  // MuJoCo requires that the handler does not return
    };
    return true;
  }();
  (void)installed;
}

mjModel* load_model_from_text(const std::string& env, const std::string& file, const std::string& xml) {
  install_mujoco_handlers();
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: keep it off the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0)
    fail(env, ": could not place ", file, " in MuJoCo's virtual file system");
  const int index = mj_findFileVFS(vfs.get(), file.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) fail(env, ": MuJoCo could not load ", file, ": ", error);
  return m;
}

// Blob helpers for save_state/load_state: fixed-size fields in native byte order (a state is only
// meant to be loaded by the same binary on the same machine).
template <typename T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof(T));
}

class Reader {
 public:
  Reader(const std::string& env, const std::string& bytes) : env_(env), bytes_(bytes) {}
  template <typename T>
  T get(const char* what) {
    T v;
    raw(&v, sizeof(T), what);
    return v;
  }
  void raw(void* dst, size_t n, const char* what) {
    if (pos_ + n > bytes_.size()) fail(env_, ": load_state: saved state is truncated (reading ", what, ")");
    std::memcpy(dst, bytes_.data() + pos_, n);
    pos_ += n;
  }
  bool at_end() const { return pos_ == bytes_.size(); }

 private:
  const std::string& env_;
  const std::string& bytes_;
  size_t pos_ = 0;
};

constexpr char kStateMagic[] = "rlrepro-mujoco-state-v1";
// The scalar part of mjData (sizes, counters, time, warning and solver statistics) precedes the
// `buffer` pointer; everything after it points into the buffer or the scratch stack.
constexpr size_t kDataHeaderBytes = offsetof(mjData, buffer);

}  // namespace

MujocoEnv::MujocoEnv(MujocoEnvConfig config, const EnvOptions& opts) : config_(std::move(config)) {
  xml_ = std::string(mujoco_assets::xml(config_.asset));
  model_ = load_model_from_text(config_.name, config_.asset, xml_);
  data_ = mj_makeData(model_);
  if (!data_) fail(config_.name, ": mj_makeData failed");
  reset_noise_scale_ = opts.get("reset_noise_scale", config_.default_reset_noise_scale);
  if (!(reset_noise_scale_ >= 0) || !std::isfinite(reset_noise_scale_))
    fail(config_.name, ": option reset_noise_scale must be finite and >= 0, got ", reset_noise_scale_);

  // Bounds are the actuators' ctrlrange (Gymnasium's Box). Unlimited actuators would get +-inf.
  const int nu = model_->nu;
  Vec lo(nu), hi(nu);
  for (int i = 0; i < nu; ++i) {
    const bool limited = model_->actuator_ctrllimited[i];
    lo[i] = limited ? model_->actuator_ctrlrange[2 * i] : -std::numeric_limits<double>::infinity();
    hi[i] = limited ? model_->actuator_ctrlrange[2 * i + 1] : std::numeric_limits<double>::infinity();
  }
  action_space_ = Space::box(lo, hi);
}

MujocoEnv::~MujocoEnv() {
  renderer_.reset();
  if (data_) mj_deleteData(data_);
  if (model_) mj_deleteModel(model_);
}

void MujocoEnv::finish_setup(const EnvOptions& opts, int observation_dim, const std::vector<std::string>& info_names) {
  opts.check_all_used(config_.name);
  const double inf = std::numeric_limits<double>::infinity();
  observation_space_ = Space::box(Vec::Constant(observation_dim, -inf), Vec::Constant(observation_dim, inf));
  obs_ = Vec::Zero(observation_dim);
  info_.clear();
  for (const auto& n : info_names) info_.emplace_back(n, 0.0);
}

double MujocoEnv::read_flag(const EnvOptions& opts, const std::string& env, const std::string& key, bool fallback) {
  const double v = opts.get(key, fallback ? 1.0 : 0.0);
  if (v != 0.0 && v != 1.0) fail(env, ": option ", key, " must be 0 or 1, got ", v);
  return v;
}

void MujocoEnv::check_range(const std::string& env, const std::string& key, double lo, double hi) {
  if (std::isnan(lo) || std::isnan(hi) || lo > hi)
    fail(env, ": option ", key, "_min (", lo, ") must not exceed ", key, "_max (", hi, ")");
}

const Vec& MujocoEnv::reset(uint64_t seed) {
  rng_ = Rng(seed);
  return reset();
}

const Vec& MujocoEnv::reset() {
  mj_resetData(model_, data_);
  const double s = reset_noise_scale_;
  // Gymnasium draws all nq position noises first, then the nv velocity noises.
  for (int i = 0; i < model_->nq; ++i) data_->qpos[i] = model_->qpos0[i] + rng_.uniform(-s, s);
  for (int i = 0; i < model_->nv; ++i)
    data_->qvel[i] = config_.normal_velocity_noise ? s * rng_.normal() : rng_.uniform(-s, s);
  mj_forward(model_, data_);
  episode_step_ = 0;
  has_reset_ = true;
  write_observation();
  for (auto& entry : info_) entry.second = 0.0;
  return obs_;
}

void MujocoEnv::validate_action(const Vec& action) const {
  const int step = episode_step_ + 1;
  if (!has_reset_) fail(config_.name, " step ", step, ": call reset() before step()");
  if (action.size() != model_->nu)
    fail(config_.name, " step ", step, ": action has ", action.size(), " entries, expected ", model_->nu);
  for (int i = 0; i < model_->nu; ++i) {
    const double a = action[i];
    if (std::isnan(a)) fail(config_.name, " step ", step, ": action[", i, "] is NaN");
    if (std::isinf(a)) fail(config_.name, " step ", step, ": action[", i, "] is ", a > 0 ? "+inf" : "-inf");
  }
}

StepResult MujocoEnv::step(const Vec& action) {
  validate_action(action);
  before_step();
  // Written as given: MuJoCo clamps to ctrlrange internally, and the costs see the raw action.
  for (int i = 0; i < model_->nu; ++i) data_->ctrl[i] = action[i];
  for (int k = 0; k < config_.frame_skip; ++k) mj_step(model_, data_);
  mj_rnePostConstraint(model_, data_);  // fills cacc, cfrc_int, cfrc_ext (zero otherwise in 2.2.2)
  double reward = 0.0;
  bool terminated = false;
  after_step(action, reward, terminated);
  ++episode_step_;
  const bool truncated = episode_step_ >= max_episode_steps();
  return StepResult{obs_, reward, terminated, truncated, info_};
}

Image MujocoEnv::render(int width, int height) {
  if (!renderer_) renderer_ = std::make_unique<MujocoRenderer>();
  return renderer_->render(model_, data_, width, height, config_.camera);
}

double MujocoEnv::bench_raw_steps_per_s(int steps) {
  if (steps <= 0) fail(config_.name, ": bench_raw_steps_per_s needs a positive step count, got ", steps);
  // The raw simulator must do the same work as the env: first the env itself runs `steps` steps
  // of uniform random actions (episodes reset as they end, the way `env bench` drives it) while the
  // start state of every episode is recorded; then a private mjData replays exactly that
  // trajectory with bare mj_step calls (and the same mj_resetData + mj_forward at each episode
  // start). Only the replay is timed, and the env's own state is restored afterwards.
  constexpr uint64_t kSeed = 0x6d756a6f636fULL;
  constexpr int kTable = 1024;
  const std::string saved = save_state();
  const int nu = model_->nu, nq = model_->nq, nv = model_->nv;
  std::vector<Vec> table(kTable, Vec(nu));
  Rng rng(kSeed);
  for (auto& a : table) sample_uniform_action(action_space_, rng, a);
  struct Start {
    int step;
    std::vector<double> qpos_qvel;
  };
  std::vector<Start> starts;
  auto record_start = [&](int step) {
    Start s{step, std::vector<double>(data_->qpos, data_->qpos + nq)};
    s.qpos_qvel.insert(s.qpos_qvel.end(), data_->qvel, data_->qvel + nv);
    starts.push_back(std::move(s));
  };
  reset(kSeed);
  record_start(0);
  for (int s = 0; s < steps; ++s) {
    const auto r = step(table[s % kTable]);
    if (r.terminated || r.truncated) {
      reset();
      record_start(s + 1);
    }
  }
  load_state(saved);

  mjData* sim = mj_makeData(model_);
  size_t next = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int s = 0; s < steps; ++s) {
    if (next < starts.size() && starts[next].step == s) {
      mj_resetData(model_, sim);
      std::memcpy(sim->qpos, starts[next].qpos_qvel.data(), sizeof(double) * nq);
      std::memcpy(sim->qvel, starts[next].qpos_qvel.data() + nq, sizeof(double) * nv);
      mj_forward(model_, sim);
      ++next;
    }
    std::memcpy(sim->ctrl, table[s % kTable].data(), sizeof(double) * nu);
    for (int k = 0; k < config_.frame_skip; ++k) mj_step(model_, sim);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mj_deleteData(sim);
  return seconds > 0 ? steps / seconds : std::numeric_limits<double>::infinity();
}

std::string MujocoEnv::save_state() const {
  // The whole mjData arena plus its scalar header: besides qpos/qvel this holds the solver warm
  // start (qacc_warmstart), time, and the lagged derived arrays the next step reads as "before".
  std::string out(kStateMagic, sizeof(kStateMagic));
  out += config_.name;
  out.push_back('\0');
  put(out, static_cast<int32_t>(model_->nbuffer));
  put(out, static_cast<uint64_t>(kDataHeaderBytes));
  put(out, static_cast<int32_t>(episode_step_));
  put(out, static_cast<uint8_t>(has_reset_));
  const Rng::State& r = rng_.state();
  put(out, r.s);
  put(out, static_cast<uint8_t>(r.has_spare));
  put(out, r.spare);
  out.append(reinterpret_cast<const char*>(data_), kDataHeaderBytes);
  out.append(static_cast<const char*>(data_->buffer), size_t(model_->nbuffer));
  out.append(reinterpret_cast<const char*>(obs_.data()), sizeof(double) * size_t(obs_.size()));
  for (const auto& entry : info_) put(out, entry.second);
  return out;
}

void MujocoEnv::load_state(const std::string& bytes) {
  const std::string& env = config_.name;
  Reader in(env, bytes);
  char magic[sizeof(kStateMagic)];
  in.raw(magic, sizeof(magic), "header");
  if (std::memcmp(magic, kStateMagic, sizeof(magic)) != 0) fail(env, ": load_state: not a saved MuJoCo env state");
  std::string saved_name;
  for (char c; (c = in.get<char>("env name")) != '\0';) saved_name.push_back(c);
  if (saved_name != env) fail(env, ": load_state: the state was saved by ", saved_name);
  const auto nbuffer = in.get<int32_t>("buffer size");
  const auto header = in.get<uint64_t>("header size");
  if (nbuffer != model_->nbuffer || header != kDataHeaderBytes)
    fail(env, ": load_state: saved state does not match this model (buffer ", nbuffer, " vs ", model_->nbuffer, ")");
  const auto episode_step = in.get<int32_t>("episode step");
  const bool has_reset = in.get<uint8_t>("reset flag") != 0;
  Rng::State r;
  r.s = in.get<decltype(r.s)>("generator");
  r.has_spare = in.get<uint8_t>("generator") != 0;
  r.spare = in.get<double>("generator");

  // Read into scratch first so a malformed blob leaves the env untouched.
  std::string header_bytes(kDataHeaderBytes, '\0'), buffer_bytes(size_t(nbuffer), '\0');
  in.raw(header_bytes.data(), header_bytes.size(), "mjData header");
  in.raw(buffer_bytes.data(), buffer_bytes.size(), "mjData buffer");
  Vec obs(obs_.size());
  in.raw(obs.data(), sizeof(double) * size_t(obs.size()), "observation");
  std::vector<double> info(info_.size());
  for (auto& v : info) v = in.get<double>("info");
  if (!in.at_end()) fail(env, ": load_state: saved state has trailing bytes");

  std::memcpy(reinterpret_cast<char*>(data_), header_bytes.data(), kDataHeaderBytes);
  std::memcpy(data_->buffer, buffer_bytes.data(), buffer_bytes.size());
  data_->pstack = 0;
  episode_step_ = episode_step;
  has_reset_ = has_reset;
  rng_.set_state(r);
  obs_ = obs;
  for (size_t i = 0; i < info.size(); ++i) info_[i].second = info[i];
}

}  // namespace rlrepro
