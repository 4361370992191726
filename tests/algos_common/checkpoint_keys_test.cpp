// The checkpoint entries of the three cores built on the shared critic and value components, pinned
// as complete lists. They are the entries each core wrote before the components existed (read off
// the save functions of sac_core.cpp, spac_core.cpp and eac_core.cpp at commit f8afa00), so a
// checkpoint written before the refactor still loads and one written after still has every entry.
// A round-trip test cannot catch a renamed entry; this one can.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "algos/eac/eac_core.hpp"
#include "algos/sac/sac_core.hpp"
#include "algos/spac/spac_core.hpp"

namespace rlrepro::algos {
namespace {

// The first name after the prefix of every entry: "p.q0.layer0.weight" -> "q0", "p.q0_opt.m" -> "q0_opt".
template <class Core>
std::set<std::string> stems(const Core& core) {
  ArchiveWriter w;
  core.save(w, "p.");
  std::set<std::string> out;
  for (const auto& k : ArchiveReader::from_bytes(w.serialize(), "test").keys()) {
    const std::string rest = k.substr(2);
    out.insert(rest.substr(0, rest.find('.')));
  }
  return out;
}

TEST(CheckpointKeys, SacV2V1SpacAndEacWriteTheEntriesTheyAlwaysWrote) {
  Rng init(1);
  SacSettings v2;
  v2.hidden = {4, 3};
  EXPECT_EQ(stems(SacCore<float>(v2, 3, 2, 4, init)),
            (std::set<std::string>{"policy", "policy_opt", "q0", "q0_opt", "q0_target", "q1", "q1_opt", "q1_target",
                                   "log_alpha", "alpha_opt"}));
  SacSettings v1 = v2;
  v1.variant = SacVariant::V1;
  EXPECT_EQ(stems(SacCore<float>(v1, 3, 2, 4, init)),
            (std::set<std::string>{"policy", "policy_opt", "q0", "q0_opt", "q1", "q1_opt", "v", "v_target", "v_opt",
                                   "log_alpha", "alpha_opt"}));
  SpacSettings spac;
  spac.hidden = {4, 3};
  EXPECT_EQ(stems(SpacCore<float>(spac, 3, 2, 4, init)),
            (std::set<std::string>{"policy", "policy_opt", "q", "q_opt", "v", "v_target", "v_opt"}));
  EacSettings eac;
  eac.hidden = {4, 3};
  eac.model_hidden = {4, 3};
  eac.twin_q = true;
  EXPECT_EQ(stems(EacCore<float>(eac, 3, 2, 4, init)),
            (std::set<std::string>{"policy", "policy_opt", "q0", "q0_opt", "q1", "q1_opt", "v", "v_target", "v_opt",
                                   "transition", "transition_opt", "inverse", "inverse_opt"}));
}

}  // namespace
}  // namespace rlrepro::algos
