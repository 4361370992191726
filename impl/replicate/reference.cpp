#include "replicate/reference.hpp"

#include <algorithm>
#include <regex>
#include <set>

#include <toml++/toml.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/number_text.hpp"

namespace rlrepro::replicate {

namespace {

// Reads one TOML table, remembering which keys were read so that unknown keys (typos) are errors.
// Every message is "file:line: path.key: what".
class TableReader {
 public:
  TableReader(const toml::table& table, std::string file, std::string path)
      : t_(table), file_(std::move(file)), path_(std::move(path)) {}

  [[noreturn]] void fail_at(const toml::node* node, const std::string& key, const std::string& what) const {
    const int line = node ? static_cast<int>(node->source().begin.line) : line_of_table();
    fail(file_, ":", line, ": ", qualified(key), ": ", what);
  }
  [[noreturn]] void fail_here(const std::string& key, const std::string& what) const {
    const toml::node* n = t_.get(key);
    fail_at(n, key, what);
  }

  int line_of_table() const { return static_cast<int>(t_.source().begin.line); }
  std::string qualified(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& file() const { return file_; }
  bool has(const std::string& key) const { return t_.contains(key); }

  const toml::node* node(const std::string& key) {
    used_.insert(key);
    return t_.get(key);
  }

  std::string string(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail_at(nullptr, key, "missing (required)");
    if (!n->is_string()) fail_at(n, key, "must be a string");
    return *n->value<std::string>();
  }
  std::string string_or(const std::string& key, const std::string& fallback) {
    return has(key) ? string(key) : fallback;
  }
  double number(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail_at(nullptr, key, "missing (required)");
    if (!n->is_number()) fail_at(n, key, "must be a number");
    return *n->value<double>();
  }
  std::optional<double> optional_number(const std::string& key) {
    if (!has(key)) return std::nullopt;
    return number(key);
  }
  int64_t integer(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail_at(nullptr, key, "missing (required)");
    if (!n->is_integer()) fail_at(n, key, "must be an integer");
    return *n->value<int64_t>();
  }
  int64_t positive_integer(const std::string& key) {
    const int64_t v = integer(key);
    if (v <= 0) fail_here(key, cat("must be positive, got ", v));
    return v;
  }
  std::vector<int64_t> integers(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail_at(nullptr, key, "missing (required)");
    const auto* arr = n->as_array();
    if (!arr) fail_at(n, key, "must be an array of integers");
    std::vector<int64_t> out;
    for (const auto& x : *arr) {
      if (!x.is_integer()) fail_at(&x, key, "every element must be an integer");
      out.push_back(*x.value<int64_t>());
    }
    return out;
  }
  std::vector<std::string> strings(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail_at(nullptr, key, "missing (required)");
    return strings_of(n, key);
  }
  // A string or an array of strings.
  std::vector<std::string> string_or_strings(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail_at(nullptr, key, "missing (required)");
    if (n->is_string()) return {*n->value<std::string>()};
    return strings_of(n, key);
  }
  std::vector<std::string> strings_of(const toml::node* n, const std::string& key) const {
    const auto* arr = n->as_array();
    if (!arr) fail_at(n, key, "must be an array of strings");
    std::vector<std::string> out;
    for (const auto& x : *arr) {
      if (!x.is_string()) fail_at(&x, key, "every element must be a string");
      out.push_back(*x.value<std::string>());
    }
    return out;
  }
  // seeds = 5 (0..4) or seeds = [0, 3, 7]
  std::vector<uint64_t> seeds(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail_at(nullptr, key, "missing (required)");
    std::vector<uint64_t> out;
    if (n->is_integer()) {
      const int64_t count = *n->value<int64_t>();
      // A grid of more than 10000 seeds per group is a typo, not a budget (found by the fuzzer:
      // a count of 4e10 asked for 4e10 seeds before anything else was checked).
      if (count <= 0 || count > 10000) fail_at(n, key, cat("seed count must lie in 1..10000, got ", count));
      for (int64_t i = 0; i < count; ++i) out.push_back(static_cast<uint64_t>(i));
      return out;
    }
    const auto* arr = n->as_array();
    if (!arr || arr->empty()) fail_at(n, key, "must be a positive integer (a count) or a non-empty array of seeds");
    for (const auto& x : *arr) {
      if (!x.is_integer() || *x.value<int64_t>() < 0) fail_at(&x, key, "seeds must be non-negative integers");
      const auto s = static_cast<uint64_t>(*x.value<int64_t>());
      if (std::find(out.begin(), out.end(), s) != out.end()) fail_at(&x, key, cat("seed ", s, " is listed twice"));
      out.push_back(s);
    }
    return out;
  }
  const toml::table& table(const std::string& key) {
    const toml::node* n = node(key);
    if (!n) fail_at(nullptr, key, "missing (required)");
    if (!n->is_table()) fail_at(n, key, "must be a table");
    return *n->as_table();
  }
  // An array of tables ([[x]]); empty when absent.
  std::vector<const toml::table*> tables(const std::string& key) {
    std::vector<const toml::table*> out;
    const toml::node* n = node(key);
    if (!n) return out;
    const auto* arr = n->as_array();
    if (!arr) fail_at(n, key, cat("must be an array of tables ([[", qualified(key), "]])"));
    for (const auto& x : *arr) {
      if (!x.is_table()) fail_at(&x, key, cat("must be an array of tables ([[", qualified(key), "]])"));
      out.push_back(x.as_table());
    }
    return out;
  }

  // Call when every known key has been read.
  void reject_unknown_keys() const {
    for (const auto& [k, v] : t_) {
      const std::string key(k.str());
      if (!used_.count(key)) fail_at(&v, key, "unknown key (see reference/SCHEMA.md)");
    }
  }

 private:
  const toml::table& t_;
  std::string file_;
  std::string path_;
  std::set<std::string> used_;
};

void check_name(TableReader& r, const std::string& key, const std::string& value) {
  static const std::regex pattern("[a-z0-9._-]+");
  if (!std::regex_match(value, pattern)) r.fail_here(key, cat("'", value, "' must match [a-z0-9._-]+"));
}

// `set = {...}` values as --set text; lists of integers become "256,256".
std::vector<Setting> read_settings(TableReader& r, const toml::table& set) {
  std::vector<Setting> out;
  for (const auto& [k, v] : set) {
    const std::string key(k.str());
    std::string text;
    if (v.is_string()) text = *v.value<std::string>();
    else if (v.is_integer()) text = std::to_string(*v.value<int64_t>());
    else if (v.is_floating_point()) text = number_text(*v.value<double>());
    else if (v.is_boolean()) text = *v.value<bool>() ? "true" : "false";
    else if (const auto* arr = v.as_array()) {
      std::vector<std::string> items;
      for (const auto& x : *arr) {
        if (!x.is_integer()) r.fail_at(&x, "set." + key, "list values must be integers");
        items.push_back(std::to_string(*x.value<int64_t>()));
      }
      text = join(items, ",");
    } else {
      r.fail_at(&v, "set." + key, "must be a string, number, boolean or array of integers");
    }
    out.push_back({key, text, ""});
  }
  return out;
}

Group read_group(const toml::table& t, const std::string& file, size_t index) {
  TableReader r(t, file, cat("group[", index, "]"));
  Group g;
  g.line = r.line_of_table();
  g.name = r.string("name");
  check_name(r, "name", g.name);
  if (r.has("command")) {
    g.command = r.string("command");
    if (g.command.empty()) r.fail_here("command", "must be the program's command template");
    if (r.has("algo")) r.fail_here("algo", "a group with `command` runs that program: leave `algo` out");
    g.algo = "external";
  } else {
    g.algo = r.string("algo");
  }
  g.label = r.string_or("label", g.name);
  if (r.has("set")) {
    const toml::table& set = r.table("set");
    g.settings = read_settings(r, set);
    std::map<std::string, const toml::node*> sources;
    if (r.has("source")) {
      const toml::table& src = r.table("source");
      for (const auto& [k, v] : src) {
        if (!v.is_string()) r.fail_at(&v, cat("source.", k.str()), "must be a string");
        if (!set.contains(k.str()))
          r.fail_at(&v, cat("source.", k.str()), "names a key that `set` does not set");
        sources[std::string(k.str())] = &v;
      }
    }
    for (auto& s : g.settings) {
      const auto it = sources.find(s.key);
      if (it == sources.end())
        r.fail_at(set.get(s.key), "set." + s.key,
                  "has no source: add source." + s.key + " = \"where the value comes from\"");
      s.source = *it->second->value<std::string>();
    }
  } else if (r.has("source")) {
    r.fail_here("source", "given without `set`");
  }
  if (r.has("imported")) {
    if (r.has("set")) r.fail_here("imported", "a group of published results takes no `set` (nothing is trained)");
    for (const auto& [k, v] : r.table("imported")) {
      if (!v.is_string() || v.value<std::string>()->empty())
        r.fail_at(&v, cat("imported.", k.str()), "must be the path of a curve file");
      g.imported[std::string(k.str())] = *v.value<std::string>();
    }
    if (g.imported.empty()) r.fail_here("imported", "must name at least one env's curve file");
    g.provenance = r.string("provenance");
    if (g.provenance.empty()) r.fail_here("provenance", "must say where the numbers come from");
  } else if (r.has("provenance")) {
    r.fail_here("provenance", "only a group with `imported` curves takes a provenance");
  }
  r.reject_unknown_keys();
  return g;
}

struct BudgetDefaults {
  std::vector<uint64_t> seeds;
  int64_t steps = 0, eval_every = 0, checkpoint_every = 0;
  int eval_episodes = 0;
  bool has_seeds = false, has_steps = false, has_eval_every = false, has_eval_episodes = false;
};

Budget read_budget(const std::string& name, const toml::table& t, const std::string& file);

// `like`: copy the named budget's grid and overrides; its stage-0 seeds must be n per block.
void resolve_like(Reference& ref) {
  for (auto& b : ref.budgets) {
    if (!b.like.empty()) {
      const auto base = std::find_if(ref.budgets.begin(), ref.budgets.end(), [&](const Budget& o) { return o.name == b.like; });
      if (base == ref.budgets.end() || base->name == b.name)
        fail(ref.file, ":", b.line, ": budget.", b.name, ".like: no other budget '", b.like, "'");
      if (!base->like.empty())
        fail(ref.file, ":", b.line, ": budget.", b.name, ".like: budget '", b.like, "' is itself like '", base->like,
             "'; name that one");
      b.grid = base->grid;
      b.overrides = base->overrides;
    }
    if (b.sequential)
      for (const auto& block : b.grid)
        if (static_cast<int>(block.seeds.size()) != b.sequential->n)
          fail(ref.file, ":", block.line, ": budget ", b.name, ": a grid block has ", block.seeds.size(),
               " seeds, but its sequential design runs n = ", b.sequential->n, " per stage (the block's seeds are stage 1)");
  }
}

Budget read_budget(const std::string& name, const toml::table& t, const std::string& file) {
  TableReader r(t, file, "budget." + name);
  Budget b;
  b.name = name;
  b.line = r.line_of_table();
  b.description = r.string_or("description", "");
  b.like = r.string_or("like", "");
  if (r.has("sequential")) {
    TableReader q(r.table("sequential"), file, "budget." + name + ".sequential");
    SequentialDesign s;
    s.line = q.line_of_table();
    s.n = static_cast<int>(q.positive_integer("n"));
    s.K = static_cast<int>(q.positive_integer("K"));
    if (s.n < 2) q.fail_here("n", "must be at least 2 (seeds per group and stage)");
    if (s.K < 2) q.fail_here("K", "must be at least 2 (a single stage is the fixed design)");
    if (s.K > 20) q.fail_here("K", "must be at most 20");
    s.spending = q.string_or("spending", s.spending);
    if (s.spending != "linear" && s.spending != "obrien-fleming")
      q.fail_here("spending", "must be \"linear\" or \"obrien-fleming\"");
    if (q.has("permutations")) s.permutations = q.positive_integer("permutations");
    if (q.has("seed")) s.seed = static_cast<uint64_t>(q.integer("seed"));
    q.reject_unknown_keys();
    b.sequential = s;
  }
  BudgetDefaults d;
  if ((d.has_seeds = r.has("seeds"))) d.seeds = r.seeds("seeds");
  if ((d.has_steps = r.has("steps"))) d.steps = r.positive_integer("steps");
  if ((d.has_eval_every = r.has("eval_every"))) d.eval_every = r.positive_integer("eval_every");
  if ((d.has_eval_episodes = r.has("eval_episodes"))) d.eval_episodes = static_cast<int>(r.positive_integer("eval_episodes"));
  if (r.has("checkpoint_every")) {
    d.checkpoint_every = r.integer("checkpoint_every");
    if (d.checkpoint_every < 0) r.fail_here("checkpoint_every", "must be >= 0");
  }
  const auto grids = r.tables("grid");
  if (!b.like.empty() && (!grids.empty() || r.has("override") || d.has_seeds || d.has_steps || d.has_eval_every ||
                          d.has_eval_episodes))
    r.fail_here("like", "takes the grid, overrides and defaults of budget '" + b.like + "': give none of its own");
  if (grids.empty() && b.like.empty())
    r.fail_at(nullptr, "grid", "missing: a budget needs at least one [[budget." + name + ".grid]] (or like = \"<budget>\")");
  for (size_t i = 0; i < grids.size(); ++i) {
    TableReader g(*grids[i], file, cat("budget.", name, ".grid[", i, "]"));
    GridBlock block;
    block.line = g.line_of_table();
    block.groups = g.strings("groups");
    block.envs = g.strings("envs");
    if (block.groups.empty()) g.fail_here("groups", "must not be empty");
    if (block.envs.empty()) g.fail_here("envs", "must not be empty");
    auto need = [&](const std::string& key, bool has_default) {
      if (!g.has(key) && !has_default)
        g.fail_at(nullptr, key, cat("missing: set it here or in [budget.", name, "]"));
    };
    need("seeds", d.has_seeds);
    need("steps", d.has_steps);
    need("eval_every", d.has_eval_every);
    need("eval_episodes", d.has_eval_episodes);
    block.seeds = g.has("seeds") ? g.seeds("seeds") : d.seeds;
    block.steps = g.has("steps") ? g.positive_integer("steps") : d.steps;
    block.eval_every = g.has("eval_every") ? g.positive_integer("eval_every") : d.eval_every;
    block.eval_episodes = g.has("eval_episodes") ? static_cast<int>(g.positive_integer("eval_episodes")) : d.eval_episodes;
    block.checkpoint_every = g.has("checkpoint_every") ? g.integer("checkpoint_every") : d.checkpoint_every;
    if (block.checkpoint_every < 0) g.fail_here("checkpoint_every", "must be >= 0");
    if (g.has("env_options")) {
      for (const auto& [k, v] : g.table("env_options")) {
        if (!v.is_number()) g.fail_at(&v, cat("env_options.", k.str()), "must be a number");
        block.env_options[std::string(k.str())] = *v.value<double>();
      }
    }
    g.reject_unknown_keys();
    b.grid.push_back(std::move(block));
  }
  const auto overrides = r.tables("override");
  for (size_t i = 0; i < overrides.size(); ++i) {
    TableReader o(*overrides[i], file, cat("budget.", name, ".override[", i, "]"));
    BudgetOverride ov;
    ov.line = o.line_of_table();
    ov.groups = o.strings("groups");
    ov.settings = read_settings(o, o.table("set"));
    const std::string source = o.string("source");
    for (auto& s : ov.settings) s.source = source;
    o.reject_unknown_keys();
    b.overrides.push_back(std::move(ov));
  }
  r.reject_unknown_keys();
  return b;
}

const std::vector<std::string> kKinds = {"compare",     "ranking",     "value", "threshold",
                                        "analytic",    "sensitivity", "equivalence", "count"};

ClaimKind parse_kind(TableReader& r) {
  const std::string k = r.string("kind");
  for (size_t i = 0; i < kKinds.size(); ++i)
    if (kKinds[i] == k) return static_cast<ClaimKind>(i);
  r.fail_here("kind", cat("'", k, "' is not one of ", join(kKinds)));
}

std::vector<std::string> tests_for(ClaimKind kind) {
  switch (kind) {
    case ClaimKind::compare:
    case ClaimKind::ranking:
    case ClaimKind::count: return {"welch_one_sided", "mann_whitney"};
    case ClaimKind::equivalence: return {"tost", "noninferiority"};
    case ClaimKind::value: return {"ci_contains", "equivalence"};
    case ClaimKind::threshold: return {"t_one_sample"};
    case ClaimKind::analytic: return {"check"};
    case ClaimKind::sensitivity: return {"bootstrap_range"};
  }
  return {};
}

// `origin`: a number, or a table env = number covering every env of the claim; only with a
// relative margin or tolerance (`relative`), which it is measured from.
void read_origin(TableReader& r, Claim& c, bool relative, const char* relative_key) {
  if (!r.has("origin")) return;
  if (!relative) r.fail_here("origin", cat("applies only with ", relative_key, " (the level a relative margin is measured from)"));
  const toml::node* n = r.node("origin");
  if (n->is_table()) {
    for (const auto& [k, v] : *n->as_table()) {
      if (!v.is_number()) r.fail_at(&v, cat("origin.", k.str()), "must be a number");
      const std::string env(k.str());
      if (std::find(c.envs.begin(), c.envs.end(), env) == c.envs.end())
        r.fail_at(&v, cat("origin.", env), "names an env that is not in `envs`");
      c.origins[env] = *v.value<double>();
    }
    for (const auto& env : c.envs)
      if (!c.origins.count(env)) r.fail_here("origin", cat("has no origin for env ", env, " of `envs`"));
  } else {
    c.origin = r.number("origin");
  }
}

// `exclude = [{ budget = "short", envs = [...], worse = [...], rule = "R2", reason = "..." }, ...]`.
void read_exclusions(TableReader& r, Claim& c) {
  const toml::node* n = r.node("exclude");
  const auto* arr = n->as_array();
  if (!arr || arr->empty()) r.fail_at(n, "exclude", "must be a non-empty array of tables");
  static const std::vector<std::string> rules = {"R1", "R2", "R3", "R4"};
  for (const auto& item : *arr) {
    const auto* t = item.as_table();
    if (!t) r.fail_at(&item, "exclude", "each exclusion must be a table { budget, rule, reason, [envs], [worse] }");
    TableReader e(*t, r.file(), r.qualified("exclude"));
    Exclusion x;
    x.budget = e.string("budget");
    x.rule = e.string("rule");
    if (std::find(rules.begin(), rules.end(), x.rule) == rules.end())
      e.fail_here("rule", cat("'", x.rule, "' is not one of R1 (phase), R2 (coverage), R3 (degenerate metric), R4 (no learning)"));
    x.reason = e.string("reason");
    if (x.reason.empty()) e.fail_here("reason", "must give the reason");
    if (e.has("envs")) x.envs = e.strings("envs");
    if (e.has("worse")) x.worse = e.string_or_strings("worse");
    for (const auto& env : x.envs)
      if (std::find(c.envs.begin(), c.envs.end(), env) == c.envs.end())
        e.fail_here("envs", cat("names ", env, ", which is not in the claim's `envs`"));
    e.reject_unknown_keys();
    c.exclusions.push_back(std::move(x));
  }
}

// The keys every claim has: id, says, where, kind, note.
Claim read_claim_header(TableReader& r) {
  Claim c;
  c.line = r.line_of_table();
  c.id = r.string("id");
  check_name(r, "id", c.id);
  c.says = r.string("says");
  c.where = r.string("where");
  c.kind = parse_kind(r);
  c.note = r.string_or("note", "");
  return c;
}

// A claim not evaluated here gives the reason; the keys that describe it for the reader are allowed
// and not needed.
void accept_descriptive_keys(TableReader& r) {
  for (const std::string k : {"budgets", "envs", "metric", "test", "better", "worse", "pairs", "order", "group",
                              "values", "check", "direction", "require", "op", "bound", "value_label", "stable",
                              "sensitive", "groups", "margin", "margin_rel", "margin_of", "margin_floor_sd", "at_least",
                              "at_most", "tolerance", "tolerance_rel", "threshold", "window", "column", "final_k",
                              "origin", "better_rule", "exclude", "versus_envs"})
    if (r.has(k)) r.node(k);
}

// What an empirical claim measures: budgets, envs, the metric and its parameters, and require.
void read_measurement(TableReader& r, Claim& c) {
  c.budgets = r.strings("budgets");
  c.envs = r.strings("envs");
  if (c.envs.empty()) r.fail_here("envs", "must not be empty");
  c.metric = r.string("metric");
  if (!is_known_metric(c.metric))
    r.fail_here("metric", cat("'", c.metric,
                              "' is not one of final_return, auc, steps_to_threshold, steps_to_converge, "
                              "window_return, max_return, mean_q, loss_variance, return_jitter, peak_rss_mib, diagnostic:<column>"));
  if (r.has("final_k")) c.final_k = static_cast<int>(r.positive_integer("final_k"));
  if (c.metric == "steps_to_threshold") {
    if (!r.has("threshold")) r.fail_at(nullptr, "threshold", "missing (required by metric steps_to_threshold)");
    c.threshold = r.number("threshold");
  } else if (r.has("threshold")) {
    r.fail_here("threshold", "only metric steps_to_threshold takes a threshold");
  }
  if (c.metric == "window_return") {
    if (!r.has("window")) r.fail_at(nullptr, "window", "missing (required by metric window_return: [first step, last step])");
    const auto w = r.integers("window");
    if (w.size() != 2 || w[0] < 0 || w[1] < w[0]) r.fail_here("window", "must be [first step, last step] with 0 <= first <= last");
    c.window = std::make_pair(w[0], w[1]);
  } else if (r.has("window")) {
    r.fail_here("window", "only metric window_return takes a window");
  }
  if (c.metric == "mean_q" || c.metric == "loss_variance") {
    c.column = r.string_or("column", c.metric == "mean_q" ? "q_mean" : "critic_loss");
  } else if (r.has("column")) {
    r.fail_here("column", "only metrics mean_q and loss_variance take a column");
  }
  if (c.kind == ClaimKind::count && r.has("require"))
    r.fail_here("require", "kind count decides by at_least / at_most, not by require");
  c.require = r.string_or("require", "all");
  if (c.require != "all" && c.require != "any") r.fail_here("require", "must be \"all\" or \"any\"");
}

// higher | lower; metrics where less is better (steps, loss variance) default to lower.
void read_direction(TableReader& r, Claim& c) {
  const bool lower_default = c.metric == "steps_to_threshold" || c.metric == "steps_to_converge" || c.metric == "loss_variance";
  const std::string d = r.string_or("direction", lower_default ? "lower" : "higher");
  if (d != "higher" && d != "lower") r.fail_here("direction", "must be \"higher\" or \"lower\"");
  c.direction = d == "lower" ? Direction::lower : Direction::higher;
}

// `pairs = [[a, b], ...]`; first and second name the two places in the messages ("better", "worse").
void read_pairs(TableReader& r, Claim& c, const char* first, const char* second) {
  const toml::node* n = r.node("pairs");
  const auto* arr = n->as_array();
  if (!arr || arr->empty()) r.fail_at(n, "pairs", cat("must be a non-empty array of [", first, ", ", second, "] pairs"));
  for (const auto& p : *arr) {
    const auto names = p.is_array() ? r.strings_of(&p, "pairs") : std::vector<std::string>{};
    if (names.size() != 2) r.fail_at(&p, "pairs", cat("each pair must be [", first, " group, ", second, " group]"));
    c.pairs.emplace_back(names[0], names[1]);
  }
}

void read_equivalence(TableReader& r, Claim& c) {
  if (r.has("pairs")) {
    if (r.has("groups")) r.fail_here("pairs", "give either pairs or groups");
    read_pairs(r, c, "first", "second");
  } else {
    const auto members = r.strings("groups");
    if (members.size() < 2) r.fail_here("groups", "needs at least two groups (every pair is tested)");
    for (size_t i = 0; i < members.size(); ++i)
      for (size_t j = i + 1; j < members.size(); ++j) c.pairs.emplace_back(members[i], members[j]);
  }
  for (const auto& [a, b] : c.pairs)
    if (a == b) r.fail_here(r.has("pairs") ? "pairs" : "groups", cat("compares group '", a, "' with itself"));
  if (r.has("margin") && r.node("margin")->is_table()) {
    for (const auto& [k, v] : r.table("margin")) {
      if (!v.is_number() || !(*v.value<double>() > 0))
        r.fail_at(&v, cat("margin.", k.str()), "must be a positive number");
      const std::string env(k.str());
      if (std::find(c.envs.begin(), c.envs.end(), env) == c.envs.end())
        r.fail_at(&v, cat("margin.", env), "names an env that is not in `envs`");
      c.margins[env] = *v.value<double>();
    }
    for (const auto& env : c.envs)
      if (!c.margins.count(env)) r.fail_here("margin", cat("has no margin for env ", env, " of `envs`"));
  } else {
    c.margin = r.optional_number("margin");
  }
  c.margin_rel = r.optional_number("margin_rel");
  const bool absolute = c.margin || !c.margins.empty();
  if (absolute && c.margin_rel) r.fail_here("margin_rel", "give either margin or margin_rel");
  if (!absolute && !c.margin_rel)
    r.fail_at(nullptr, "margin", "missing (an equivalence claim needs margin or margin_rel)");
  if ((c.margin && !(*c.margin > 0)) || (c.margin_rel && !(*c.margin_rel > 0)))
    r.fail_here(c.margin ? "margin" : "margin_rel", "must be positive");
  read_origin(r, c, c.margin_rel.has_value(), "margin_rel");
  if (r.has("margin_of")) {
    const std::string of = r.string("margin_of");
    if (of != "pair" && of != "second") r.fail_here("margin_of", cat("'", of, "' is not pair or second"));
    if (!c.margin_rel) r.fail_here("margin_of", "only a relative margin (margin_rel) is measured from a group");
    c.margin_of_second = of == "second";
  }
  if (r.has("margin_floor_sd")) {
    c.margin_floor_sd = r.number("margin_floor_sd");
    if (!(c.margin_floor_sd >= 0) || !std::isfinite(c.margin_floor_sd)) r.fail_here("margin_floor_sd", "must be >= 0");
    if (!c.margin_of_second) r.fail_here("margin_floor_sd", "needs margin_of = \"second\" (the group whose spread it is)");
  }
  read_direction(r, c);
}

void read_count(TableReader& r, Claim& c) {
  const std::vector<std::string> better = r.string_or_strings("better");
  c.worse = r.string_or_strings("worse");
  if (better.empty()) r.fail_here("better", "must name at least one group");
  if (c.worse.empty()) r.fail_here("worse", "must name at least one group");
  const std::string rule = r.string_or("better_rule", better.size() > 1 ? "" : "one");
  if (better.size() > 1 && rule != "any")
    r.fail_at(nullptr, "better_rule", "several `better` groups need better_rule = \"any\" (one of them beats every worse group)");
  if (better.size() == 1 && rule != "one") r.fail_here("better_rule", "applies only to several `better` groups");
  c.better = better.front();
  if (better.size() > 1) c.better_set = better;
  for (const auto& b : better)
    for (const auto& w : c.worse) c.pairs.emplace_back(b, w);
  if (r.has("at_least") == r.has("at_most"))
    r.fail_at(r.has("at_least") ? r.node("at_least") : nullptr, "at_least",
              "give exactly one of at_least and at_most");
  const int n = static_cast<int>(c.envs.size());
  if (r.has("at_least")) {
    const int64_t k = r.integer("at_least");
    if (k < 1 || k > n) r.fail_here("at_least", cat("must lie in 1..", n, " (the number of envs), got ", k));
    c.at_least = static_cast<int>(k);
  } else {
    const int64_t k = r.integer("at_most");
    if (k < 0 || k >= n) r.fail_here("at_most", cat("must lie in 0..", n - 1, " (fewer than the envs), got ", k));
    c.at_most = static_cast<int>(k);
  }
  read_direction(r, c);
}

void read_compare(TableReader& r, Claim& c) {
  if (r.has("pairs")) {
    if (r.has("better") || r.has("worse")) r.fail_here("pairs", "give either pairs or better/worse");
    read_pairs(r, c, "better", "worse");
  } else {
    c.better = r.string("better");
    c.worse = r.string_or_strings("worse");
    if (c.worse.empty()) r.fail_here("worse", "must name at least one group");
    for (const auto& w : c.worse) c.pairs.emplace_back(c.better, w);
  }
  read_direction(r, c);
  if (r.has("versus_envs")) {
    c.versus_envs = r.strings("versus_envs");
    if (c.versus_envs.empty()) r.fail_here("versus_envs", "must not be empty");
    for (const auto& v : c.versus_envs)
      if (std::find(c.envs.begin(), c.envs.end(), v) != c.envs.end())
        r.fail_here("versus_envs", cat("names ", v, ", which is also in `envs`"));
  }
}

void read_ranking(TableReader& r, Claim& c) {
  const toml::node* n = r.node("order");
  if (!n) r.fail_at(nullptr, "order", "missing (required by kind ranking)");
  const auto* arr = n->as_array();
  if (!arr || arr->size() < 2) r.fail_at(n, "order", "must be an array of at least two tiers (groups or arrays of groups)");
  for (const auto& tier : *arr) {
    if (tier.is_string()) c.order.push_back({*tier.value<std::string>()});
    else if (tier.is_array()) {
      auto names = r.strings_of(&tier, "order");
      if (names.empty()) r.fail_at(&tier, "order", "a tier must not be empty");
      c.order.push_back(std::move(names));
    } else {
      r.fail_at(&tier, "order", "each tier must be a group name or an array of group names");
    }
  }
  read_direction(r, c);
}

void read_value(TableReader& r, Claim& c) {
  c.group = r.string("group");
  for (const auto& [k, v] : r.table("values")) {
    if (!v.is_number()) r.fail_at(&v, cat("values.", k.str()), "must be a number");
    c.values[std::string(k.str())] = *v.value<double>();
  }
  for (const auto& env : c.envs)
    if (!c.values.count(env)) r.fail_here("values", cat("has no value for env ", env, " of `envs`"));
  for (const auto& [env, v] : c.values)
    if (std::find(c.envs.begin(), c.envs.end(), env) == c.envs.end())
      r.fail_here("values", cat("gives a value for ", env, ", which is not in `envs`"));
  c.value_label = r.string_or("value_label", "the paper");
  c.tolerance = r.optional_number("tolerance");
  c.tolerance_rel = r.optional_number("tolerance_rel");
  if (c.tolerance && c.tolerance_rel) r.fail_here("tolerance_rel", "give either tolerance or tolerance_rel");
  if ((c.tolerance && *c.tolerance <= 0) || (c.tolerance_rel && *c.tolerance_rel <= 0))
    r.fail_here(c.tolerance ? "tolerance" : "tolerance_rel", "must be positive");
  if (c.test == "equivalence" && !c.tolerance && !c.tolerance_rel)
    r.fail_at(nullptr, "tolerance", "missing (test equivalence needs tolerance or tolerance_rel)");
  if (c.test == "ci_contains" && (c.tolerance || c.tolerance_rel)) c.test = "equivalence";
  read_origin(r, c, c.tolerance_rel.has_value(), "tolerance_rel");
}

void read_threshold(TableReader& r, Claim& c) {
  c.group = r.string("group");
  c.op = r.string("op");
  if (c.op != ">" && c.op != "<") r.fail_here("op", "must be \">\" or \"<\"");
  c.bound = r.number("bound");
}

void read_sensitivity(TableReader& r, Claim& c) {
  c.stable = r.strings("stable");
  c.sensitive = r.strings("sensitive");
  if (c.stable.size() < 2) r.fail_here("stable", "needs at least two groups (one per coefficient)");
  if (c.sensitive.size() < 2) r.fail_here("sensitive", "needs at least two groups (one per coefficient)");
}

Claim read_claim(const toml::table& t, const std::string& file, size_t index) {
  const std::string id_hint = t.contains("id") && t.get("id")->is_string() ? *t.get("id")->value<std::string>() : "";
  TableReader r(t, file, id_hint.empty() ? cat("claim[", index, "]") : cat("claim[", index, "] (", id_hint, ")"));
  Claim c = read_claim_header(r);
  if (r.has("not_evaluated")) {
    c.not_evaluated = r.string("not_evaluated");
    if (c.not_evaluated.empty()) r.fail_here("not_evaluated", "must give the reason");
    accept_descriptive_keys(r);
    r.reject_unknown_keys();
    return c;
  }
  if (c.kind != ClaimKind::analytic)
    read_measurement(r, c);
  else if (r.has("budgets"))
    c.budgets = r.strings("budgets");
  const auto allowed = tests_for(c.kind);
  c.test = r.string_or("test", allowed.front());
  if (std::find(allowed.begin(), allowed.end(), c.test) == allowed.end())
    r.fail_here("test", cat("'", c.test, "' does not fit kind ", to_string(c.kind), "; use one of ", join(allowed)));
  switch (c.kind) {
    case ClaimKind::equivalence: read_equivalence(r, c); break;
    case ClaimKind::count: read_count(r, c); break;
    case ClaimKind::compare: read_compare(r, c); break;
    case ClaimKind::ranking: read_ranking(r, c); break;
    case ClaimKind::value: read_value(r, c); break;
    case ClaimKind::threshold: read_threshold(r, c); break;
    case ClaimKind::analytic: c.check = r.string("check"); break;
    case ClaimKind::sensitivity: read_sensitivity(r, c); break;
  }
  if (r.has("exclude")) read_exclusions(r, c);
  r.reject_unknown_keys();
  return c;
}

PaperNumber read_paper_number(const toml::table& t, const std::string& file, size_t index) {
  TableReader r(t, file, cat("paper_number[", index, "]"));
  PaperNumber p;
  p.where = r.string("where");
  p.what = r.string("what");
  p.value = r.number("value");
  p.algo = r.string_or("algo", "");
  p.env = r.string_or("env", "");
  p.note = r.string_or("note", "");
  p.std = r.optional_number("std");
  p.n = r.optional_number("n");
  p.steps = r.optional_number("steps");
  r.reject_unknown_keys();
  return p;
}

ContextNumber read_context(const toml::table& t, const std::string& file, size_t index) {
  TableReader r(t, file, cat("context[", index, "]"));
  ContextNumber c;
  c.source = r.string("source");
  c.protocol = r.string("protocol");
  c.algo = r.string("algo");
  c.env = r.string("env");
  c.value = r.number("value");
  c.std = r.optional_number("std");
  c.n = r.optional_number("n");
  c.steps = r.optional_number("steps");
  r.reject_unknown_keys();
  return c;
}

// Cross-references: every group, budget and (group, env) a claim needs must exist.
void validate(const Reference& ref, const toml::table& root) {
  auto line_of = [&](int line) { return cat(ref.file, ":", line, ": "); };
  std::set<std::string> names;
  for (const auto& g : ref.groups)
    if (!names.insert(g.name).second) fail(line_of(g.line), "group.name: '", g.name, "' is defined twice");
  std::vector<std::string> all_names;
  for (const auto& g : ref.groups) all_names.push_back(g.name);
  auto need_group = [&](int line, const std::string& key, const std::string& name) {
    if (!names.count(name))
      fail(line_of(line), key, ": unknown group '", name, "'; groups: ", join(all_names));
  };
  for (const auto& b : ref.budgets) {
    for (size_t i = 0; i < b.grid.size(); ++i)
      for (const auto& g : b.grid[i].groups) {
        need_group(b.grid[i].line, cat("budget.", b.name, ".grid[", i, "].groups"), g);
        const Group& group = ref.group(g);
        if (group.is_imported())
          for (const auto& env : b.grid[i].envs)
            if (!group.imported.count(env))
              fail(line_of(b.grid[i].line), "budget.", b.name, ".grid[", i, "]: group '", g,
                   "' holds published curves, and none for ", env, " (add imported.\"", env, "\" to the group)");
      }
    for (size_t i = 0; i < b.overrides.size(); ++i)
      for (const auto& g : b.overrides[i].groups) {
        need_group(b.overrides[i].line, cat("budget.", b.name, ".override[", i, "].groups"), g);
        if (ref.group(g).is_imported())
          fail(line_of(b.overrides[i].line), "budget.", b.name, ".override[", i, "]: group '", g,
               "' holds published curves: nothing to override");
      }
  }
  std::set<std::string> ids;
  std::vector<std::string> budget_names;
  for (const auto& b : ref.budgets) budget_names.push_back(b.name);
  for (const auto& c : ref.claims) {
    const std::string key = cat("claim (", c.id, ")");
    if (!ids.insert(c.id).second) fail(line_of(c.line), key, ".id: '", c.id, "' is used twice");
    if (!c.not_evaluated.empty()) continue;
    for (const auto& g : c.groups()) need_group(c.line, key, g);
    for (const auto& bn : c.budgets) {
      if (!ref.has_budget(bn))
        fail(line_of(c.line), key, ".budgets: unknown budget '", bn, "'; budgets: ", join(budget_names));
      if (c.kind == ClaimKind::analytic) continue;
      const Budget& b = ref.budget(bn);
      for (const auto& g : c.groups())
        for (const auto& env : c.envs)
          if (!b.covers(g, env))
            fail(line_of(c.line), key, ".budgets: budget '", bn, "' has no runs of group '", g, "' on ", env,
                 " (add them to a [[budget.", bn, ".grid]] or drop the budget from the claim)");
    }
  }
  (void)root;
}

}  // namespace

std::string to_string(ClaimKind kind) { return kKinds.at(static_cast<size_t>(kind)); }

std::string to_string(Direction d) { return d == Direction::lower ? "lower" : "higher"; }

bool is_known_metric(const std::string& metric) {
  static const std::set<std::string> known = {"final_return", "auc",           "steps_to_threshold", "steps_to_converge",
                                              "max_return",   "mean_q",        "loss_variance",      "return_jitter",
                                              "peak_rss_mib", "window_return"};
  if (known.count(metric)) return true;
  return metric.rfind("diagnostic:", 0) == 0 && metric.size() > std::string("diagnostic:").size();
}

bool Budget::covers(const std::string& group, const std::string& env) const {
  for (const auto& b : grid)
    if (std::find(b.groups.begin(), b.groups.end(), group) != b.groups.end() &&
        std::find(b.envs.begin(), b.envs.end(), env) != b.envs.end())
      return true;
  return false;
}

const GridBlock* Budget::block_of(const std::string& group, const std::string& env) const {
  for (const auto& b : grid)
    if (std::find(b.groups.begin(), b.groups.end(), group) != b.groups.end() &&
        std::find(b.envs.begin(), b.envs.end(), env) != b.envs.end())
      return &b;
  return nullptr;
}

std::vector<uint64_t> Budget::stage_seeds(const GridBlock& block, int stage) const {
  if (stage == 0 || !sequential) return block.seeds;
  const uint64_t after = *std::max_element(block.seeds.begin(), block.seeds.end()) + 1;
  std::vector<uint64_t> out;
  for (int i = 0; i < sequential->n; ++i) out.push_back(after + static_cast<uint64_t>((stage - 1) * sequential->n + i));
  return out;
}

double Claim::origin_for(const std::string& env) const {
  if (origin) return *origin;
  const auto it = origins.find(env);
  return it == origins.end() ? 0.0 : it->second;
}

bool Exclusion::covers(const std::string& b, const std::string& env, const std::string& other) const {
  return b == budget && (envs.empty() || std::find(envs.begin(), envs.end(), env) != envs.end()) &&
         (worse.empty() || std::find(worse.begin(), worse.end(), other) != worse.end());
}

double Claim::margin_for(const std::string& env) const {
  if (margin) return *margin;
  const auto it = margins.find(env);
  if (it == margins.end()) fail("claim ", id, ": no absolute margin for env ", env);
  return it->second;
}

std::vector<std::string> Claim::groups() const {
  std::vector<std::string> out;
  auto add = [&](const std::string& g) {
    if (!g.empty() && std::find(out.begin(), out.end(), g) == out.end()) out.push_back(g);
  };
  add(better);
  for (const auto& w : worse) add(w);
  for (const auto& [b, w] : pairs) {
    add(b);
    add(w);
  }
  for (const auto& g : stable) add(g);
  for (const auto& g : sensitive) add(g);
  for (const auto& tier : order)
    for (const auto& g : tier) add(g);
  add(group);
  return out;
}

const Group& Reference::group(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& g : groups) {
    if (g.name == name) return g;
    names.push_back(g.name);
  }
  fail(file, ": unknown group '", name, "'; groups: ", join(names));
}

bool Reference::has_budget(const std::string& name) const {
  return std::any_of(budgets.begin(), budgets.end(), [&](const Budget& b) { return b.name == name; });
}

const Budget& Reference::budget(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& b : budgets) {
    if (b.name == name) return b;
    names.push_back(b.name);
  }
  fail(file, ": no budget '", name, "'; budgets: ", join(names));
}

Reference parse_reference(const std::string& text, const std::string& source, const std::string& expected_id) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& err) {
    fail(source, ":", err.source().begin.line, ":", err.source().begin.column, ": ", err.description());
  }
  Reference ref;
  ref.file = source;
  TableReader top(root, source, "");

  {
    const toml::node* pn = top.node("paper");
    if (!pn) top.fail_at(nullptr, "paper", "missing: the file needs a [paper] table");
    if (!pn->is_table()) top.fail_at(pn, "paper", "must be a table");
    TableReader p(*pn->as_table(), source, "paper");
    ref.id = p.string("id");
    check_name(p, "id", ref.id);
    if (!expected_id.empty() && ref.id != expected_id)
      p.fail_here("id", cat("is '", ref.id, "' but the file is named for '", expected_id, "'"));
    ref.title = p.string("title");
    ref.seed_file = p.string_or("seed_file", "");  // empty: a target with no paper (e.g. baselines)
    ref.authors = p.string_or("authors", "");
    if (p.has("deviations")) ref.deviations = p.strings("deviations");
    p.reject_unknown_keys();
  }
  if (top.has("stats")) {
    TableReader s(top.table("stats"), source, "stats");
    if (s.has("alpha")) ref.stats.alpha = s.number("alpha");
    if (ref.stats.alpha <= 0 || ref.stats.alpha >= 1) s.fail_here("alpha", "must lie in (0, 1)");
    if (s.has("target_power")) ref.stats.target_power = s.number("target_power");
    if (ref.stats.target_power <= 0 || ref.stats.target_power >= 1) s.fail_here("target_power", "must lie in (0, 1)");
    if (s.has("final_k")) ref.stats.final_k = static_cast<int>(s.positive_integer("final_k"));
    if (s.has("bootstrap_resamples")) ref.stats.bootstrap_resamples = static_cast<int>(s.positive_integer("bootstrap_resamples"));
    ref.stats.margin_rule = s.string_or("margin_rule", "");
    s.reject_unknown_keys();
  }
  const auto groups = top.tables("group");
  for (size_t i = 0; i < groups.size(); ++i) ref.groups.push_back(read_group(*groups[i], source, i));
  if (top.has("budget")) {
    const toml::table& budgets = top.table("budget");
    for (const auto& [k, v] : budgets) {
      if (!v.is_table()) top.fail_at(&v, cat("budget.", k.str()), "must be a table ([budget.name])");
      ref.budgets.push_back(read_budget(std::string(k.str()), *v.as_table(), source));
    }
    // toml++ iterates keys in sorted order; keep the order the file wrote them in.
    std::sort(ref.budgets.begin(), ref.budgets.end(), [](const Budget& a, const Budget& b) { return a.line < b.line; });
    resolve_like(ref);
  }
  const auto claims = top.tables("claim");
  for (size_t i = 0; i < claims.size(); ++i) ref.claims.push_back(read_claim(*claims[i], source, i));
  const auto numbers = top.tables("paper_number");
  for (size_t i = 0; i < numbers.size(); ++i) ref.paper_numbers.push_back(read_paper_number(*numbers[i], source, i));
  if (top.has("normalization")) {
    TableReader n(top.table("normalization"), source, "normalization");
    for (const auto& [k, v] : n.table("random")) {
      if (!v.is_number()) n.fail_at(&v, cat("random.", k.str()), "must be a number (the random policy's return)");
      ref.random_return[std::string(k.str())] = *v.value<double>();
    }
    ref.normalization_source = n.string("source");
    n.reject_unknown_keys();
  }
  const auto context = top.tables("context");
  for (size_t i = 0; i < context.size(); ++i) ref.context.push_back(read_context(*context[i], source, i));
  top.reject_unknown_keys();
  validate(ref, root);
  return ref;
}

Reference load_reference(const std::filesystem::path& file) {
  return parse_reference(read_file(file), file.string(), file.stem().string());
}

}  // namespace rlrepro::replicate
