#pragma once
// The interface every optimiser of rlrepro::optim offers, so an algorithm can hold "its optimiser"
// (Adam for most, RMSprop for the MinAtar DQN) without knowing which. Parameters and gradients are
// flat vectors: a network keeps all of its parameters in one contiguous vector and its gradients in
// another of the same length, and the optimiser updates the first from the second in place.
#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "core/archive.hpp"

namespace rlrepro::optim {

template <typename T> using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
// Contiguous views only: a Ref to a non-contiguous expression would copy it (and allocate).
template <typename T> using VectorRef = Eigen::Ref<Vector<T>>;
template <typename T> using ConstVectorRef = Eigen::Ref<const Vector<T>>;

template <typename T>
class Optimizer {
 public:
  Optimizer() = default;
  Optimizer(const Optimizer&) = default;  // copyable and movable, so concrete optimisers can be held
  Optimizer(Optimizer&&) = default;       // by value and in std::vector
  Optimizer& operator=(const Optimizer&) = default;
  Optimizer& operator=(Optimizer&&) = default;
  virtual ~Optimizer() = default;

  // One update of `params` from `grads` (both of size()). No heap allocation.
  virtual void step(VectorRef<T> params, const ConstVectorRef<T>& grads) = 0;

  virtual Eigen::Index size() const = 0;
  virtual int64_t steps_taken() const = 0;
  virtual double learning_rate() const = 0;
  virtual void set_learning_rate(double lr) = 0;  // for schedules (PPO anneals it linearly)

  // Every field needed to continue bit-identically (step count, moments, hyperparameters), under
  // keys "<prefix>.<field>". load() checks the optimiser type and every size, naming the key.
  virtual void save(ArchiveWriter& out, const std::string& prefix) const = 0;
  virtual void load(const ArchiveReader& in, const std::string& prefix) = 0;
};

}  // namespace rlrepro::optim
