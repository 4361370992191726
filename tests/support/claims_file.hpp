#pragma once
// An evaluation as its claims.json text holds it, checked on the way: the text read back by the one
// reader (replicate/claims_document.hpp) and written again must be the same text, so every row
// shape the claim tests build also proves the analyse -> report contract loses nothing.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "replicate/claims_document.hpp"

namespace rlrepro::testing {

inline nlohmann::json as_claims_file(const replicate::ClaimsDocument& doc) {
  const std::string text = replicate::to_json(doc).dump(2);
  const std::string again = replicate::to_json(replicate::read_claims_document(nlohmann::json::parse(text))).dump(2);
  EXPECT_EQ(again, text) << "claims.json changes when read back";
  return nlohmann::json::parse(text);
}

}  // namespace rlrepro::testing
