#pragma once
// Named, typed hyperparameters bound to the fields of an algorithm's own config struct. The struct
// holds the defaults (from the source paper); a ParamSet lets `--set key=value` and TOML files
// override them, rejects unknown keys and ill-typed values with a message naming the key (and the
// file and line for TOML), and prints every value into a run's config.json.
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace rlrepro {

class ParamSet {
 public:
  using Target = std::variant<double*, int64_t*, int*, bool*, std::string*, std::vector<int>*>;

  // `owner` names the thing configured ("sac", "Hopper-v4") in error messages.
  explicit ParamSet(std::string owner = "config") : owner_(std::move(owner)) {}

  void add(const std::string& key, Target target, std::string doc);

  // key=value as typed on a command line; value parsed by the key's type (lists: "256,256").
  void set(const std::string& key, const std::string& text);
  void set_assignment(const std::string& key_equals_value);
  // Applies every key of a TOML document (nested tables flatten to "a.b" keys); `source` names it
  // in errors, which carry its line numbers.
  void apply_toml_text(const std::string& text, const std::string& source);
  void apply_toml_file(const std::filesystem::path& path);

  bool has(const std::string& key) const;
  std::vector<std::string> keys() const;
  const std::string& doc(const std::string& key) const;
  nlohmann::json to_json() const;
  // Sets every key present in `values` (as written by to_json); used to rebuild a run's spec.
  void apply_json(const nlohmann::json& values, const std::string& source);

 private:
  struct Entry {
    std::string key;
    Target target;
    std::string doc;
  };
  const Entry& find(const std::string& key) const;
  std::string owner_;
  std::vector<Entry> entries_;
};

}  // namespace rlrepro
