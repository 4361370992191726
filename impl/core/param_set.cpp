#include "core/param_set.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace rlrepro {

namespace {

std::string type_name(const ParamSet::Target& t) {
  return std::visit(
      [](auto* p) -> std::string {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) return "a number";
        else if constexpr (std::is_same_v<T, int64_t> || std::is_same_v<T, int>) return "an integer";
        else if constexpr (std::is_same_v<T, bool>) return "true or false";
        else if constexpr (std::is_same_v<T, std::string>) return "a string";
        else if constexpr (std::is_same_v<T, ParamChoice>) return "one of " + join(p->names, ", ");
        else return "a list of integers (e.g. 256,256)";
      },
      t);
}

bool parse_double(const std::string& s, double& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e;
}

bool parse_int(const std::string& s, int64_t& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  auto [p, ec] = std::from_chars(b, e, out);
  if (ec == std::errc() && p == e) return true;
  // Accept integral values written in floating notation, e.g. 1e6 steps.
  double d;
  if (parse_double(s, d) && std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9.2e18) {
    out = static_cast<int64_t>(d);
    return true;
  }
  return false;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

// Closest known keys by edit distance, for "did you mean" hints.
size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

void ParamSet::add(const std::string& key, Target target, std::string doc) {
  for (const auto& e : entries_)
    if (e.key == key) fail(owner_, ": parameter '", key, "' declared twice");
  entries_.push_back({key, target, std::move(doc)});
}

void ParamSet::add_later(const std::string& key, Target target, std::string doc, nlohmann::json neutral) {
  add(key, target, std::move(doc));
  entries_.back().omitted_at = std::move(neutral);
}

const ParamSet::Entry& ParamSet::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return e;
  std::string hint;
  size_t best = 4;
  for (const auto& e : entries_) {
    const size_t d = edit_distance(key, e.key);
    if (d < best) {
      best = d;
      hint = e.key;
    }
  }
  const std::string suggestion = hint.empty() ? std::string() : cat(" (did you mean '", hint, "'?)");
  fail(owner_, ": unknown parameter '", key, "'", suggestion, "; known: ", join(keys()));
}

bool ParamSet::has(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return true;
  return false;
}

std::vector<std::string> ParamSet::keys() const {
  std::vector<std::string> k;
  for (const auto& e : entries_) k.push_back(e.key);
  return k;
}

const std::string& ParamSet::doc(const std::string& key) const { return find(key).doc; }

void ParamSet::set(const std::string& key, const std::string& raw) {
  const Entry& e = find(key);
  const std::string text = trim(raw);
  auto bad = [&] {
    fail(owner_, ": parameter '", key, "' must be ", type_name(e.target), ", got '", raw, "'");
  };
  std::visit(
      [&](auto* p) {
        using T = std::remove_pointer_t<decltype(p)>;
        if constexpr (std::is_same_v<T, double>) {
          if (!parse_double(text, *p)) bad();
        } else if constexpr (std::is_same_v<T, int64_t>) {
          if (!parse_int(text, *p)) bad();
        } else if constexpr (std::is_same_v<T, int>) {
          int64_t v;
          if (!parse_int(text, v) || v < INT32_MIN || v > INT32_MAX) bad();
          *p = static_cast<int>(v);
        } else if constexpr (std::is_same_v<T, bool>) {
          if (text == "true" || text == "1") *p = true;
          else if (text == "false" || text == "0") *p = false;
          else bad();
        } else if constexpr (std::is_same_v<T, std::string>) {
          *p = text;
        } else if constexpr (std::is_same_v<T, ParamChoice>) {
          const auto it = std::find(p->names.begin(), p->names.end(), text);
          if (it == p->names.end()) bad();
          p->put(static_cast<int>(it - p->names.begin()));
        } else {
          std::vector<int> v;
          std::string body = text;
          if (!body.empty() && body.front() == '[' && body.back() == ']') body = body.substr(1, body.size() - 2);
          std::stringstream ss(body);
          std::string item;
          while (std::getline(ss, item, ',')) {
            int64_t x;
            if (!parse_int(trim(item), x) || x < INT32_MIN || x > INT32_MAX) bad();
            v.push_back(static_cast<int>(x));
          }
          *p = std::move(v);
        }
      },
      e.target);
}

void ParamSet::set_assignment(const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos || eq == 0) fail(owner_, ": expected key=value, got '", kv, "'");
  set(trim(kv.substr(0, eq)), kv.substr(eq + 1));
}

namespace {
void flatten(const toml::table& t, const std::string& prefix,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) flatten(*sub, key, out);
    else out.emplace_back(key, &v);
  }
}
}  // namespace

void ParamSet::apply_toml_text(const std::string& text, const std::string& source) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& err) {
    fail(source, ":", err.source().begin.line, ":", err.source().begin.column, ": ", err.description());
  }
  std::vector<std::pair<std::string, const toml::node*>> items;
  flatten(table, "", items);
  for (const auto& [key, node] : items) {
    const auto& src = node->source();
    const std::string where = cat(source, ":", src.begin.line);
    if (!has(key)) {
      try {
        find(key);
      } catch (const Error& e) {
        fail(where, ": ", e.what());
      }
    }
    const Entry& e = find(key);
    std::string text;
    bool type_ok = true;
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, double>) {
            if (auto v = node->value<double>()) text = cat(*v);  // toml++ converts integers too
            else type_ok = false;
          } else if constexpr (std::is_same_v<T, int64_t> || std::is_same_v<T, int>) {
            if (node->is_integer()) text = cat(*node->value<int64_t>());
            else type_ok = false;
          } else if constexpr (std::is_same_v<T, bool>) {
            if (node->is_boolean()) text = *node->value<bool>() ? "true" : "false";
            else type_ok = false;
          } else if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, ParamChoice>) {
            if (node->is_string()) text = *node->value<std::string>();
            else type_ok = false;
          } else {
            const auto* arr = node->as_array();
            if (!arr) {
              type_ok = false;
              return;
            }
            std::vector<std::string> items;
            for (const auto& x : *arr) {
              if (!x.is_integer()) {
                type_ok = false;
                return;
              }
              items.push_back(cat(*x.value<int64_t>()));
            }
            text = join(items, ",");
          }
        },
        e.target);
    if (!type_ok) fail(where, ": ", owner_, ": parameter '", key, "' must be ", type_name(e.target));
    set(key, text);
  }
}

void ParamSet::apply_toml_file(const std::filesystem::path& path) {
  apply_toml_text(read_file(path), path.string());
}

nlohmann::json ParamSet::to_json() const {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : entries_) {
    nlohmann::json value;
    std::visit(
        [&](auto* p) {
          using T = std::remove_pointer_t<decltype(p)>;
          if constexpr (std::is_same_v<T, ParamChoice>) value = p->names.at(static_cast<size_t>(p->get()));
          else value = *p;
        },
        e.target);
    if (e.omitted_at && value == *e.omitted_at) continue;
    j[e.key] = std::move(value);
  }
  return j;
}

void ParamSet::apply_json(const nlohmann::json& values, const std::string& source) {
  const auto apply = [&](const std::string& key, const nlohmann::json& v) {
    std::string text;
    if (v.is_array()) {
      std::vector<std::string> items;
      for (const auto& x : v) items.push_back(x.dump());
      text = join(items, ",");
    } else if (v.is_string()) {
      text = v.get<std::string>();
    } else {
      text = v.dump();
    }
    set(key, text);
  };
  for (const auto& [key, v] : values.items()) {
    if (!has(key)) fail(source, ": ", owner_, ": unknown parameter '", key, "'");
    apply(key, v);
  }
  // A document written by to_json omits a key added later exactly when it held its neutral value,
  // whatever the default is now.
  for (const auto& e : entries_)
    if (e.omitted_at && !values.contains(e.key)) apply(e.key, *e.omitted_at);
}

}  // namespace rlrepro
