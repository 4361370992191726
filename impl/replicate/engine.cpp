#include "replicate/engine.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/build_info.hpp"
#include "core/error.hpp"
#include "execute/console_progress.hpp"
#include "execute/cost_model.hpp"
#include "replicate/report_pictures.hpp"
#include "replicate/report_writer.hpp"
#include "replicate/run_index.hpp"

namespace rlrepro::replicate {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

// "32.9%": how much less `ours` is than `before`, to a tenth of a percent (a target of "a third"
// must not be met by rounding).
std::string percent_less(double ours, double before) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100.0 * (1.0 - ours / before));
  return buf;
}

bool is_source_dir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p / "reference", ec) && fs::exists(p / "CMakeLists.txt", ec);
}

std::string host_name() {
  char host[256] = {0};
  ::gethostname(host, sizeof host - 1);
  return host;
}

// Runs a program to completion with stdout and stderr appended to `log`; returns its exit status
// (or -1 when it could not be started or was killed).
int run_program(const std::vector<std::string>& args, const fs::path& log) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::close(fd);
    }
    ::execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

json read_json_or_null(const fs::path& p) {
  if (!fs::exists(p)) return nullptr;
  return json::parse(read_file(p));
}

std::string run_label(const PlannedRun& r) { return cat(r.group, " on ", r.env, " seed ", r.seed); }

}  // namespace

std::string budget_cost_line(const Reference& ref, const std::string& budget, const EnginePaths& paths) {
  try {
    const GridPlan plan = expand_grid(ref, budget, paths.runs);
    const CostModel cost = CostModel::from_runs(paths.runs / ref.id);
    double total = 0;
    const auto unique = plan.unique_runs();
    size_t published = 0;
    for (const PlannedRun* r : unique)
      if (r->is_imported()) ++published;
      else total += cost.estimate_seconds(r->spec);
    std::string line = cat(unique.size() - published, " runs", published ? cat(" (and ", published, " published curves read)") : "", ", about ", format_duration(total), " of single-core compute (",
                           format_duration(total / 2), " on 2 cores)");
    if (const auto& q = ref.budget(budget).sequential)
      line = cat("stage 1: ", line, "; every later stage, at most ", q->K - 1, " more of ", q->n,
                 " seeds per group, runs only the pairs of comparisons still open");
    if (!plan.skipped_groups.empty()) line += cat("; skips ", join(plan.skipped_groups), " (not implemented)");
    return line;
  } catch (const std::exception& e) {
    return cat("cost unknown: ", e.what());
  }
}

fs::path locate_source_dir() {
  std::vector<std::string> tried;
  if (const char* env = std::getenv("RLREPRO_SOURCE_DIR"); env && *env) {
    if (is_source_dir(env)) return fs::weakly_canonical(env);
    tried.push_back(cat(env, " (RLREPRO_SOURCE_DIR)"));
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path up = exe.parent_path().parent_path().parent_path();  // build/bin/rlrepro -> source
    if (is_source_dir(up)) return up;
    tried.push_back(cat(up.string(), " (the binary's ../..)"));
  }
  for (fs::path p = fs::current_path(); ; p = p.parent_path()) {
    if (is_source_dir(p)) return p;
    tried.push_back(p.string());
    if (p == p.parent_path()) break;
  }
  fail("cannot find the rlrepro source tree (a folder with reference/ and CMakeLists.txt); tried: ", join(tried),
       ". Set RLREPRO_SOURCE_DIR.");
}

EnginePaths default_paths(const fs::path& source) {
  return {source, source / "runs", source / "results", source / "reports"};
}

std::vector<std::string> list_papers(const fs::path& source) {
  std::vector<std::string> ids;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(source / "reference", ec))
    if (e.path().extension() == ".toml") ids.push_back(e.path().stem().string());
  std::sort(ids.begin(), ids.end());
  return ids;
}

Reference load_paper(const EnginePaths& paths, const std::string& paper) {
  const fs::path file = paths.source / "reference" / (paper + ".toml");
  if (!fs::exists(file))
    fail("no reference file for paper '", paper, "' (", file.string(), "); papers: ", join(list_papers(paths.source)));
  return load_reference(file);
}

fs::path results_dir(const EnginePaths& paths, const std::string& paper, const std::string& budget) {
  return paths.results / paper / budget;
}

fs::path report_file(const EnginePaths& paths, const std::string& paper, const std::string& budget) {
  if (budget == "smoke") return paths.reports / "smoke" / (paper + ".md");
  // A sequential budget's report sits beside the fixed one it is `like`, in a folder of its own.
  try {
    const Reference ref = load_paper(paths, paper);
    if (ref.has_budget(budget) && ref.budget(budget).sequential) return paths.reports / budget / (paper + ".md");
  } catch (const std::exception&) {
  }
  return paths.reports / (paper + ".md");
}

namespace {

// One evaluation of the runs a plan lists.
struct Evaluation {
  GridPlan plan;
  RunIndex index;
  ClaimsDocument claims;
};

Evaluation evaluate_plan(const Reference& ref, const std::string& budget, const fs::path& runs_root,
                         const RegistryView& registry, const CheckRunner& checks, const LaterStages& later) {
  Evaluation ev{expand_grid(ref, budget, runs_root, registry, later), {}, {}};
  write_missing_imported_runs(ev.plan);  // published curves are read, never trained
  ev.index = RunIndex::scan(ev.plan);
  EvaluationContext ctx;
  ctx.budget = budget;
  ctx.has_algo = registry.has_algo;
  ctx.samples = samples_from_runs(ev.index);
  ctx.checks = checks;
  const Budget& b = ref.budget(budget);
  if (b.sequential) ctx.sequential = &b;
  ev.claims = evaluate_claims(ref, ctx);
  return ev;
}

// Sequential budgets: the pairs the next stage runs, when the last evaluation ran every interim
// its stages allow and is not done; nullopt otherwise (done, or waiting for runs of a stage).
std::optional<PairSet> next_stage_pairs(const ClaimsDocument& claims, size_t stages_planned) {
  if (!claims.sequential) return std::nullopt;
  const SequentialRecord& q = *claims.sequential;
  if (q.done || q.interims_run < static_cast<int>(stages_planned)) return std::nullopt;
  return PairSet(q.open_pairs.begin(), q.open_pairs.end());
}

// Replays a sequential budget's stages from the runs on disk: stage s + 1 is added while interim
// s ran and left comparisons open and some run of stage s + 1 exists (so a stage nobody started
// is not listed as missing runs). A fixed budget is one evaluation.
Evaluation evaluate_existing_stages(const Reference& ref, const std::string& budget, const fs::path& runs_root,
                                    const RegistryView& registry, const CheckRunner& checks) {
  if (!ref.budget(budget).sequential) return evaluate_plan(ref, budget, runs_root, registry, checks, {});
  // The stages need only the comparisons: the analytic checks run once, on the last evaluation.
  LaterStages later;
  Evaluation ev = evaluate_plan(ref, budget, runs_root, registry, CheckRunner{}, later);
  for (;;) {
    const auto next = next_stage_pairs(ev.claims, later.size() + 1);
    if (!next) break;
    LaterStages more = later;
    more.push_back(*next);
    const GridPlan plan = expand_grid(ref, budget, runs_root, registry, more);
    const bool started = std::any_of(plan.runs.begin(), plan.runs.end(), [&](const PlannedRun& r) {
      return r.stage == static_cast<int>(more.size()) && fs::exists(r.dir / "config.json");
    });
    if (!started) break;
    later = std::move(more);
    ev = evaluate_plan(ref, budget, runs_root, registry, CheckRunner{}, later);
  }
  return checks ? evaluate_plan(ref, budget, runs_root, registry, checks, later) : ev;
}

}  // namespace

GridPlan plan_on_disk(const EnginePaths& paths, const Reference& ref, const std::string& budget) {
  return evaluate_existing_stages(ref, budget, paths.runs, live_registry(), CheckRunner{}).plan;
}

std::vector<RunJob> jobs_for(const GridPlan& plan, const CostModel& cost) {
  std::vector<RunJob> jobs;
  for (const PlannedRun* r : plan.unique_runs())
    if (!r->is_imported())  // published curves: written by write_missing_imported_runs, never run
      jobs.push_back({run_label(*r), r->spec, r->dir, cost.estimate_seconds(r->spec)});
  return jobs;
}

std::string describe_plan(const Reference& ref, const GridPlan& plan, const CostModel& cost, int jobs) {
  std::ostringstream out;
  out << "paper " << ref.id << " (" << ref.title << "), budget " << plan.budget << "\n";
  const Budget& b = ref.budget(plan.budget);
  if (!b.description.empty()) out << "  " << b.description << "\n";
  out << "  group            env                          seeds  steps     est/run   source of estimate  done\n";
  struct Line {
    std::string group, env;
    int seeds = 0, done = 0;
    int64_t steps = 0;
    double est = 0;
    bool measured = false, imported = false;
  };
  std::vector<Line> lines;
  double total = 0, todo = 0, total_on_eigen = 0;
  const auto unique = plan.unique_runs();
  for (const PlannedRun* r : unique) {
    auto it = std::find_if(lines.begin(), lines.end(), [&](const Line& l) { return l.group == r->group && l.env == r->env; });
    if (it == lines.end()) {
      const double est = r->is_imported() ? 0.0 : cost.estimate_seconds(r->spec);
      lines.push_back({r->group, r->env, 0, 0, r->spec.steps, est, !r->is_imported() && cost.measured(r->spec), r->is_imported()});
      it = lines.end() - 1;
    }
    ++it->seeds;
    const double s = r->is_imported() ? 0.0 : cost.estimate_seconds(r->spec);
    total += s;
    if (!r->is_imported()) total_on_eigen += cost.eigen_estimate_seconds(r->spec);
    if (fs::exists(r->dir / "final.json")) ++it->done;
    else todo += s;
  }
  for (const auto& l : lines) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "  %-16s %-28s %5d  %-9lld %-9s %-19s %d/%d\n", l.group.c_str(), l.env.c_str(), l.seeds,
                  static_cast<long long>(l.steps), l.imported ? "-" : format_duration(l.est).c_str(),
                  l.imported ? "published (read)" : l.measured ? "measured here" : "table (cost_model)", l.done, l.seeds);
    out << buf;
  }
  // Groups whose specs equal another group's (same algorithm and settings) reuse its runs.
  std::map<std::string, std::string> owner_of_hash;
  for (const PlannedRun* r : unique) owner_of_hash[r->hash] = r->group;
  std::set<std::pair<std::string, std::string>> shared;
  for (const auto& r : plan.runs)
    if (owner_of_hash[r.hash] != r.group) shared.insert({r.group, owner_of_hash[r.hash]});
  for (const auto& [g, owner] : shared) out << "  shared: group " << g << " reuses the runs of " << owner << " (same spec)\n";
  for (const auto& g : plan.skipped_groups)
    out << "  skipped: group " << g << " (algorithm " << ref.group(g).algo << " not implemented yet)\n";
  out << "  " << unique.size() << " runs, about " << format_duration(total) << " of single-core compute; "
      << format_duration(todo) << " still to run, about " << format_duration(todo / std::max(1, jobs)) << " with "
      << jobs << " jobs\n";
  if (total_on_eigen > 0)
    out << "  on Eigen's product as the layers' kernel (before nn/gemm.hpp; the table's speed-ups, cost_model.cpp): about "
        << format_duration(total_on_eigen) << "; ours is " << percent_less(total, total_on_eigen) << " less\n";
  return out.str();
}

namespace {

// A sequential budget's cost beyond the stages planned so far: the worst case runs every later
// stage for every (group, env) pair still open; the expected case runs each open pair up to the
// stage its rows are expected to need (claims.json's expected_last_stage; SCHEMA.md).
std::string sequential_cost_lines(const Reference& ref, const std::string& budget, const Evaluation& ev,
                                  const CostModel& cost, int jobs) {
  const Budget& b = ref.budget(budget);
  if (!b.sequential || !ev.claims.sequential) return "";
  const SequentialRecord& q = *ev.claims.sequential;
  const SequentialDesign& d = *b.sequential;
  std::ostringstream out;
  out << "  sequential: stages of " << d.n << " seeds per group, at most " << d.K << " (" << d.spending
      << " spending, AdaStop over " << q.comparisons << " comparisons at alpha " << q.alpha_comparisons
      << "; the other " << q.other_rows << " rows at alpha " << q.alpha_other_rows << ")\n";
  out << "  sequential: " << q.interims_run << " interims run" << (q.done ? ", every comparison decided" : "") << "\n";
  if (q.done) return out.str();
  // Cost of one run of each open pair (its stage-0 spec stands for every stage); pairs whose specs
  // are equal (groups sharing runs) are counted once.
  std::map<std::pair<std::string, std::string>, const PlannedRun*> stage0;
  int planned = 1;
  for (const auto& r : ev.plan.runs) {
    if (r.stage == 0) stage0[{r.group, r.env}] = &r;
    planned = std::max(planned, r.stage + 1);
  }
  std::map<std::pair<std::string, std::string>, int> expected;
  for (const auto& e : q.expected_last_stage) expected[{e.group, e.env}] = e.stage;
  const bool has_data = q.interims_run > 0;
  std::map<std::string, int> last_stage_of_spec;  // stage-0 hash -> the last stage it is expected to run
  std::map<std::string, double> cost_of_spec;
  std::set<std::string> open_specs;
  for (const auto& key : q.open_pairs) {
    const auto it = stage0.find(key);
    if (it == stage0.end()) continue;
    const std::string& h = it->second->hash;
    open_specs.insert(h);
    cost_of_spec[h] = cost.estimate_seconds(it->second->spec);
    const int last = has_data && expected.count(key) ? expected[key] : d.K;
    last_stage_of_spec[h] = std::max(last_stage_of_spec[h], last);
  }
  double worst = 0, likely = 0;
  int worst_runs = 0, likely_runs = 0;
  for (const auto& h : open_specs) {
    const int worst_left = std::max(0, d.K - planned), likely_left = std::max(0, last_stage_of_spec[h] - planned);
    worst += cost_of_spec[h] * d.n * worst_left;
    worst_runs += d.n * worst_left;
    likely += cost_of_spec[h] * d.n * likely_left;
    likely_runs += d.n * likely_left;
  }
  out << "  sequential: the stages after the " << planned << " planned cost at most " << worst_runs << " runs, about " << format_duration(worst)
      << " single-core (" << format_duration(worst / std::max(1, jobs)) << " with " << jobs << " jobs); expected "
      << likely_runs << " runs, about " << format_duration(likely)
      << (has_data ? " (each open pair up to the stage its rows' observed effects need for the target power)"
                   : " (no interim yet: the expected case is the worst case)")
      << "\n";
  return out.str();
}

}  // namespace

int replicate(const EnginePaths& paths, const ReplicateOptions& opt, Executor* executor, const CheckRunner& checks,
              std::ostream& out) {
  const Reference ref = load_paper(paths, opt.paper);
  const Budget& budget = ref.budget(opt.budget);
  const RegistryView registry = live_registry();
  const CostModel cost = CostModel::from_runs(paths.runs / ref.id);
  // A sequential budget resumes at the stages its runs on disk reach (the analytic checks wait
  // for the final analysis: the stages need only the comparisons).
  Evaluation known;
  if (budget.sequential) known = evaluate_existing_stages(ref, opt.budget, paths.runs, registry, CheckRunner{});
  else known.plan = expand_grid(ref, opt.budget, paths.runs, registry);
  LaterStages later;
  if (budget.sequential)
    for (const auto& r : known.plan.runs)
      if (r.stage > 0) {
        if (later.size() < static_cast<size_t>(r.stage)) later.resize(static_cast<size_t>(r.stage));
        later[static_cast<size_t>(r.stage - 1)].insert({r.group, r.env});
      }
  {
    std::vector<RunJob> all = jobs_for(known.plan, cost), todo;
    for (auto& j : all)
      if (!fs::exists(j.dir / "final.json")) todo.push_back(j);
    const int parallel = executor ? executor->parallel_slots(todo.size()) : opt.jobs;
    out << describe_plan(ref, known.plan, cost, parallel) << sequential_cost_lines(ref, opt.budget, known, cost, parallel)
        << std::flush;
    if (opt.dry_run) return 0;
  }
  if (!executor) fail("replicate: no executor");

  std::map<std::string, int> counts;
  json stages = json::array();
  size_t executed = 0, total_runs = 0;
  int not_complete = 0, unfinished = 0;
  const auto t0 = std::chrono::steady_clock::now();
  int parallel = opt.jobs;
  for (;;) {
    const GridPlan plan = expand_grid(ref, opt.budget, paths.runs, registry, later);
    write_missing_imported_runs(plan);
    std::vector<RunJob> all = jobs_for(plan, cost), todo;
    for (auto& j : all)
      if (!fs::exists(j.dir / "final.json")) todo.push_back(j);
    total_runs = all.size();
    parallel = executor->parallel_slots(todo.size());
    const std::string stage = budget.sequential ? cat(" (stage ", later.size() + 1, " of ", budget.sequential->K, ")") : "";
    out << "[replicate] " << all.size() - todo.size() << " of " << all.size() << " runs already complete" << stage
        << "; running " << todo.size() << " with the " << executor->name() << " executor (" << parallel << " at a time)\n"
        << std::flush;
    std::vector<JobOutcome> outcomes;
    if (!todo.empty()) {
      ConsoleProgress progress(todo, parallel, all.size() - todo.size(), out);
      outcomes = executor->run_all(todo, progress);
    }
    // A batch system took the runs to run later (--detach): analysis waits for a rerun.
    const size_t submitted = static_cast<size_t>(
        std::count_if(outcomes.begin(), outcomes.end(), [](const JobOutcome& o) { return o.status == "submitted"; }));
    if (submitted > 0) {
      out << "[replicate] " << submitted << " runs submitted" << stage
          << "; no analysis until they are done (rerun this command)\n";
      return 0;
    }
    const size_t interrupted = static_cast<size_t>(
        std::count_if(outcomes.begin(), outcomes.end(), [](const JobOutcome& o) { return o.status == "interrupted"; }));
    if (interrupted > 0) {
      out << "[replicate] stopped on request: " << interrupted
          << " runs checkpointed or not started; no analysis (rerun this command to resume them)\n";
      return kInterruptedExit;
    }
    std::map<std::string, int> stage_counts;
    for (const auto& o : outcomes) {
      ++counts[o.status];
      ++stage_counts[o.status];
      not_complete += o.status != "complete";
      // No final.json: a rerun tries these again (a crash, a write failure, a task the batch system
      // would not start, a run another process holds).
      unfinished += o.status == "crashed" || o.status == "io-error" || o.status == "unrunnable" || o.status == "busy";
    }
    executed += todo.size();
    stages.push_back({{"stage", later.size() + 1}, {"runs", all.size()}, {"runs_executed", todo.size()}, {"outcomes", stage_counts}});
    if (!budget.sequential) break;
    const Evaluation ev = evaluate_plan(ref, opt.budget, paths.runs, registry, CheckRunner{}, later);
    const auto next = next_stage_pairs(ev.claims, later.size() + 1);
    const SequentialRecord& q = *ev.claims.sequential;
    out << "[replicate] interim " << q.interims_run << " of " << budget.sequential->K << ": " << ev.claims.rows_decided
        << " of " << ev.claims.rows_tested << " tested rows decided";
    if (!next) {
      out << (q.done ? "; every comparison decided" : "; " + q.waiting) << "\n";
      break;
    }
    out << "; " << next->size() << " (group, env) pairs run stage " << later.size() + 2 << "\n" << std::flush;
    later.push_back(*next);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  const fs::path rdir = results_dir(paths, ref.id, opt.budget);
  fs::create_directories(rdir);
  json execution = {{"executor", executor->name()},
                    {"jobs", parallel},
                    {"host", host_name()},
                    {"wall_s", wall},
                    {"runs_total", total_runs},
                    {"runs_executed", executed},
                    {"outcomes", counts},
                    {"commit", build::git_commit()}};
  if (budget.sequential) execution["stages"] = stages;
  write_file_atomic(rdir / "execution.json", execution.dump(2) + "\n");
  out << "[replicate] executed " << executed << " runs in " << format_duration(wall);
  for (const auto& [k, v] : counts) out << "; " << v << " " << k;
  out << "\n";

  analyze(paths, ref, opt.budget, checks, out);
  if (opt.report) report(paths, ref, opt.budget, opt.figures, out);
  if (not_complete) out << "[replicate] " << not_complete << " runs did not complete (see the report's Runs section)\n";
  if (unfinished) {
    out << "[replicate] " << unfinished << " runs have no final.json; rerun this command to retry them\n";
    return 1;
  }
  return 0;
}

ClaimsDocument analyze(const EnginePaths& paths, const std::string& paper, const std::string& budget, const CheckRunner& checks,
             std::ostream& out) {
  return analyze(paths, load_paper(paths, paper), budget, checks, out);
}

ClaimsDocument analyze(const EnginePaths& paths, const Reference& ref, const std::string& budget, const CheckRunner& checks,
             std::ostream& out) {
  const std::string& paper = ref.id;
  const Evaluation ev = evaluate_existing_stages(ref, budget, paths.runs, live_registry(), checks);
  const RunIndex& index = ev.index;
  const ClaimsDocument& claims = ev.claims;

  // Per-seed curves for the figures, so the results folder is all the plotting script needs.
  json curves = json::array();
  for (const auto& r : index.runs) {
    if (!fs::exists(r.dir / "curve.csv")) continue;
    try {
      const Curve c = read_curve(r.dir / "curve.csv");
      json cols = json::object();
      for (size_t i = 0; i < c.names.size(); ++i) {
        json col = json::array();
        for (double v : c.columns[i]) col.push_back(std::isfinite(v) ? json(v) : json(nullptr));
        cols[c.names[i]] = col;
      }
      curves.push_back({{"group", r.group},
                        {"label", ref.group(r.group).label},
                        {"algo", r.algo},
                        {"env", r.env},
                        {"seed", r.seed},
                        {"status", r.status},
                        {"columns", cols}});
    } catch (const std::exception& e) {
      out << "[analyze] skipping the curve of " << r.dir.string() << ": " << e.what() << "\n";
    }
  }
  const fs::path dir = results_dir(paths, paper, budget);
  fs::create_directories(dir);
  write_file_atomic(dir / "claims.json", to_json(claims).dump(2) + "\n");
  write_file_atomic(dir / "runs.json", index.to_json().dump(2) + "\n");
  write_file_atomic(dir / "curves.json", curves.dump() + "\n");
  out << "[analyze] " << paper << " at " << budget << ": empirical";
  // The counts by verdict text, in the text's order (as the file lists them).
  auto counts = [&](const std::map<Verdict, int>& by_verdict) {
    std::map<std::string, int> by_text;
    for (const auto& [v, n] : by_verdict) by_text[verdict_text(v)] = n;
    for (const auto& [k, n] : by_text) out << " " << n << " " << k << ";";
  };
  counts(claims.empirical);
  out << " checks";
  counts(claims.checks);
  out << " " << claims.rows_decided << " of " << claims.rows_tested << " tested rows decided -> "
      << (dir / "claims.json").string() << "\n";
  if (claims.sequential) {
    const SequentialRecord& q = *claims.sequential;
    out << "[analyze] sequential: " << q.interims_run << " of " << q.K << " interims run, "
        << (q.done ? "every comparison decided" : cat(q.open_pairs.size(), " (group, env) pairs still open"))
        << (q.waiting.empty() ? "" : "; " + q.waiting) << "\n";
  }
  return claims;
}

fs::path report(const EnginePaths& paths, const std::string& paper, const std::string& budget, bool figures,
                std::ostream& out) {
  return report(paths, load_paper(paths, paper), budget, figures, out);
}

fs::path report(const EnginePaths& paths, const Reference& ref, const std::string& budget, bool figures,
                std::ostream& out) {
  const std::string& paper = ref.id;
  const fs::path dir = results_dir(paths, paper, budget);
  if (!fs::exists(dir / "claims.json"))
    fail("no results for ", paper, " at budget ", budget, " (", (dir / "claims.json").string(),
         "); run `rlrepro analyze --paper ", paper, " --budget ", budget, "` first");
  ReportInputs in;
  in.claims = load_claims_document(dir / "claims.json");
  in.runs = read_json_or_null(dir / "runs.json");
  in.execution = read_json_or_null(dir / "execution.json");
  // Re-analysed from a run archive (run_archive.hpp): the replicate's record travels with the runs.
  if (in.execution.is_null()) in.execution = read_json_or_null(paths.runs / paper / "execution.json");
  // The baselines target's verdicts at this budget (else at short, its decisive budget), for the
  // report's "Baseline fidelity" section. A smoke report reads smoke only: it decides nothing, and its
  // page says every number on it was measured at smoke.
  if (paper != "baselines") {
    const bool fall_back = budget != "short" && budget != "smoke";
    in.fidelity_source = cat("no results of the baselines target at budget ", budget, fall_back ? " or short" : "",
                             " (results/baselines/<budget>/claims.json)");
    std::vector<std::string> budgets = {budget};
    if (fall_back) budgets.push_back("short");
    for (const std::string& b : budgets) {
      const fs::path f = results_dir(paths, "baselines", b) / "claims.json";
      if (fs::exists(f)) {
        try {
          in.fidelity = load_claims_document(f);
          in.fidelity_source = cat("results/baselines/", b, "/claims.json");
        } catch (const Error& e) {
          // Another paper's results must not stop this report: its section says what it could not read.
          in.fidelity_source = cat("results/baselines/", b, "/claims.json could not be read (", e.what(), ")");
        }
        break;
      }
    }
  }
  const fs::path md = report_file(paths, paper, budget);
  const fs::path fig_dir = md.parent_path() / "figures" / paper;
  fs::create_directories(md.parent_path());

  if (figures) {
    const fs::path script = paths.source / "reports" / "scripts" / "plot_results.py";
    const fs::path python = "/usr/bin/python3";
    if (!fs::exists(python) || !fs::exists(script)) {
      in.figures_note = cat("Figures not drawn: ", fs::exists(python) ? script.string() : python.string(), " is missing.");
    } else {
      fs::create_directories(fig_dir);
      for (const auto& e : fs::directory_iterator(fig_dir))
        if (e.path().extension() == ".png") fs::remove(e.path());
      // The multi-goal worlds' reward maps (SPAC Fig. 1a/c), drawn beside the curves, and a
      // snapshot of each MuJoCo task (report_pictures.hpp).
      for (const auto& env : budget_envs_of_family(ref, budget, "multigoal"))
        write_reward_map(env, dir / ("reward_map_" + env + ".csv"), out);
      for (const auto& env : budget_envs_of_family(ref, budget, "mujoco")) {
        const std::string file = "snapshot_" + env + ".png";
        if (write_start_snapshot(env, fig_dir / file, out))
          in.figures.push_back({(fs::path("figures") / paper / file).string(),
                                cat(env, " at its nominal start state (MuJoCo, OSMesa renderer)")});
      }
      const int rc = run_program({python.string(), script.string(), "--results", dir.string(), "--out", fig_dir.string()},
                                 dir / "plot.log");
      if (rc != 0) {
        std::string log;
        try {
          log = read_file(dir / "plot.log");
        } catch (const Error&) {
        }
        if (log.size() > 600) log = log.substr(log.size() - 600);
        in.figures_note = cat("Figures not drawn: the plotting script failed (exit ", rc, "): ", log);
        out << "[report] " << in.figures_note << "\n";
      } else if (fs::exists(fig_dir / "figures.json")) {
        for (const auto& f : json::parse(read_file(fig_dir / "figures.json")))
          in.figures.push_back({(fs::path("figures") / paper / f.at("file").get<std::string>()).string(),
                                f.value("caption", "")});
      }
    }
  } else {
    in.figures_note = "Figures not drawn (--no-figures).";
  }
  for (const auto& b : ref.budgets) in.budget_costs.emplace_back(b.name, budget_cost_line(ref, b.name, paths));
  write_file_atomic(md, render_report(ref, in));
  out << "[report] " << md.string() << "\n";

  // The index of every paper's verdicts found in results/.
  std::vector<IndexEntry> entries;
  std::error_code ec;
  for (const auto& pdir : fs::directory_iterator(paths.results, ec)) {
    if (!pdir.is_directory()) continue;
    for (const auto& bdir : fs::directory_iterator(pdir.path(), ec)) {
      if (!fs::exists(bdir.path() / "claims.json")) continue;
      try {
        IndexEntry e;
        e.claims = load_claims_document(bdir.path() / "claims.json");
        e.report_link = fs::relative(report_file(paths, pdir.path().filename().string(), bdir.path().filename().string()),
                                     paths.reports)
                            .string();
        entries.push_back(std::move(e));
      } catch (const std::exception& e) {
        // A results file this build cannot read (another version's) stays out of the index, said aloud.
        out << "[report] index: leaving out " << e.what() << "\n";
        continue;
      }
    }
  }
  std::sort(entries.begin(), entries.end(), [](const IndexEntry& a, const IndexEntry& b) {
    return std::make_pair(a.claims.paper, a.claims.budget) < std::make_pair(b.claims.paper, b.claims.budget);
  });
  write_file_atomic(paths.reports / "README.md", render_index(entries));
  return md;
}

}  // namespace rlrepro::replicate
