#include "bench/suite_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <unordered_map>
#include <unordered_set>

#include "bench/results.hpp"
#include "problems/json_input.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string clock_text(double s) {
  const long t = static_cast<long>(s + 0.5);
  char buf[32];
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, (t / 60) % 60, t % 60);
  else std::snprintf(buf, sizeof buf, "%ld:%02ld", t / 60, t % 60);
  return buf;
}

std::string signal_text(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return std::to_string(sig) + (abbrev ? std::string(" (SIG") + abbrev + ")" : "");
}

// The fields every run of a suite carries, whether it finished or not.
nlohmann::json cell_identity(const Suite& suite, const SuiteCell& c) {
  const Problem& p = suite.problems[c.problem];
  return {{"problem", p.name},
          {"problem_sha256", p.sha256},
          {"dof", p.robot.dof()},
          {"solver", c.spec.method},
          {"label", c.spec.label},
          {"options", c.options},
          {"repeat", c.repeat},
          {"cell",
           {{"key", c.key}, {"suite", suite.name}, {"index", c.index}, {"series", c.series}, {"time_limit_s", c.time_limit_s}}},
          {"program_version", program_version()}};
}

// A cell that produced no measurement (killed, crashed): its identity and status only.
nlohmann::json failed_run(const Suite& suite, const SuiteCell& c, const std::string& status, const std::string& message) {
  nlohmann::json j = cell_identity(suite, c);
  j["kind"] = "unknown";
  j["status"] = status;
  j["message"] = message;
  j["provenance"] = provenance();
  return j;
}

// The child: runs the cell and writes its JSON to `tmp`. Never returns.
[[noreturn]] void run_cell_in_child(const Suite& suite, const SuiteCell& c, const std::string& tmp, pid_t parent) {
  // The parent decides when a cell stops: interrupts reach it, and it kills us; if it dies, so do we
  // (and if it died before we asked to be told, we are already an orphan: stop now).
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) std::_Exit(5);
  int rc = 0;
  try {
    RolloutOptions ro;
    ro.record_series = c.series;
    ro.time_limit_s = c.time_limit_s > 0 ? c.time_limit_s / c.repeat : 0.0;
    nlohmann::json run = execute_run(suite.problems[c.problem], c.spec, ro, c.repeat);
    const nlohmann::json identity = cell_identity(suite, c);  // kept alive: items() refers to it
    for (const auto& [k, v] : identity.items()) run[k] = v;
    run["provenance"] = provenance();
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << run.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    out.flush();
    rc = out ? 0 : 3;
  } catch (const std::exception& e) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << nlohmann::json{{"exception", e.what()}}.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    rc = 4;
  } catch (...) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << nlohmann::json{{"exception", "an exception of unknown type"}}.dump();
    rc = 4;
  }
  std::_Exit(rc);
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
nlohmann::json collect(const Suite& suite, const Running& r, int wait_status) {
  std::string text;
  {
    std::ifstream in(r.tmp, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  std::error_code ec;
  fs::remove(r.tmp, ec);
  if (WIFSIGNALED(wait_status))
    return failed_run(suite, *r.cell, "crash", "the cell's process was killed by signal " + signal_text(WTERMSIG(wait_status)));
  const int code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (code == 4 && j.is_object() && j.contains("exception"))
    return failed_run(suite, *r.cell, "solver_error", "exception: " + j["exception"].get<std::string>());
  if (code != 0 || !j.is_object() || !j.contains("status"))
    return failed_run(suite, *r.cell, "crash", "the cell's process exited with status " + std::to_string(code) +
                                                  " and left no result");
  return j;
}

nlohmann::json suite_header(const Suite& suite, const SuiteRunOptions& o) {
  return {{"name", suite.name},
          {"file", fs::path(suite.file).filename().string()},
          {"sha256", suite.sha256},
          {"cells", suite.cells.size()},
          {"shard", std::to_string(o.shard.index) + "/" + std::to_string(o.shard.count)}};
}

// A private folder (mkdtemp) for the children's result files, removed with everything in it.
struct CellFolder {
  fs::path path;
  CellFolder() {
    std::string t = (fs::temp_directory_path() / "rrbench-cells-XXXXXX").string();
    if (!mkdtemp(t.data())) throw std::runtime_error("cannot create a temporary folder: " + std::string(std::strerror(errno)));
    path = t;
  }
  ~CellFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  CellFolder(const CellFolder&) = delete;
  CellFolder& operator=(const CellFolder&) = delete;
};

// Holds OUT.lock (flock) while a suite writes OUT, so two runs given the same --out (a requeued job
// overlapping its predecessor, two shards with one file) cannot interleave their results.
class OutLock {
 public:
  explicit OutLock(const std::string& out) {
    if (out.empty()) return;
    path_ = out + ".lock";
    fd_ = open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open: " + std::strerror(errno));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      fd_ = -1;
      throw InputError("command line", "--out " + out, "a results file no other rrbench suite is writing",
                       "one locked by another process (" + path_ + ")");
    }
  }
  ~OutLock() {
    if (fd_ < 0) return;
    unlink(path_.c_str());
    close(fd_);
  }
  OutLock(const OutLock&) = delete;
  OutLock& operator=(const OutLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// A run read back from a results file has the fields resuming, merging and reporting rely on, of
// the right types; anything else is an InputError naming the file and the run.
void check_run(const JsonField& run) {
  if (!run.json().is_object()) run.fail("a run object");
  for (const char* k : {"problem", "solver", "status"}) run.at(k).string();
  for (const char* k : {"problem_sha256", "label", "program_version"})
    if (auto f = run.find(k)) f->string();
  if (auto f = run.find("options"); f && !f->json().is_object()) f->fail("an object of option values");
  if (auto f = run.find("provenance"); f && !f->json().is_object()) f->fail("a provenance object");
  if (auto f = run.find("summary")) {  // what the table reads of it
    if (!f->json().is_object()) f->fail("a summary object");
    for (const char* k : {"eps_mean", "beta_mean", "tau_norm_peak", "path_error_max", "time_total_s"}) f->at(k).number();
    f->at("limit_violations").integer(0, std::numeric_limits<int>::max());
    const JsonField t = f->at("time_per_step_us");
    t.at("median").number();
    t.at("p95").number();
  }
  if (auto c = run.find("cell")) {
    if (!c->json().is_object()) c->fail("a cell object {\"key\", \"index\", ...}");
    c->at("key").string();
    c->at("index").integer(0, std::numeric_limits<int>::max());
    if (auto f = c->find("suite")) f->string();
  }
}

}  // namespace

SuitePlan plan_suite(const Suite& suite, const SuiteRunOptions& o) {
  SuitePlan plan;
  std::map<std::string, nlohmann::json> existing;  // key -> run, from the results file
  if (!o.out.empty() && fs::exists(o.out)) {
    const nlohmann::json doc = read_json_file(o.out);
    const JsonField root(doc, o.out);
    if (!doc.is_object() || !doc.contains("runs") || !doc["runs"].is_array())
      root.fail("a results document {\"schema_version\", \"provenance\", \"runs\": [...]} to resume");
    const JsonField runs = root.at("runs");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const JsonField run = runs.at(i);
      check_run(run);
      if (!run.has("cell")) {
        if (o.rerun) continue;
        run.fail("a suite run with cell.key (the file was not written by `rrbench suite`; pass --rerun to replace it)");
      }
      const std::string version = run.json().value("program_version", "");
      if (version != program_version()) {
        if (o.rerun) continue;  // replaced: a run of another program version cannot be resumed
        run.at("program_version")
            .fail("runs of this program, " + program_version() +
                      " (pass --rerun to replace them, or write to another --out)",
                  "\"" + version + "\"");
      }
      existing.emplace(run.json()["cell"]["key"].get<std::string>(), run.json());
    }
  }
  std::set<std::string> in_suite;
  for (const SuiteCell& c : suite.cells) {
    in_suite.insert(c.key);
    if (!in_shard(c, o.shard)) continue;
    const auto it = existing.find(c.key);
    const bool have = it != existing.end() &&
                      !(o.retry_failed && it->second.value("status", "") != "ok");
    if (have && !o.rerun) plan.done.push_back(&c);
    else plan.to_run.push_back(&c);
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
  const OutLock lock(o.out);
  SuitePlan plan = plan_suite(suite, o);
  SuiteOutcome outcome;
  outcome.selected = plan.to_run.size() + plan.done.size();
  outcome.reused = plan.done.size();

  // Results by cell key: what the file has, replaced by what finishes.
  const std::vector<nlohmann::json> kept(plan.kept_runs.begin(), plan.kept_runs.end());
  std::unordered_map<std::string, std::size_t> kept_index;  // key -> position in kept
  for (std::size_t i = 0; i < kept.size(); ++i) kept_index.emplace(kept[i]["cell"]["key"].get<std::string>(), i);
  std::unordered_map<std::string, nlohmann::json> fresh;
  auto document = [&] {
    nlohmann::json runs = nlohmann::json::array();
    std::unordered_set<std::string> written;
    for (const SuiteCell& c : suite.cells)
      if (auto it = fresh.find(c.key); it != fresh.end()) {
        runs.push_back(it->second);
        written.insert(c.key);
      } else if (auto k = kept_index.find(c.key); k != kept_index.end()) {
        runs.push_back(kept[k->second]);
        written.insert(c.key);
      }
    for (const auto& r : kept)
      if (!written.count(r["cell"]["key"].get<std::string>())) runs.push_back(r);
    nlohmann::json doc = results_document(std::move(runs));
    doc["suite"] = suite_header(suite, o);
    doc["jobs"] = o.jobs;
    return doc;
  };
  auto save = [&] {
    if (!o.out.empty()) write_file_atomically(o.out, document().dump(1) + "\n");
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
  auto finish = [&](const Running& r, nlohmann::json run) {
    run["timing_comparable"] = o.jobs == 1;
    run["jobs"] = o.jobs;
    run["wall_s"] = seconds_since(r.start);
    const std::string status = run.value("status", "?");
    if (status != "ok") ++outcome.failed;
    ++finished;
    ++outcome.ran;
    if (o.progress_bar) log << "\r\033[K";
    if (!o.progress_bar || status != "ok")
      log << "[" << finished << "/" << total << "] " << cell_name(suite, *r.cell) << ": " << status
          << (status == "ok" ? "" : " (" + run.value("message", "") + ")") << ", "
          << format_number(run["wall_s"].get<double>()) << " s\n";
    fresh[r.cell->key] = std::move(run);
    save();  // after every cell: an interruption loses at most the cells in flight
    draw(true);
  };

  std::cout.flush();
  log.flush();
  // Children must stay waitable whatever the caller inherited.
  std::signal(SIGCHLD, SIG_DFL);
  const CellFolder folder;
  const pid_t self = getpid();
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
        r.pid = fork();
        if (r.pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
        if (r.pid == 0) run_cell_in_child(suite, *r.cell, r.tmp, self);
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
          finish(r, failed_run(suite, *r.cell, "crash",
                               std::string("lost the cell's process: waitpid: ") + std::strerror(errno)));
        } else if (limit > 0 && seconds_since(r.start) > limit + std::max(1.0, o.kill_grace_fraction * limit)) {
          kill(r.pid, SIGKILL);
          waitpid(r.pid, &st, 0);
          // It may have finished just before the kill: then its result stands.
          if (WIFEXITED(st)) {
            finish(r, collect(suite, r, st));
          } else {
            std::error_code ec;
            fs::remove(r.tmp, ec);
            finish(r, failed_run(suite, *r.cell, "time_limit",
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

nlohmann::json merge_results(const std::vector<std::string>& files) {
  if (files.empty()) throw InputError("command line", "merge", "at least one results file", "none");
  nlohmann::json runs = nlohmann::json::array();
  nlohmann::json sources = nlohmann::json::array();
  std::set<std::string> keys;
  std::optional<std::string> version;
  std::string version_file;
  std::size_t duplicates = 0;
  for (const std::string& file : files) {
    const nlohmann::json doc = read_json_file(file);
    const JsonField root(doc, file);
    if (!doc.is_object() || !doc.contains("runs") || !doc["runs"].is_array())
      root.fail("a results document {\"schema_version\", \"provenance\", \"runs\": [...]}");
    const JsonField rs = root.at("runs");
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const JsonField run = rs.at(i);
      check_run(run);
      // A run of `rrbench run` has no program_version of its own: the file's provenance gives it.
      std::string v = run.json().value("program_version", "");
      if (v.empty() && doc.contains("provenance")) {
        const JsonField prov = root.at("provenance");
        if (!prov.json().is_object()) prov.fail("a provenance object");
        v = prov.at("version").string() + "+" + prov.at("git_commit").string();
      }
      if (!version) {
        version = v;
        version_file = file;
      } else if (v != *version) {
        run.fail("runs of one program version, " + (version->empty() ? "(none recorded)" : *version) + " (as in " +
                     version_file + ")",
                 "\"" + v + "\"");
      }
      nlohmann::json r = run.json();
      if (!r.contains("provenance") && doc.contains("provenance")) r["provenance"] = doc["provenance"];
      if (r.contains("cell") && r["cell"].contains("key")) {
        if (!keys.insert(r["cell"]["key"].get<std::string>()).second) {
          ++duplicates;
          continue;
        }
      }
      runs.push_back(std::move(r));
    }
    nlohmann::json src = {{"file", fs::path(file).filename().string()}, {"runs", rs.size()}};
    if (doc.contains("suite")) src["suite"] = doc["suite"];
    sources.push_back(std::move(src));
  }
  // Shards interleave: put the runs of each suite back in cell order.
  std::stable_sort(runs.begin(), runs.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    const bool ca = a.contains("cell"), cb = b.contains("cell");
    if (!ca || !cb) return ca && !cb;
    const std::string sa = a["cell"].value("suite", ""), sb = b["cell"].value("suite", "");
    if (sa != sb) return sa < sb;
    return a["cell"]["index"].get<std::size_t>() < b["cell"]["index"].get<std::size_t>();
  });
  nlohmann::json doc = results_document(std::move(runs));
  doc["merged_from"] = std::move(sources);
  doc["duplicates_dropped"] = duplicates;
  return doc;
}

}  // namespace rrb
