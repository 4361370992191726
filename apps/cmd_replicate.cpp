// rlrepro replicate / analyze / report: a paper's experiments, their analysis against its claims,
// and the report (see impl/replicate/engine.hpp for the data flow, reference/SCHEMA.md for the
// reference files).
#include <unistd.h>

#include <iostream>
#include <thread>

#include "checks/check.hpp"
#include "command_registry.hpp"
#include "core/error.hpp"
#include "core/stop_signal.hpp"
#include "replicate/engine.hpp"
#include "execute/local_executor.hpp"
#include "replicate/reanalysis.hpp"
#include "replicate/run_archive.hpp"
#include "replicate/run_grid.hpp"
#include "replicate/run_listing.hpp"
#include "execute/slurm_executor.hpp"
#include "execute/slurm_status.hpp"

namespace {

namespace fs = std::filesystem;
namespace rp = rlrepro::replicate;

struct PathArgs {
  std::string runs, results, reports;
  rp::EnginePaths resolve() const {
    rp::EnginePaths p = rp::default_paths(rp::locate_source_dir());
    if (!runs.empty()) p.runs = fs::absolute(runs);
    if (!results.empty()) p.results = fs::absolute(results);
    if (!reports.empty()) p.reports = fs::absolute(reports);
    return p;
  }
};

void add_path_options(CLI::App* cmd, PathArgs& a) {
  cmd->add_option("--runs-dir", a.runs, "Runs folder (default: <source>/runs)");
  cmd->add_option("--results-dir", a.results, "Results folder (default: <source>/results)");
  cmd->add_option("--reports-dir", a.reports, "Reports folder (default: <source>/reports)");
}

// Analytic checks run in-process; a name that is not registered is "not available".
rp::CheckRunner check_runner() {
  return [](const std::string& name) -> std::optional<nlohmann::json> {
    for (const auto& c : rlrepro::checks::all_checks())
      if (c.name == name) return rlrepro::checks::to_json(c.run());
    return std::nullopt;
  };
}

fs::path self_executable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) rlrepro::fail("cannot read /proc/self/exe: ", ec.message());
  return p;
}

int default_jobs() { return std::max(1u, std::thread::hardware_concurrency()); }

rlrepro::cli::CommandRegistrar reg_replicate("", 40, [](CLI::App& app) {
  struct Args {
    rp::ReplicateOptions opt;
    PathArgs paths;
    bool list = false, list_hashes = false, no_report = false, no_figures = false, status = false, all = false;
    std::string executor = "local";
    rp::SlurmOptions slurm;
  };
  auto a = std::make_shared<Args>();
  a->opt.jobs = default_jobs();
  auto* cmd = app.add_subcommand("replicate", "Run a paper's experiments at a budget, then analyze and report");
  cmd->add_option("--paper", a->opt.paper, "Paper id (reference/<id>.toml)");
  cmd->add_option("--budget", a->opt.budget, "smoke | short | full (the file's [budget.*])")->default_val("short");
  cmd->add_option("--jobs", a->opt.jobs, "Runs side by side (default: cores)")->check(CLI::PositiveNumber);
  cmd->add_option("--executor", a->executor, "local (a process pool on this machine) | slurm (one job array)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->default_val("local");
  cmd->add_flag("--dry-run", a->opt.dry_run, "Print the grid and its estimated cost, run nothing");
  cmd->add_flag("--list", a->list, "List the papers and their budgets");
  cmd->add_flag("--all", a->all,
                "Every paper (reference/*.toml) at --budget, one after another, with the local executor "
                "(`make replicate` without PAPER: every paper at smoke, in minutes)");
  cmd->add_flag("--list-hashes", a->list_hashes,
                "Print the budget's expanded grid, one line per run (group, algo, env, seed, steps, hash, "
                "final.json present), and run nothing");
  cmd->add_flag("--no-report", a->no_report, "Stop after the analysis");
  cmd->add_flag("--no-figures", a->no_figures, "Write the report without running the plotting script");
  add_path_options(cmd, a->paths);
  // Slurm: every option below needs --executor slurm (except --status, which reads the record).
  std::vector<CLI::Option*> slurm_only = {
      cmd->add_option("--partition", a->slurm.sbatch.partition, "Slurm partition (default: the cluster's default)"),
      cmd->add_option("--time", a->slurm.sbatch.time, "Time limit per run, as sbatch --time (e.g. 2:00:00)"),
      cmd->add_option("--checkpoint-lead", a->slurm.sbatch.checkpoint_lead_s,
                      "With --time: seconds before the limit at which each run checkpoints and requeues (0: off)")
          ->check(CLI::NonNegativeNumber)
          ->default_val(180),
      cmd->add_option("--cpus-per-task", a->slurm.sbatch.cpus_per_task, "CPUs per run (sbatch --cpus-per-task)")
          ->check(CLI::PositiveNumber),
      cmd->add_option("--mem", a->slurm.sbatch.mem, "Memory per run, as sbatch --mem (e.g. 2G)"),
      cmd->add_option("--max-parallel", a->slurm.sbatch.max_parallel,
                      "Tasks of the array running at once (sbatch --array=0-N%K; 0: no limit)")
          ->check(CLI::NonNegativeNumber),
      cmd->add_option("--sbatch-arg", a->slurm.sbatch.extra, "Extra sbatch argument, passed as it is; repeatable; write it with = (--sbatch-arg=--qos=low)")
          ->allow_extra_args(false),
      cmd->add_flag("--detach", a->slurm.detach, "Return after submitting; follow with --status, rerun to analyze"),
      cmd->add_option("--poll-interval", a->slurm.poll_interval_s, "Seconds between scontrol queries while waiting")
          ->check(CLI::PositiveNumber),
  };
  cmd->add_flag("--status", a->status, "Report the state of this paper's and budget's last Slurm submission");
  cmd->callback([a, slurm_only] {
    const rp::EnginePaths paths = a->paths.resolve();
    if (a->list) {
      for (const auto& id : rp::list_papers(paths.source)) {
        const auto ref = rp::load_paper(paths, id);
        std::vector<std::string> budgets;
        for (const auto& b : ref.budgets) budgets.push_back(b.name);
        std::cout << id << "\t" << ref.claims.size() << " claims\tbudgets: " << rlrepro::join(budgets) << "\t"
                  << ref.title << "\n";
      }
      return;
    }
    if (a->all) {
      if (!a->opt.paper.empty() || a->executor != "local" || a->status || a->list_hashes)
        rlrepro::fail("--all runs every paper with the local executor; it takes no --paper, --executor slurm, --status or --list-hashes");
      const auto papers = rp::list_papers(paths.source);
      std::cout << "[replicate] every paper at budget " << a->opt.budget << ", " << a->opt.jobs << " runs at a time:\n";
      for (const auto& id : papers)
        std::cout << "  " << id << ": " << rp::budget_cost_line(rp::load_paper(paths, id), a->opt.budget, paths) << "\n";
      if (!papers.empty())
        std::cout << "  reports: " << rp::report_file(paths, papers.front(), a->opt.budget).parent_path().string()
                  << "/<paper>.md, index " << (paths.reports / "README.md").string() << "\n" << std::flush;
      a->opt.report = !a->no_report;
      a->opt.figures = !a->no_figures;
      rlrepro::catch_stop_signals({SIGTERM, SIGINT});
      int worst = 0;
      for (const auto& id : papers) {
        a->opt.paper = id;
        rp::LocalExecutor executor(self_executable(), a->opt.jobs);
        const int status = rp::replicate(paths, a->opt, a->opt.dry_run ? nullptr : &executor, check_runner(), std::cout);
        if (status == rlrepro::kInterruptedExit) throw CLI::RuntimeError(status);
        worst = std::max(worst, status);
      }
      if (worst != 0) throw CLI::RuntimeError(worst);
      return;
    }
    if (a->opt.paper.empty()) rlrepro::fail("replicate: --paper is required (papers: ", rlrepro::join(rp::list_papers(paths.source)), ")");
    if (a->list_hashes) {
      if (a->status || a->opt.dry_run) rlrepro::fail("--list-hashes runs nothing; it cannot be combined with --status or --dry-run");
      const auto ref = rp::load_paper(paths, a->opt.paper);
      std::cout << rp::list_run_hashes(rp::expand_grid(ref, a->opt.budget, paths.runs));
      return;
    }
    const fs::path submissions = rp::results_dir(paths, a->opt.paper, a->opt.budget) / "slurm";
    if (a->status) {
      rp::load_paper(paths, a->opt.paper);  // an unknown paper is named as such, not as "no submission"
      rp::print_status(rp::SubmissionLog(submissions), rp::SlurmClient(), std::cout);
      return;
    }
    if (a->executor != "slurm")
      for (const CLI::Option* o : slurm_only)
        if (o->count() > 0) rlrepro::fail(o->get_name(), " needs --executor slurm");
    a->opt.report = !a->no_report;
    a->opt.figures = !a->no_figures;
    std::unique_ptr<rp::Executor> executor;
    // A dry run prints the plan only: nothing is checked against a cluster or started.
    if (a->opt.dry_run) {
    } else if (a->executor == "slurm") {
      a->slurm.sbatch.job_name = "rlrepro-" + a->opt.paper + "-" + a->opt.budget;
      executor = std::make_unique<rp::SlurmExecutor>(self_executable(), submissions, a->slurm, std::cout);
    } else {
      executor = std::make_unique<rp::LocalExecutor>(self_executable(), a->opt.jobs);
    }
    // SIGTERM / Ctrl-C: the local pool asks its runs to checkpoint and waits for them (a Slurm
    // submission keeps running on the cluster whatever happens to this process).
    if (executor && a->executor == "local") rlrepro::catch_stop_signals({SIGTERM, SIGINT});
    const int status = rp::replicate(paths, a->opt, executor.get(), check_runner(), std::cout);
    if (status != 0) throw CLI::RuntimeError(status);
  });
});

rlrepro::cli::CommandRegistrar reg_analyze("", 41, [](CLI::App& app) {
  struct Args {
    std::string paper, budget;
    PathArgs paths;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("analyze", "Evaluate a paper's claims from its runs -> results/<paper>/<budget>/claims.json");
  cmd->add_option("--paper", a->paper, "Paper id")->required();
  cmd->add_option("--budget", a->budget, "Budget whose runs to analyze")->default_val("short");
  add_path_options(cmd, a->paths);
  cmd->callback([a] { rp::analyze(a->paths.resolve(), a->paper, a->budget, check_runner(), std::cout); });
});

rlrepro::cli::CommandRegistrar reg_report("", 42, [](CLI::App& app) {
  struct Args {
    std::string paper, budget;
    PathArgs paths;
    bool no_figures = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("report", "Write reports/<paper>.md (figures, claim table) and reports/README.md");
  cmd->add_option("--paper", a->paper, "Paper id")->required();
  cmd->add_option("--budget", a->budget, "Budget whose results to report")->default_val("short");
  cmd->add_flag("--no-figures", a->no_figures, "Do not run the plotting script");
  add_path_options(cmd, a->paths);
  cmd->callback([a] { rp::report(a->paths.resolve(), a->paper, a->budget, !a->no_figures, std::cout); });
});

rlrepro::cli::CommandRegistrar reg_archive("", 43, [](CLI::App& app) {
  struct Args {
    std::string paper, budget, out;
    PathArgs paths;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "archive", "Copy the compact records of a budget's runs (config, curve, final, timing) into a committable "
                 "run archive, from which analyze and report rebuild the report without training");
  cmd->add_option("--paper", a->paper, "Paper id")->required();
  cmd->add_option("--budget", a->budget, "Budget whose runs to archive")->default_val("short");
  cmd->add_option("--out", a->out, "Archive folder (default: <source>/reports/runs/<budget>)");
  add_path_options(cmd, a->paths);
  cmd->callback([a] {
    const rp::EnginePaths paths = a->paths.resolve();
    const rp::Reference ref = rp::load_paper(paths, a->paper);
    const rp::GridPlan plan = rp::plan_on_disk(paths, ref, a->budget);  // a sequential budget: every stage run
    const fs::path out = a->out.empty() ? paths.source / "reports" / "runs" / a->budget : fs::absolute(a->out);
    const auto s = rp::archive_runs(plan, ref.id, out, paths.results / ref.id / a->budget / "execution.json");
    std::cout << "[archive] " << ref.id << " at " << a->budget << ": " << s.runs << " runs, " << s.bytes
              << " bytes -> " << (out / ref.id).string();
    if (s.missing) std::cout << " (" << s.missing << " planned runs have no final.json and were left out)";
    std::cout << "\nre-analyse with: rlrepro analyze --paper " << ref.id << " --budget " << a->budget << " --runs-dir "
              << out.string() << " && rlrepro report --paper " << ref.id << " --budget " << a->budget
              << " --runs-dir " << out.string() << "\n";
  });
});

rlrepro::cli::CommandRegistrar reg_reanalyze("", 44, [](CLI::App& app) {
  struct Args {
    std::string archive, budget;
    PathArgs paths;
    bool no_figures = false;
  };
  auto a = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "reanalyze", "Rebuild every archived report (reports/runs/<budget>/<paper>/) and the index from the run "
                   "archives alone: analyze, then report, no training");
  cmd->add_option("--archive", a->archive, "Run archive (default: <source>/reports/runs)");
  cmd->add_option("--budget", a->budget, "Only this budget's folder of the archive (default: every budget)");
  cmd->add_flag("--no-figures", a->no_figures, "Do not run the plotting script");
  cmd->add_option("--results-dir", a->paths.results,
                  "An empty folder for the analyses (default: a fresh temporary folder, removed afterwards)");
  cmd->add_option("--reports-dir", a->paths.reports, "Reports folder (default: <source>/reports)");
  cmd->callback([a] {
    const bool scratch = a->paths.results.empty();
    if (scratch)
      a->paths.results = (fs::temp_directory_path() / ("rlrepro_reanalyze_" + std::to_string(::getpid()))).string();
    const rp::EnginePaths paths = a->paths.resolve();
    if (scratch) fs::remove_all(paths.results);
    rp::ReanalysisOptions o;
    o.archive = a->archive.empty() ? paths.source / "reports" / "runs" : fs::absolute(a->archive);
    if (!a->budget.empty()) o.budget = a->budget;
    o.figures = !a->no_figures;
    std::vector<std::pair<std::string, std::string>> done;
    try {
      done = rp::reanalyze_archives(paths, o, check_runner(), std::cout);
    } catch (...) {
      if (scratch) fs::remove_all(paths.results);
      throw;
    }
    if (scratch) fs::remove_all(paths.results);
    std::cout << "[reanalyze] " << done.size() << (done.size() == 1 ? " report" : " reports") << " rebuilt from "
              << o.archive.string() << "\n";
    for (const auto& md : rp::reports_without_archive(paths, done))
      std::cout << "[reanalyze] not rebuilt, and not in the index: " << md << " (no run archive)\n";
  });
});

}  // namespace
