#include "envs/wrappers/env_wrapper.hpp"

#include "core/error.hpp"
#include "envs/classic/state_blob.hpp"

namespace rlrepro {

EnvWrapper::EnvWrapper(std::unique_ptr<Env> inner) : inner_(std::move(inner)) {
  if (!inner_) fail("EnvWrapper: no environment to wrap");
}

std::string EnvWrapper::save_state() const {
  StateWriter w("wrapper:" + name());
  w.put_string(inner_->save_state());
  w.put_string(save_own());
  return w.bytes();
}

void EnvWrapper::load_state(const std::string& bytes) {
  StateReader r(bytes, "wrapper:" + name());
  const std::string inner = r.get_string();
  const std::string own = r.get_string();
  r.expect_end();
  inner_->load_state(inner);
  load_own(own);
}

const double* find_info(const StepInfo& info, const std::string& key) {
  for (const auto& [k, v] : info)
    if (k == key) return &v;
  return nullptr;
}

Vec noop_action(const Env& env) {
  const Space& a = env.action_space();
  return a.is_discrete() ? Vec::Zero(1) : Vec::Zero(a.flat_dim());
}

}  // namespace rlrepro
