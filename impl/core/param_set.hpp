#pragma once
// Named, typed hyperparameters bound to the fields of an algorithm's own config struct. The struct
// holds the defaults (from the source paper); a ParamSet lets `--set key=value` and TOML files
// override them, rejects unknown keys and ill-typed values with a message naming the key (and the
// file and line for TOML), and prints every value into a run's config.json.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <nlohmann/json.hpp>

namespace rlrepro {

// A setting with a few named values, bound to an enum field: written as its name everywhere a
// person or a file sees it (TOML, --set, config.json, so run hashes stay those of the names),
// parsed once into the enum, which the hot path compares.
struct ParamChoice {
  std::vector<std::string> names;  // in the order of get/put's indices
  std::function<int()> get;
  std::function<void(int)> put;
};

class ParamSet {
 public:
  using Target = std::variant<double*, int64_t*, int*, bool*, std::string*, std::vector<int>*, ParamChoice*>;

  // `owner` names the thing configured ("sac", "Hopper-v4") in error messages.
  explicit ParamSet(std::string owner = "config") : owner_(std::move(owner)) {}

  void add(const std::string& key, Target target, std::string doc);
  // A key added after runs were archived under the hashes of the keys before it. to_json leaves it
  // out while it holds `neutral`, the value that computes exactly what runs did before the key
  // existed, so those runs keep their hashes (spec_hash.hpp) and their config.json files still
  // resume; any other value is written, and so hashed, as usual. `neutral` is given here, not read
  // from the field: a later change of the field's default makes the key appear in every identity.
  void add_later(const std::string& key, Target target, std::string doc, nlohmann::json neutral);
  // An enum field and the name of each of its values: {{E::A, "a"}, {E::B, "b"}}.
  template <typename E>
  void add_choice(const std::string& key, E* field, std::vector<std::pair<E, std::string>> values, std::string doc) {
    auto choice = std::make_unique<ParamChoice>();
    for (const auto& v : values) choice->names.push_back(v.second);
    choice->get = [field, values] {
      for (size_t i = 0; i < values.size(); ++i)
        if (values[i].first == *field) return static_cast<int>(i);
      return -1;
    };
    choice->put = [field, values](int i) { *field = values[static_cast<size_t>(i)].first; };
    add(key, choice.get(), std::move(doc));
    choices_.push_back(std::move(choice));
  }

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
  // Sets every key present in `values` (as written by to_json), and every add_later key it omits to
  // that key's neutral value; used to rebuild a run's spec.
  void apply_json(const nlohmann::json& values, const std::string& source);

 private:
  struct Entry {
    std::string key;
    Target target;
    std::string doc;
    std::optional<nlohmann::json> omitted_at;  // add_later's neutral value
  };
  const Entry& find(const std::string& key) const;
  std::string owner_;
  std::vector<Entry> entries_;
  std::vector<std::unique_ptr<ParamChoice>> choices_;  // what the entries' ParamChoice* point to
};

}  // namespace rlrepro
