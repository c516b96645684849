// The rrbench command line end to end: results JSON, exit status 2 with one clear message on bad
// input, and no results file created or changed by a failed run.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>
#include "bench/record/results_io.hpp"
#include "run_rrbench.hpp"

#include <chrono>
#include <thread>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

using rrb::testing::Output;
using rrb::testing::rrbench;

// No temporary file of the atomic writes is left in `dir` (they are named .NAME.XXXXXX).
bool no_temporaries(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().rfind('.', 0) == 0) return false;
  return true;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rrb_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(Cli, RunWritesTheResultsSchema) {
  const fs::path out = dir_ / "r.json";
  const Output o = rrbench("run -p paper-3r -m hs-pinv --series --out " + out.string());
  ASSERT_EQ(o.status, 0) << o.text;
  EXPECT_NE(o.text.find("| paper-3r | hs-pinv | ok |"), std::string::npos) << o.text;
  const auto j = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(j["schema_version"], rrb::kSchemaVersion);
  for (const char* k : {"git_commit", "date", "compiler", "cxx_flags", "build_type", "cpu_model", "libraries"})
    EXPECT_TRUE(j["provenance"].contains(k)) << k;
  for (const char* k : {"eigen", "ipopt", "nlopt"}) EXPECT_TRUE(j["provenance"]["libraries"].contains(k)) << k;
  ASSERT_EQ(j["runs"].size(), 1u);
  const auto& r = j["runs"][0];
  for (const char* k :
       {"problem", "problem_sha256", "method", "options", "status", "message", "summary", "events", "series_id"})
    EXPECT_TRUE(r.contains(k)) << k;
  EXPECT_FALSE(r.contains("series")) << "series go beside the results file, not into it";
  EXPECT_EQ(r["options"]["min_rcond"], 1e-3);  // defaults recorded
  for (const char* k :
       {"eps_mean", "eps_max", "beta_mean", "beta_max", "tau_norm_peak", "tau_norm_sq_integral", "path_error_max", "path_error_rms", "steps",
        "limit_violations", "joint_limit_nodes", "joint_limit_excursion_max", "time_per_step_us", "time_total_s"})
    EXPECT_TRUE(r["summary"].contains(k)) << k;
  for (const char* k : {"median", "p95", "max"}) EXPECT_TRUE(r["summary"]["time_per_step_us"].contains(k));
  const auto nodes = r["summary"]["nodes"].get<std::size_t>();
  const fs::path series = dir_ / "r.series" / (r["series_id"].get<std::string>() + ".json");
  ASSERT_TRUE(fs::exists(series)) << series;
  const auto ser = nlohmann::json::parse(slurp(series));
  for (const char* k : {"t", "q", "qd", "qdd", "tau", "tau_norm", "eps", "beta", "x", "path_error"})
    EXPECT_EQ(ser[k].size(), nodes) << k;
  EXPECT_TRUE(no_temporaries(dir_));
  EXPECT_TRUE(no_temporaries(dir_ / "r.series"));
}

TEST_F(Cli, SolverIsTheOldSpellingOfMethod) {
  const fs::path a = dir_ / "a.json", b = dir_ / "b.json";
  ASSERT_EQ(rrbench("run -p paper-3r -s hs-pinv --out " + a.string()).status, 0);
  ASSERT_EQ(rrbench("run -p paper-3r --method hs-pinv --out " + b.string()).status, 0);
  const auto ja = nlohmann::json::parse(slurp(a)), jb = nlohmann::json::parse(slurp(b));
  EXPECT_EQ(ja["runs"][0]["method"], "hs-pinv");
  EXPECT_EQ(ja["runs"][0]["summary"]["tau_norm_peak"], jb["runs"][0]["summary"]["tau_norm_peak"]);
}

// The CSV export: one row per run, a column per option, every summary field, provenance; checked
// against the results file it came from.
TEST_F(Cli, ExportWritesOneFlatRowPerRun) {
  const fs::path out = dir_ / "r.json", csv = dir_ / "r.csv";
  ASSERT_EQ(rrbench("run -p paper-3r -m hs-pinv -m tma:r=0.3 --out " + out.string()).status, 0);
  const Output o = rrbench("export " + out.string() + " --csv " + csv.string());
  ASSERT_EQ(o.status, 0) << o.text;
  std::istringstream in(slurp(csv));
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 3u);  // header and two runs
  const auto& h = rows[0];
  auto col = [&](const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    return it == h.end() ? -1 : static_cast<int>(it - h.begin());
  };
  for (const char* c : {"problem", "dof", "method", "option.r", "option.min_rcond", "status", "tau_norm_peak",
                        "beta_mean", "time_per_step_median_us", "provenance.git_commit", "provenance.cpu_model"})
    EXPECT_GE(col(c), 0) << c;
  const auto j = nlohmann::json::parse(slurp(out));
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& row = rows[i + 1];
    ASSERT_EQ(row.size(), h.size());
    EXPECT_EQ(row[col("method")], j["runs"][i]["method"].get<std::string>());
    EXPECT_EQ(std::stod(row[col("tau_norm_peak")]), j["runs"][i]["summary"]["tau_norm_peak"].get<double>());
  }
  EXPECT_EQ(rows[1][col("option.r")], "");  // hs-pinv has no r
  EXPECT_EQ(std::stod(rows[2][col("option.r")]), 0.3);
}

TEST_F(Cli, BadOptionExitsTwoAndWritesNothing) {
  const fs::path out = dir_ / "r.json";
  const Output o = rrbench("run -s hs-pinv:bogus=1 --out " + out.string());
  EXPECT_EQ(o.status, 2) << o.text;
  EXPECT_NE(o.text.find("command line: -m hs-pinv:bogus=1: expected"), std::string::npos) << o.text;
  EXPECT_FALSE(fs::exists(out));
  const Output unknown = rrbench("run -s no-such-method --out " + out.string());
  EXPECT_EQ(unknown.status, 2) << unknown.text;
  EXPECT_NE(unknown.text.find("hs-pinv"), std::string::npos) << "the message lists known methods";
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, BadProblemFileLeavesExistingResultsUntouched) {
  const fs::path out = dir_ / "r.json", bad = dir_ / "bad.json";
  std::ofstream(out) << "previous results";
  std::ofstream(bad) << R"({"name": "x", "robot": {"type": "planar-chain", "links": []}})";
  const Output o = rrbench("run --problem-file " + bad.string() + " --out " + out.string());
  EXPECT_EQ(o.status, 2) << o.text;
  EXPECT_NE(o.text.find(bad.string() + ": /robot/links: expected"), std::string::npos) << o.text;
  EXPECT_EQ(slurp(out), "previous results");
  const Output missing = rrbench("run -p no-such-problem --out " + out.string());
  EXPECT_EQ(missing.status, 2) << missing.text;
  EXPECT_NE(missing.text.find("paper-3r"), std::string::npos) << "the message lists the catalogue";
}

TEST_F(Cli, ListShowsProblemsMethodsAndDefaults) {
  const Output o = rrbench("list");
  ASSERT_EQ(o.status, 0) << o.text;
  for (const char* s :
       {"paper-3r", "long-3r-circles", "chain-4-gravity", "chain-8-gravity", "hs-pinv", "min_rcond = 0.001"})
    EXPECT_NE(o.text.find(s), std::string::npos) << s;
}

// Drops what may differ between two runs of the same command: timings and the date.
nlohmann::json without_timings(nlohmann::json j) {
  j["provenance"].erase("date");
  for (auto& r : j["runs"]) {
    for (const char* k :
         {"time_per_step_us", "runner_overhead_per_step_us", "setup_s", "time_total_s", "time_per_path_s"})
      r["summary"].erase(k);
  }
  return j;
}

TEST_F(Cli, SameRunTwiceGivesIdenticalResultsButTimings) {
  const fs::path a = dir_ / "a.json", b = dir_ / "b.json";
  const std::string args = "run -p paper-3r -p chain-4-gravity -s hs-pinv -s tma -s weighted-pinv:w=2 --series --out ";
  ASSERT_EQ(rrbench(args + a.string()).status, 0);
  ASSERT_EQ(rrbench(args + b.string()).status, 0);
  const auto ja = without_timings(nlohmann::json::parse(slurp(a)));
  const auto jb = without_timings(nlohmann::json::parse(slurp(b)));
  EXPECT_EQ(ja.dump(), jb.dump());
  EXPECT_EQ(ja["runs"].size(), 6u);
  int with_events = 0;
  for (const auto& r : ja["runs"]) {  // and the series and events beside them
    const std::string id = r["series_id"].get<std::string>() + ".json";
    EXPECT_EQ(slurp(dir_ / "a.series" / id), slurp(dir_ / "b.series" / id)) << id;
    if (!r.contains("events_id")) continue;
    ++with_events;
    const std::string eid = r["events_id"].get<std::string>() + ".json";
    EXPECT_TRUE(fs::is_regular_file(dir_ / "a.events" / eid)) << eid;
    EXPECT_EQ(slurp(dir_ / "a.events" / eid), slurp(dir_ / "b.events" / eid)) << eid;
  }
  EXPECT_GE(with_events, 2);  // TMA's, on both problems
}

// The start search measures a local method's rollout; a whole-path method is refused before any run.
TEST_F(Cli, OptimiseStartRefusesAWholePathMethod) {
  const fs::path out = dir_ / "r.json";
  const Output o = rrbench("run -m hs-pinv --optimise-start --start-method ipopt-inf-global --out " + out.string());
  EXPECT_EQ(o.status, 2) << o.text;
  // Before any work: the message is the whole output, not the tail of a progress line.
  EXPECT_EQ(o.text.rfind("rrbench: command line: --start-method ipopt-inf-global: expected a local method", 0), 0u)
      << o.text;
  EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << o.text;
  EXPECT_FALSE(fs::exists(out));
  // A local method is accepted, so the refusal is the method's kind, not the option.
  const Output ok = rrbench("run -m hs-pinv --optimise-start --start-method hs-pinv --out " + out.string());
  EXPECT_EQ(ok.status, 0) << ok.text;
}

TEST_F(Cli, InterruptKeepsEveryFinishedRun) {
  const fs::path out = dir_ / "r.json";
  // hs-pinv on the long problem takes ~20 ms; the second run is long enough to interrupt.
  const std::string cmd = std::string(RRB_RRBENCH) +
                          " run -p long-3r-circles -s hs-pinv -s hs-pinv:min_rcond=0.002 -s tma -s tma -s tma -s tma "
                          "--series --out " +
                          out.string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd + " >/dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the first result on disk, then interrupt.
  for (int i = 0; i < 200 && !fs::exists(out); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(25));
  ASSERT_TRUE(fs::exists(out));
  kill(pid, SIGINT);
  int w = 0;
  waitpid(pid, &w, 0);
  ASSERT_TRUE(WIFEXITED(w));
  const int rc = WEXITSTATUS(w);
  const auto j = nlohmann::json::parse(slurp(out));  // valid JSON whatever the moment
  if (rc == 130) {
    EXPECT_GE(j["runs"].size(), 1u);
    EXPECT_LT(j["runs"].size(), 6u);
  } else {
    EXPECT_EQ(rc, 0);  // finished before the signal arrived
    EXPECT_EQ(j["runs"].size(), 6u);
  }
  for (const auto& r : j["runs"]) EXPECT_EQ(r["summary"]["steps"].get<int>() + 1, r["summary"]["nodes"].get<int>());
  EXPECT_TRUE(no_temporaries(dir_));
}

// Outputs are checked before any work: an output that is one of the inputs, and one another process
// is writing (its lock taken on the resolved path, so a symlink to it is the same file), are refused
// with exit 2 and left as they were, by every writer.
TEST_F(Cli, OutputsThatAreInputsOrLockedAreRefused) {
  const fs::path problem = dir_ / "p.json";
  fs::copy_file(fs::path(RRB_SOURCE_DIR) / "problems" / "catalogue" / "paper-3r.json", problem);
  const std::string before = slurp(problem);
  const Output same = rrbench("run -m hs-pinv --problem-file " + problem.string() + " --out " + problem.string());
  EXPECT_EQ(same.status, 2) << same.text;
  EXPECT_NE(same.text.find("expected an output that is not one of the inputs"), std::string::npos) << same.text;
  EXPECT_EQ(slurp(problem), before);

  const fs::path out = dir_ / "r.json", link = dir_ / "link.json";
  ASSERT_EQ(rrbench("run -m hs-pinv --out " + out.string()).status, 0);
  const std::string results = slurp(out);
  fs::copy_file(out, dir_ / "in.json");
  fs::create_symlink(out, link);
  const int fd = open((out.string() + ".lock").c_str(), O_CREAT | O_RDWR, 0644);  // another writer's lock
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX), 0);
  for (const std::string& args :
       {"run -m hs-pinv --out " + link.string(), "gen chain --n 5 --out " + link.string(),
        "merge " + (dir_ / "in.json").string() + " -o " + link.string(), "suite paper --out " + link.string()}) {
    const Output o = rrbench(args);
    EXPECT_EQ(o.status, 2) << args << ": " << o.text;
    EXPECT_NE(o.text.find("one locked by another process"), std::string::npos) << args << ": " << o.text;
    EXPECT_EQ(slurp(out), results) << args;
  }
  close(fd);
}

// Runs rrbench with `args` in a child (its output to `log`), sends `sig` after `delay_s`, and waits:
// the exit status and the seconds from the signal to the exit.
struct Signalled {
  int status = -1;  // exit status, -1 when it did not exit normally
  double seconds = 0.0;
  std::string text;
};
Signalled signal_after(const std::string& args, int sig, double delay_s, const fs::path& log) {
  const std::string cmd = "exec " + std::string(RRB_RRBENCH) + " " + args + " >" + log.string() + " 2>&1";
  Signalled s;
  const pid_t pid = fork();
  if (pid < 0) return s;
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(delay_s));
  const auto t0 = std::chrono::steady_clock::now();
  kill(pid, sig);
  int w = 0;
  waitpid(pid, &w, 0);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.status = WIFEXITED(w) ? WEXITSTATUS(w) : -1;
  s.text = slurp(log);
  return s;
}

// An interrupt abandons the run in flight promptly, whatever the method: a whole-path Ipopt solve
// (stopped by its per-iteration callback, or by the command's backstop while MUMPS analyses the
// system before the first iteration) and a local method repeated many times. The bound is a
// liveness check, not a speed target: either would run on for a minute or more unstopped.
TEST_F(Cli, InterruptAbandonsTheRunInFlightPromptly) {
  const std::vector<std::pair<std::string, int>> cases = {
      {"run -p long-3r-circles -m ipopt-inf-global:nodes=20000", SIGINT},
      {"run -p long-3r-circles -m ipopt-inf-local --repeat 50", SIGTERM},
      // With a time limit the run has a process of its own, which the interrupt kills.
      {"run -p long-3r-circles -m ipopt-inf-global:nodes=20000 --time-limit 600", SIGINT}};
  for (const auto& [args, sig] : cases) {
    const fs::path out = dir_ / "r.json";
    const Signalled s = signal_after(args + " --out " + out.string(), sig, 3.0, dir_ / "log.txt");
    std::cout << args << ": exited " << s.seconds << " s after signal " << sig << "\n";
    EXPECT_EQ(s.status, 130) << args << "\n" << s.text;
    EXPECT_LT(s.seconds, 10.0) << args;
    EXPECT_NE(s.text.find("interrupted: 0 of 1 runs finished"), std::string::npos) << args << "\n" << s.text;
    EXPECT_EQ(s.text.find("written to"), std::string::npos) << "nothing was: " << s.text;
    EXPECT_FALSE(fs::exists(out)) << args;  // the run in flight is not a result
    EXPECT_FALSE(fs::exists(out.string() + ".lock")) << args;
    EXPECT_TRUE(no_temporaries(dir_));
  }
}

// --time-limit bounds a whole-path solve too: the run is recorded time_limit, well before Ipopt would
// have finished (a minute or more at this size). At 20,000 nodes Ipopt's set-up alone, one call its
// callback cannot stop, took 9 s against a 2 s limit in one process; in a child of its own the run
// is killed 1 s after its limit. The bound is a liveness check, not a speed target.
TEST_F(Cli, TimeLimitBoundsAWholePathSolve) {
  const fs::path out = dir_ / "r.json";
  const auto t0 = std::chrono::steady_clock::now();
  const Output o =
      rrbench("run -p long-3r-circles -m ipopt-inf-global:nodes=20000 --time-limit 2 --out " + out.string());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << "ipopt-inf-global with --time-limit 2: " << seconds << " s in all\n";
  ASSERT_EQ(o.status, 0) << o.text;
  const auto j = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(j["runs"].size(), 1u);
  EXPECT_EQ(j["runs"][0]["status"], "time_limit") << j["runs"][0].dump();
  EXPECT_NE(j["runs"][0]["message"].get<std::string>().find("2 s"), std::string::npos) << j["runs"][0].dump();
  EXPECT_LT(seconds, 8.0);
  EXPECT_TRUE(no_temporaries(dir_));
}

}  // namespace
