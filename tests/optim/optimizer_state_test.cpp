// Save -> load -> continue must equal an uninterrupted run bit for bit, for every optimiser.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <unistd.h>

#include "core/archive.hpp"
#include "core/error.hpp"
#include "core/rng.hpp"
#include "optim/adam.hpp"
#include "optim/rmsprop.hpp"

namespace rlrepro::optim {
namespace {

template <typename T>
Vector<T> gradient(Rng& rng, Eigen::Index n) {
  Vector<T> g(n);
  for (Eigen::Index i = 0; i < n; ++i) g[i] = static_cast<T>(rng.normal());
  return g;
}

template <typename T>
bool bitwise_equal(const Vector<T>& a, const Vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(T) * a.size()) == 0;
}

// Runs `total` steps uninterrupted, and `split` steps + save + load into a differently configured
// optimiser (so hyperparameters must come from the archive) + the rest; compares bitwise.
template <typename T, typename Make, typename MakeOther>
void expect_resume_is_bit_identical(Make make, MakeOther make_other, bool through_file) {
  const Eigen::Index n = 33;
  const int total = 12, split = 5;
  Rng init(1);
  const Vector<T> p0 = gradient<T>(init, n);

  std::unique_ptr<Optimizer<T>> straight = make(n);
  Vector<T> p_straight = p0;
  Rng rng_a(7);
  for (int s = 0; s < total; ++s) straight->step(p_straight, gradient<T>(rng_a, n));

  std::unique_ptr<Optimizer<T>> first = make(n);
  Vector<T> p_resumed = p0;
  Rng rng_b(7);
  for (int s = 0; s < split; ++s) first->step(p_resumed, gradient<T>(rng_b, n));
  ArchiveWriter w;
  first->save(w, "agent.critic_opt");
  put_rng_state(w, "rng", rng_b.state());
  ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "mem");
  if (through_file) {
    const auto path = std::filesystem::temp_directory_path() / ("rlrepro_optim_state_" + std::to_string(::getpid()) + ".rla");
    w.write(path);
    r = ArchiveReader::open(path);
    std::filesystem::remove(path);
  }
  first.reset();

  std::unique_ptr<Optimizer<T>> second = make_other(n);
  second->load(r, "agent.critic_opt");
  EXPECT_EQ(second->steps_taken(), split);
  Rng rng_c(12345);
  rng_c.set_state(get_rng_state(r, "rng"));
  for (int s = split; s < total; ++s) second->step(p_resumed, gradient<T>(rng_c, n));

  EXPECT_TRUE(bitwise_equal(p_resumed, p_straight));
  EXPECT_EQ(second->steps_taken(), total);
  EXPECT_EQ(second->learning_rate(), straight->learning_rate());
}

TEST(OptimizerState, AdamResumeIsBitIdentical) {
  auto make = [](Eigen::Index n) -> std::unique_ptr<Optimizer<float>> {
    return std::make_unique<Adam<float>>(n, AdamConfig{.lr = 3e-4, .beta1 = 0.8, .beta2 = 0.99, .eps = 1e-6, .weight_decay = 1e-2});
  };
  auto other = [](Eigen::Index n) -> std::unique_ptr<Optimizer<float>> { return std::make_unique<Adam<float>>(n); };
  expect_resume_is_bit_identical<float>(make, other, false);
  expect_resume_is_bit_identical<float>(make, other, true);
}

TEST(OptimizerState, AdamDoubleResumeIsBitIdentical) {
  auto make = [](Eigen::Index n) -> std::unique_ptr<Optimizer<double>> { return std::make_unique<Adam<double>>(n); };
  expect_resume_is_bit_identical<double>(make, make, false);
}

TEST(OptimizerState, RmspropCenteredMomentumResumeIsBitIdentical) {
  auto make = [](Eigen::Index n) -> std::unique_ptr<Optimizer<float>> {
    return std::make_unique<Rmsprop<float>>(n, minatar_dqn_rmsprop());
  };
  auto other = [](Eigen::Index n) -> std::unique_ptr<Optimizer<float>> { return std::make_unique<Rmsprop<float>>(n); };
  expect_resume_is_bit_identical<float>(make, other, false);
  expect_resume_is_bit_identical<float>(make, other, true);
}

TEST(OptimizerState, LoadRestoresEveryField) {
  Adam<double> a(4, AdamConfig{.lr = 0.5, .beta1 = 0.7, .beta2 = 0.95, .eps = 1e-3, .weight_decay = 0.2});
  Vector<double> p = Vector<double>::Ones(4), g = Vector<double>::LinSpaced(4, -1, 2);
  a.step(p, g);
  a.step(p, g);
  ArchiveWriter w;
  a.save(w, "opt");
  Adam<double> b(4);
  const double* m_storage = b.exp_avg().data();
  b.load(ArchiveReader::from_bytes(w.serialize(), "mem"), "opt");
  EXPECT_EQ(b.steps_taken(), 2);
  EXPECT_EQ(b.config().lr, 0.5);
  EXPECT_EQ(b.config().beta1, 0.7);
  EXPECT_EQ(b.config().beta2, 0.95);
  EXPECT_EQ(b.config().eps, 1e-3);
  EXPECT_EQ(b.config().weight_decay, 0.2);
  EXPECT_EQ(b.exp_avg(), a.exp_avg());
  EXPECT_EQ(b.exp_avg_sq(), a.exp_avg_sq());
  EXPECT_EQ(b.exp_avg().data(), m_storage);  // loaded into the existing buffers
}

std::string load_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(OptimizerState, MismatchesAreNamedAndLeaveTheOptimiserUntouched) {
  Adam<float> saved(10);
  Vector<float> p = Vector<float>::Zero(10), g = Vector<float>::Ones(10);
  saved.step(p, g);
  ArchiveWriter w;
  saved.save(w, "actor.opt");
  const ArchiveReader r = ArchiveReader::from_bytes(w.serialize(), "ckpt.rla");

  Adam<float> wrong_size(12);
  EXPECT_EQ(load_error([&] { wrong_size.load(r, "actor.opt"); }), "ckpt.rla: entry 'actor.opt.exp_avg' has shape [10], expected [12]");
  EXPECT_EQ(wrong_size.steps_taken(), 0);
  EXPECT_EQ(wrong_size.exp_avg(), Vector<float>::Zero(12));

  Adam<double> wrong_dtype(10);
  EXPECT_EQ(load_error([&] { wrong_dtype.load(r, "actor.opt"); }), "ckpt.rla: entry 'actor.opt.exp_avg' has dtype float32, expected float64");

  Rmsprop<float> wrong_type(10);
  EXPECT_EQ(load_error([&] { wrong_type.load(r, "actor.opt"); }), "ckpt.rla: entry 'actor.opt.type' is 'adam', expected 'rmsprop'");

  Adam<float> wrong_prefix(10);
  EXPECT_EQ(load_error([&] { wrong_prefix.load(r, "critic.opt"); }), "ckpt.rla: missing key 'critic.opt.type'");
}

}  // namespace
}  // namespace rlrepro::optim
