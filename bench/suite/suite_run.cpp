#include "bench/suite/suite_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "bench/record/atomic_file.hpp"
#include "bench/record/provenance.hpp"
#include "bench/record/results_io.hpp"
#include "bench/run/child_run.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/json_input.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;


std::string clock_text(double s) {
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

// The identity every run of a suite carries, whether it finished or not.
RunRecord cell_record(const Suite& suite, const SuiteCell& c) {
  const Problem& p = suite.problems[c.problem];
  RunRecord r;
  r.problem = p.name;
  r.problem_sha256 = p.sha256;
  r.dof = p.robot.dof();
  r.task = task_name(p.task);
  r.method = c.spec.method;
  r.label = c.spec.label;
  r.options = c.options;
  r.repeat = c.repeat;
  r.cell = CellInfo{c.key, suite.name, c.index, c.series, c.time_limit_s};
  r.program_version = program_version();
  return r;
}

// Fills the identity fields of `r` from the cell (the measurements stay).
void set_identity(RunRecord& r, const RunRecord& id) {
  r.problem = id.problem;
  r.problem_sha256 = id.problem_sha256;
  r.dof = id.dof;
  r.task = id.task;
  r.method = id.method;
  r.label = id.label;
  r.options = id.options;
  r.repeat = id.repeat;
  r.cell = id.cell;
  r.program_version = id.program_version;
}

// A cell that produced no measurement (killed, crashed): its identity and status only.
RunRecord failed_run(const Suite& suite, const SuiteCell& c, Status status, const std::string& message) {
  RunRecord r = cell_record(suite, c);
  r.kind = RunKind::unknown;
  r.status = status;
  r.message = message;
  r.measured = false;
  r.provenance = provenance();
  return r;
}

// The cell's work, done in its child process (bench/run/child_run.hpp).
RunRecord run_cell(const Suite& suite, const SuiteCell& c) {
  RolloutOptions ro;
  ro.record_series = c.series;
  ro.time_limit_s = c.time_limit_s > 0 ? c.time_limit_s / c.repeat : 0.0;
  RunRecord run = execute_run(suite.problems[c.problem], c.spec, ro, c.repeat);
  set_identity(run, cell_record(suite, c));
  run.provenance = provenance();
  return run;
}

struct Running {
  pid_t pid = -1;
  const SuiteCell* cell = nullptr;
  std::string tmp;
  Clock::time_point start;
};

std::string cell_name(const Suite& suite, const SuiteCell& c) {
  return suite.problems[c.problem].name + " / " + c.spec.label;
}

// What a finished child left: its run, or a failed run saying why.
RunRecord collect(const Suite& suite, const Running& r, int wait_status) {
  ChildResult c = collect_child_run(r.tmp, wait_status);
  if (c.run) return std::move(*c.run);
  return failed_run(suite, *r.cell, c.status, c.message);
}

nlohmann::json suite_header(const Suite& suite, const SuiteRunOptions& o) {
  return {{"name", suite.name},
          {"file", fs::path(suite.file).filename().string()},
          {"sha256", suite.sha256},
          {"cells", suite.cells.size()},
          {"shard", std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count)}};
}

}  // namespace

SuitePlan plan_suite(const Suite& suite, const SuiteRunOptions& o) {
  SuitePlan plan;
  std::map<std::string, RunRecord> existing;  // key -> run, from the results file
  if (!o.out.empty() && fs::exists(o.out)) {
    ResultsDocument doc = read_results_file(o.out);  // every run validated, naming the file and field
    for (std::size_t i = 0; i < doc.runs.size(); ++i) {
      RunRecord& run = doc.runs[i];
      const std::string where = "/runs/" + std::to_string(i);
      if (!run.cell) {
        if (o.rerun) continue;
        throw InputError(o.out, where,
                         "a suite run with cell.key (the file was not written by `rrbench suite`; pass "
                         "--rerun to replace it)",
                         "a run without a cell");
      }
      if (run.program_version != program_version()) {
        if (o.rerun) continue;  // replaced: a run of another program version cannot be resumed
        throw InputError(
            o.out, where + "/program_version",
            "runs of this program, " + program_version() + " (pass --rerun to replace them, or write to another --out)",
            "\"" + run.program_version + "\"");
      }
      const std::string key = run.cell->key;
      existing.emplace(key, std::move(run));
    }
  }
  std::set<std::string> in_suite;
  for (const SuiteCell& c : suite.cells) {
    in_suite.insert(c.key);
    if (!in_shard(c, o.shard)) continue;
    const auto it = existing.find(c.key);
    const bool have = it != existing.end() && !(o.retry_failed && it->second.status != Status::ok);
    if (have && !o.rerun)
      plan.done.push_back(&c);
    else
      plan.to_run.push_back(&c);
  }
  // The file's runs in cell order, then those of cells no longer in the suite (kept, not lost).
  for (const SuiteCell& c : suite.cells)
    if (auto it = existing.find(c.key); it != existing.end()) plan.kept_runs.push_back(it->second);
  for (const auto& [key, run] : existing)
    if (!in_suite.count(key)) plan.kept_runs.push_back(run);
  return plan;
}
SuiteOutcome run_suite(const Suite& suite, const SuiteRunOptions& o) {
  std::ostream& log = o.log ? *o.log : std::cerr;
  if (!o.out.empty()) check_output_folder("--out", o.out);
  const OutputLock lock("--out", o.out);
  SuitePlan plan = plan_suite(suite, o);
  SuiteOutcome outcome;
  outcome.selected = plan.to_run.size() + plan.done.size();
  outcome.reused = plan.done.size();

  // Results by cell key: what the file has, replaced by what finishes.
  const std::vector<RunRecord>& kept = plan.kept_runs;
  std::unordered_map<std::string, std::size_t> kept_index;  // key -> position in kept
  for (std::size_t i = 0; i < kept.size(); ++i) kept_index.emplace(kept[i].cell->key, i);
  std::unordered_map<std::string, RunRecord> fresh;
  auto document = [&] {
    std::vector<RunRecord> runs;
    std::unordered_set<std::string> written;
    for (const SuiteCell& c : suite.cells)
      if (auto it = fresh.find(c.key); it != fresh.end()) {
        runs.push_back(it->second);
        written.insert(c.key);
      } else if (auto k = kept_index.find(c.key); k != kept_index.end()) {
        runs.push_back(kept[k->second]);
        written.insert(c.key);
      }
    for (const RunRecord& r : kept)
      if (!written.count(r.cell->key)) runs.push_back(r);
    ResultsDocument doc = new_document(std::move(runs));
    doc.suite = suite_header(suite, o);
    doc.jobs = o.jobs;
    return doc;
  };
  auto save = [&] {
    if (!o.out.empty()) write_results_file(o.out, document());
  };

  const std::size_t total = plan.to_run.size();
  if (outcome.reused > 0)
    log << "rrbench suite " << suite.name << ": " << outcome.reused << " of " << outcome.selected
        << " cells are already in " << o.out << " (--rerun runs them again)\n";
  const auto t0 = Clock::now();
  std::size_t next = 0, finished = 0;
  std::vector<Running> running;
  std::string current;
  auto last_draw = Clock::now() - std::chrono::seconds(1);
  auto draw = [&](bool now) {
    if (!o.progress_bar || (!now && seconds_since(last_draw) < 0.25)) return;
    last_draw = Clock::now();
    const int width = 24;
    const int filled = total ? static_cast<int>(width * finished / total) : width;
    const double elapsed = seconds_since(t0);
    std::string eta = "?";
    if (finished > 0) eta = clock_text(elapsed / static_cast<double>(finished) * static_cast<double>(total - finished));
    log << "\r\033[K[" << std::string(static_cast<std::size_t>(filled), '#')
        << std::string(static_cast<std::size_t>(width - filled), '.') << "] " << finished << "/" << total
        << "  elapsed " << clock_text(elapsed) << "  remaining ~" << eta << "  " << current
        << (running.size() > 1 ? " (+" + std::to_string(running.size() - 1) + " more)" : "") << std::flush;
  };
  auto finish = [&](const Running& r, RunRecord run) {
    run.timing_comparable = o.jobs == 1;
    run.jobs = o.jobs;
    run.wall_s = seconds_since(r.start);
    const std::string status(to_string(run.status));
    if (run.status != Status::ok) ++outcome.failed;
    ++finished;
    ++outcome.ran;
    if (o.progress_bar) log << "\r\033[K";
    if (!o.progress_bar || status != "ok")
      log << "[" << finished << "/" << total << "] " << cell_name(suite, *r.cell) << ": " << status
          << (status == "ok" ? "" : " (" + run.message + ")") << ", " << format_number(run.wall_s) << " s\n";
    // The series and events go beside the results file at once (without --out there is nowhere to
    // keep the series).
    if (!o.out.empty())
      store_detail(o.out, run);
    else
      run.series = Series{};
    fresh[r.cell->key] = std::move(run);
    save();  // after every cell: an interruption loses at most the cells in flight
    draw(true);
  };

  std::cout.flush();
  log.flush();
  // Children must stay waitable whatever the caller inherited.
  std::signal(SIGCHLD, SIG_DFL);
  const PrivateFolder folder;
  // Kills and reaps what is still running: on an interrupt, and when the parent itself fails.
  auto abandon = [&] {
    for (Running& r : running) {
      kill(r.pid, SIGKILL);
      int st = 0;
      waitpid(r.pid, &st, 0);
    }
    running.clear();
  };
  try {
    while (next < total || !running.empty()) {
      if (o.stop && o.stop->load()) break;
      while (next < total && running.size() < static_cast<std::size_t>(std::max(1, o.jobs))) {
        Running r;
        r.cell = plan.to_run[next++];
        r.tmp = (folder.path / ("cell-" + std::to_string(r.cell->index) + ".json")).string();
        r.start = Clock::now();
        const SuiteCell& cell = *r.cell;
        r.pid = start_child_run([&suite, &cell] { return run_cell(suite, cell); }, r.tmp);
        current = cell_name(suite, *r.cell);
        running.push_back(r);
        draw(true);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      for (std::size_t i = 0; i < running.size();) {
        Running& r = running[i];
        int st = 0;
        const pid_t w = waitpid(r.pid, &st, WNOHANG);
        const double limit = r.cell->time_limit_s;
        if (w == r.pid) {
          finish(r, collect(suite, r, st));
        } else if (w < 0) {
          finish(r, failed_run(suite, *r.cell, Status::crash,
                               std::string("lost the cell's process: waitpid: ") + std::strerror(errno)));
        } else if (limit > 0 && seconds_since(r.start) > kill_after_s(limit, o.kill_grace_fraction)) {
          kill(r.pid, SIGKILL);
          waitpid(r.pid, &st, 0);
          // It may have finished just before the kill: then its result stands.
          if (WIFEXITED(st)) {
            finish(r, collect(suite, r, st));
          } else {
            std::error_code ec;
            fs::remove(r.tmp, ec);
            finish(r, failed_run(suite, *r.cell, Status::time_limit,
                                 "killed after " + format_number(seconds_since(r.start)) + " s: the cell's limit is " +
                                     format_number(limit) + " s"));
          }
        } else {
          ++i;
          continue;
        }
        running.erase(running.begin() + static_cast<std::ptrdiff_t>(i));
      }
      draw(false);  // the clock moves on
    }
  } catch (...) {
    abandon();
    throw;
  }
  if (o.stop && o.stop->load()) {
    outcome.interrupted = true;
    abandon();
  }
  if (o.progress_bar) log << "\r\033[K";
  save();
  outcome.document = document();
  return outcome;
}

ResultsDocument merge_results(const std::vector<std::string>& files, bool with_detail) {
  if (files.empty()) throw InputError("command line", "merge", "at least one results file", "none");
  std::vector<RunRecord> runs;
  nlohmann::json sources = nlohmann::json::array();
  std::set<std::string> keys;
  std::optional<std::string> version;
  std::string version_file;
  std::size_t duplicates = 0;
  for (const std::string& file : files) {
    ResultsDocument doc = read_results_file(file, with_detail);
    for (std::size_t i = 0; i < doc.runs.size(); ++i) {
      RunRecord& r = doc.runs[i];
      // A run of `rrbench run` may have no program_version of its own: the file's provenance gives it.
      if (r.program_version.empty() && doc.provenance.is_object()) {
        const JsonField prov(doc.provenance, file, "/provenance");
        r.program_version = prov.at("version").string() + "+" + prov.at("git_commit").string();
      }
      if (!version) {
        version = r.program_version;
        version_file = file;
      } else if (r.program_version != *version) {
        throw InputError(file, "/runs/" + std::to_string(i),
                         "runs of one program version, " + (version->empty() ? "(none recorded)" : *version) +
                             " (as in " + version_file + ")",
                         "\"" + r.program_version + "\"");
      }
      if (r.provenance.is_null()) r.provenance = doc.provenance;
      if (r.cell && !keys.insert(r.cell->key).second) {
        ++duplicates;
        continue;
      }
      runs.push_back(std::move(r));
    }
    nlohmann::json src = {{"file", fs::path(file).filename().string()}, {"runs", doc.runs.size()}};
    if (!doc.suite.is_null()) src["suite"] = doc.suite;
    sources.push_back(std::move(src));
  }
  // Shards interleave: put the runs of each suite back in cell order.
  std::stable_sort(runs.begin(), runs.end(), [](const RunRecord& a, const RunRecord& b) {
    if (!a.cell || !b.cell) return a.cell && !b.cell;
    if (a.cell->suite != b.cell->suite) return a.cell->suite < b.cell->suite;
    return a.cell->index < b.cell->index;
  });
  ResultsDocument doc = new_document(std::move(runs));
  doc.merged_from = std::move(sources);
  doc.duplicates_dropped = duplicates;
  return doc;
}

}  // namespace rrb
