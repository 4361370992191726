#include "execute/slurm_executor.hpp"

#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "execute/slurm_status.hpp"

namespace rlrepro::replicate {

namespace fs = std::filesystem;

SlurmExecutor::SlurmExecutor(fs::path program, fs::path submission_dir, SlurmOptions options, std::ostream& out,
                             SlurmClient client)
    : program_(std::move(program)),
      log_(std::move(submission_dir)),
      options_(std::move(options)),
      out_(out),
      client_(std::move(client)) {
  if (options_.sbatch.cpus_per_task < 1) fail("--cpus-per-task must be at least 1, got ", options_.sbatch.cpus_per_task);
  if (options_.sbatch.max_parallel < 0) fail("--max-parallel must be 0 (no limit) or more, got ", options_.sbatch.max_parallel);
  if (!fs::exists(program_)) fail("executor: program ", program_.string(), " does not exist");
}

int SlurmExecutor::parallel_slots(size_t pending) const {
  const int all = static_cast<int>(std::max<size_t>(1, pending));
  return options_.sbatch.max_parallel > 0 ? std::min(options_.sbatch.max_parallel, all) : all;
}

namespace {

// Creates `dir` and writes (then removes) a file in it; the reason when that fails.
std::string write_problem(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return ec.message();
  const fs::path probe = dir / ".slurm-write-probe";
  {
    std::ofstream f(probe);
    if (!(f << "probe\n")) return "cannot create a file there";
  }
  fs::remove(probe, ec);
  return "";
}

std::string first_line(const fs::path& file) {
  try {
    const std::string s = read_file(file);
    const std::string line = s.substr(0, s.find('\n'));
    return line;
  } catch (const Error&) {
    return "";
  }
}

struct Tracked {
  Tracked(size_t j, std::string id, SubmittedTask t) : job(j), array_id(std::move(id)), task(std::move(t)) {}
  size_t job;
  std::string array_id;
  SubmittedTask task;
  bool started = false, finished = false;
  std::chrono::steady_clock::time_point start{};
};

}  // namespace

void SlurmExecutor::preflight(const std::vector<RunJob>& jobs) const {
  client_.require("sbatch");
  client_.require("scontrol");
  const std::string& p = options_.sbatch.partition;
  if (!p.empty()) {
    const ToolResult r = client_.run("scontrol", {"show", "partition", "-o", p});
    if (r.exit_code != 0) {
      std::string names;
      if (client_.find("sinfo")) {
        const ToolResult s = client_.run("sinfo", {"-h", "-o", "%R"});
        for (char c : s.out) names += c == '\n' ? ' ' : c;
        while (!names.empty() && names.back() == ' ') names.pop_back();
      }
      fail("--partition ", p, " does not exist on this cluster (partitions: ", names.empty() ? "none listed" : names,
           "; scontrol: ", r.err.empty() ? r.out : r.err.substr(0, r.err.find('\n')), ")");
    }
  }
  for (const fs::path& dir : std::set<fs::path>{log_.dir()}) {
    if (const std::string why = write_problem(dir); !why.empty())
      fail("the submission folder ", dir.string(), " is not writable: ", why);
  }
  for (const auto& j : jobs)
    if (const std::string why = write_problem(j.dir); !why.empty())
      fail("run directory ", j.dir.string(), " is not writable: ", why);
}

std::vector<JobOutcome> SlurmExecutor::run_all(const std::vector<RunJob>& jobs, ExecutionObserver& observer) {
  using clock = std::chrono::steady_clock;
  std::vector<JobOutcome> outcomes(jobs.size());
  if (jobs.empty()) return outcomes;
  preflight(jobs);

  // Runs that an earlier submission still has queued or running are followed, not resubmitted.
  std::vector<Tracked> tracked;
  std::set<size_t> attached;
  {
    std::map<fs::path, size_t> by_dir;
    for (size_t i = 0; i < jobs.size(); ++i) by_dir[jobs[i].dir] = i;
    const auto earlier = log_.read();
    for (auto s = earlier.rbegin(); s != earlier.rend(); ++s) {
      bool relevant = false;
      for (const auto& t : s->tasks) relevant = relevant || (by_dir.count(t.dir) && !attached.count(by_dir[t.dir]));
      if (!relevant) continue;
      const ArrayQuery q = query_array(client_, s->job_id);
      for (const auto& t : s->tasks) {
        const auto d = by_dir.find(t.dir);
        const auto st = q.tasks.find(t.index);
        if (d == by_dir.end() || attached.count(d->second) || st == q.tasks.end() || st->second.phase == TaskPhase::ended)
          continue;
        if (st->second.phase == TaskPhase::stuck) {  // it would never run: resubmit instead of waiting
          client_.run("scancel", {s->job_id + "_" + std::to_string(t.index)});
          out_ << "[slurm] cancelled " << s->job_id << "_" << t.index << " of an earlier submission (" << st->second.state
               << ", " << st->second.reason << "); submitting its run again\n";
          continue;
        }
        attached.insert(d->second);
        tracked.emplace_back(d->second, s->job_id, t);
      }
    }
  }
  if (!attached.empty())
    out_ << "[slurm] " << attached.size() << " runs are already queued or running from an earlier submission; "
         << "waiting for those instead of submitting them again\n";

  std::vector<size_t> to_submit;
  for (size_t i = 0; i < jobs.size(); ++i)
    if (!attached.count(i)) to_submit.push_back(i);
  if (!to_submit.empty()) {
    std::vector<ArrayTask> tasks;
    for (size_t i : to_submit) {
      write_spec_file(jobs[i]);
      std::vector<std::string> argv = {program_.string()};
      for (auto& a : train_arguments(jobs[i])) argv.push_back(std::move(a));
      argv.push_back("--stop-on-usr1");  // the time-limit warning of sbatch --signal (SbatchOptions)
      tasks.push_back({jobs[i].dir, std::move(argv)});
    }
    fs::create_directories(log_.dir());
    const std::string stamp = utc_now_iso();
    const fs::path script = log_.dir() / ("array-" + stamp + "-" + std::to_string(::getpid()) + ".sh");
    write_file_atomic(script, array_script(tasks));
    fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
    const fs::path output = log_.dir() / "slurm-%A_%a.out";
    const auto args = sbatch_arguments(options_.sbatch, tasks.size(), output, script);
    const ToolResult r = client_.run("sbatch", args);
    if (r.exit_code != 0) {
      std::string why = r.err.empty() ? r.out : r.err;
      while (!why.empty() && why.back() == '\n') why.pop_back();
      fail("sbatch refused the job array (exit ", r.exit_code, "): ", why);
    }
    Submission sub;
    sub.job_id = parse_sbatch_job_id(r.out);
    sub.submitted_at = stamp;
    sub.script = script;
    sub.sbatch_args = args;
    for (size_t k = 0; k < to_submit.size(); ++k) {
      const RunJob& j = jobs[to_submit[k]];
      SubmittedTask t{static_cast<int>(k), j.label, j.dir, j.dir / "train.log",
                      log_.dir() / ("slurm-" + sub.job_id + "_" + std::to_string(k) + ".out")};
      sub.tasks.push_back(t);
      tracked.emplace_back(to_submit[k], sub.job_id, t);
    }
    log_.append(sub);
    out_ << "[slurm] submitted job " << sub.job_id << ": " << tasks.size() << " tasks (" << args[1] << "); script "
         << script.string() << "; record " << log_.file().string() << "\n"
         << std::flush;
  }

  if (options_.detach) {
    for (const auto& t : tracked)
      outcomes[t.job] = {"submitted", cat("Slurm job ", t.array_id, "_", t.task.index), 0.0};
    out_ << "[slurm] detached: follow with `rlrepro replicate ... --status`; rerun the same command when the "
            "tasks are done to analyze and report (it submits only runs without final.json)\n";
    return outcomes;
  }
  out_ << "[slurm] waiting for the tasks (they keep running if this process stops)\n" << std::flush;

  auto last_summary = clock::now() - std::chrono::hours(1);
  std::string last_counts;
  size_t open = tracked.size();
  while (open > 0) {
    std::map<std::string, ArrayQuery> queries;
    for (const auto& t : tracked)
      if (!t.finished && !queries.count(t.array_id)) queries[t.array_id] = query_array(client_, t.array_id);
    int pending = 0, running = 0, done = 0, failed = 0, stopped = 0;
    // A task stopped on request wrote its checkpoint: a rerun resumes it, so it is no failure.
    const auto tally = [&](const std::string& status) {
      (status == "complete" ? done : status == "interrupted" ? stopped : failed)++;
    };
    for (auto& t : tracked) {
      if (t.finished) {
        tally(outcomes[t.job].status);
        continue;
      }
      const ArrayQuery& q = queries[t.array_id];
      const auto it = q.tasks.find(t.task.index);
      const bool listed = it != q.tasks.end();
      const TaskPhase phase = listed ? it->second.phase : TaskPhase::ended;
      // A task that is not listed while its job is: not visible yet (just submitted); wait, unless
      // its run already finished.
      if (!listed && q.known && !fs::exists(t.task.dir / "final.json")) {
        ++pending;
        continue;
      }
      if (phase == TaskPhase::pending) {
        ++pending;
        continue;
      }
      if (phase == TaskPhase::stuck) {
        // Queued but never to start by itself (a launch failure held it, say): cancel it so the
        // others can finish and a rerun submits it again, and say why.
        const std::string task_id = cat(t.array_id, "_", t.task.index);
        client_.run("scancel", {task_id});
        JobOutcome o{"unrunnable",
                     cat("Slurm will not start task ", task_id, ": ", it->second.state, " (", it->second.reason,
                         "); cancelled it, rerun the command to submit it again [log ", t.task.train_log.string(),
                         "; job script output ", t.task.slurm_log.string(), "; the node's slurmd log says why]"),
                     0.0};
        if (!t.started) observer.started(t.job);
        outcomes[t.job] = o;
        t.finished = true;
        --open;
        observer.finished(t.job, o);
        ++failed;
        continue;
      }
      if (!t.started) {
        t.started = true;
        t.start = clock::now();
        observer.started(t.job);
      }
      if (phase == TaskPhase::running) {
        ++running;
        continue;
      }
      // Ended (or purged by the controller): the run folder says how it went.
      const double measured = std::chrono::duration<double>(clock::now() - t.start).count();
      const double wall = listed && it->second.run_time_s > 0 ? it->second.run_time_s : measured;
      const int code = listed ? it->second.exit_code : 0;
      const int sig = listed ? it->second.signal : 0;
      if (code == kNotWritableExit) {
        client_.run("scancel", {t.array_id});
        const std::string said = first_line(t.task.slurm_log);
        fail("run directory ", t.task.dir.string(), " is not writable from the Slurm job (task ", t.array_id, "_",
             t.task.index, listed && !it->second.node.empty() ? " on " + it->second.node : std::string(),
             "); cancelled job ", t.array_id, said.empty() ? std::string() : "; the job said: " + said);
      }
      JobOutcome o;
      if (code == kBusyExit) {
        o = {"busy", cat("another process is training this spec in ", t.task.dir.string()), wall};
      } else {
        const int wait_status = sig != 0 ? sig : (code & 0xff) << 8;
        try {
          o = collect_outcome(jobs[t.job], wait_status, wall);
        } catch (const std::exception& e) {
          o = {"crashed", cat("could not read the run folder: ", e.what()), wall};
        }
        if (o.status != "complete") {
          o.message += cat(" [Slurm task ", t.array_id, "_", t.task.index, ": ",
                           listed ? it->second.state : std::string("no longer listed"), ", exit code ", code, ":", sig,
                           "; log ", t.task.train_log.string(), "; job script output ", t.task.slurm_log.string(), "]");
        }
      }
      outcomes[t.job] = o;
      t.finished = true;
      --open;
      observer.finished(t.job, o);
      tally(o.status);
    }
    std::string counts = cat(pending, " pending, ", running, " running, ", done, " done, ", failed, " failed");
    if (stopped) counts += cat(", ", stopped, " stopped with a checkpoint");
    const bool due = std::chrono::duration<double>(clock::now() - last_summary).count() >= options_.status_interval_s;
    if ((counts != last_counts && due) || open == 0) {
      std::set<std::string> ids;
      for (const auto& t : tracked) ids.insert(t.array_id);
      out_ << "[slurm] job " << join(std::vector<std::string>(ids.begin(), ids.end())) << ": " << counts << "\n"
           << std::flush;
      last_counts = counts;
      last_summary = clock::now();
    }
    if (open == 0) break;
    observer.heartbeat();
    std::this_thread::sleep_for(std::chrono::duration<double>(options_.poll_interval_s));
  }
  return outcomes;
}

}  // namespace rlrepro::replicate
