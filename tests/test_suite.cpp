// Suites: grid expansion, cell keys, shards, the child-process runner (crash, overrun, resume,
// parallel jobs), merging shards, and the command line (dry run, interrupt and resume).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include "bench/record/results_io.hpp"
#include "bench/suite/suite_run.hpp"
#include "problems/io/json_input.hpp"
#include "problems/io/problem_file.hpp"
#include "run_rrbench.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;

// Methods that misbehave on purpose, registered in this test binary only: a crash in the middle of
// a step and a step that never returns (so only the runner's kill can end it).
struct NoOptions {
  static void declare(OptionBinder<NoOptions>&) {}
};
class CrashingMethod final : public LocalMethod {
 public:
  using Options = NoOptions;
  explicit CrashingMethod(const Options&) {}
  void reset(const Problem&) override {}
  StepResult evaluate(const StageData&, Ref<VectorXd>, Ref<VectorXd>) override {
    std::raise(SIGSEGV);
    return {};
  }
};
class HangingMethod final : public LocalMethod {
 public:
  using Options = NoOptions;
  explicit HangingMethod(const Options&) {}
  void reset(const Problem&) override {}
  StepResult evaluate(const StageData&, Ref<VectorXd>, Ref<VectorXd>) override {
    for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
};
// A whole-path method that ignores the run's limit: hs-pinv's trajectory, after a sleep of 1.5 s.
class SlowPathMethod final : public PathMethod {
 public:
  using Options = NoOptions;
  explicit SlowPathMethod(const Options&) {}
  PathResult solve(const Problem&, const PathContext& context) override {
    PathResult r;
    r.trajectory = context.rollout_local("hs-pinv");
    std::this_thread::sleep_for(std::chrono::milliseconds(1500));
    return r;
  }
};
RRB_REGISTER_LOCAL_METHOD(CrashingMethod, "test-crash", "crashes (test only)");
RRB_REGISTER_LOCAL_METHOD(HangingMethod, "test-hang", "never returns from a step (test only)");
RRB_REGISTER_PATH_METHOD(SlowPathMethod, "test-slow-path", "a whole path in 1.5 s, whatever the limit (test only)");

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class SuiteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rrb_suite_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const nlohmann::json& j) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << j.dump(1);
    return p;
  }
  fs::path dir_;
};

// Fields of a run that do not depend on timing, the date, the process or where its events are kept.
nlohmann::json measured(nlohmann::json r) {
  for (const char* k : {"provenance", "wall_s", "jobs", "timing_comparable", "events_id"}) r.erase(k);
  if (r.contains("summary"))
    for (const char* k :
         {"time_per_step_us", "runner_overhead_per_step_us", "setup_s", "time_total_s", "time_per_path_s"})
      r["summary"].erase(k);
  return r;
}

TEST(SuiteGrid, ExpandsTheProductInOrder) {
  EXPECT_EQ(expand_method_grid("hs-pinv"), std::vector<std::string>{"hs-pinv"});
  EXPECT_EQ(expand_method_grid("tma:r=0.3"), std::vector<std::string>{"tma:r=0.3"});
  EXPECT_EQ(expand_method_grid("tma:r=[0.15,0.2,0.3]"),
            (std::vector<std::string>{"tma:r=0.15", "tma:r=0.2", "tma:r=0.3"}));
  EXPECT_EQ(expand_method_grid("tma:r=[0.1,0.2],select=worst,k=[0.9,0.95]"),
            (std::vector<std::string>{"tma:r=0.1,select=worst,k=0.9", "tma:r=0.1,select=worst,k=0.95",
                                      "tma:r=0.2,select=worst,k=0.9", "tma:r=0.2,select=worst,k=0.95"}));
  EXPECT_THROW(expand_method_grid("tma:r=[0.1,0.2"), OptionError);
  EXPECT_THROW(expand_method_grid("tma:r=[]"), OptionError);
  EXPECT_THROW(expand_method_grid("tma:r=[0.1,,0.2]"), OptionError);
  EXPECT_THROW(expand_method_grid("tma:r=[0.1,]"), OptionError);
  EXPECT_THROW(expand_method_grid("tma:r=[[0.1]]"), OptionError);
  // A product too large is refused before it is built (200 x 200 x 200 = 8e6 points).
  std::string big = "[0";
  for (int i = 1; i < 200; ++i) big.append(",").append(std::to_string(i));
  big += "]";
  EXPECT_THROW(expand_method_grid("tma:r=" + big + ",k=" + big + ",max_iterations=" + big), OptionError);
}

TEST(SuiteShard, ShardsPartitionTheCells) {
  EXPECT_EQ(parse_shard("3/8").index, 3u);
  EXPECT_EQ(parse_shard("3/8").count, 8u);
  for (const char* bad : {"0/4", "5/4", "1/0", "a/b", "2", "-1/3", "1/3x", "", "1/ 3", "1/-3", " 1/3", "1/3/4"})
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
  const Suite s = load_suite("sweeps");
  for (std::size_t n : {1u, 2u, 3u, 7u}) {
    std::multiset<std::size_t> seen;
    for (std::size_t i = 1; i <= n; ++i)
      for (const SuiteCell& c : s.cells)
        if (in_shard(c, {i, n})) seen.insert(c.index);
    EXPECT_EQ(seen.size(), s.cells.size());  // every cell in exactly one shard
    for (const SuiteCell& c : s.cells) EXPECT_EQ(seen.count(c.index), 1u);
  }
}

TEST_F(SuiteTest, CellsAreTheProductAndKeysFollowContent) {
  const nlohmann::json suite = {
      {"name", "t"},
      {"experiments",
       {{{"problems", {"paper-3r", "chain-4-gravity"}}, {"methods", {"hs-pinv", "tma:r=[0.15,0.3]", "tma:r=0.23"}}}}}};
  const Suite s = load_suite(write("t.json", suite).string());
  // 2 problems x 4 specs, but "tma:r=0.23" is tma's default, the same cell as nothing else here: 8.
  ASSERT_EQ(s.cells.size(), 8u);
  std::set<std::string> keys;
  for (const SuiteCell& c : s.cells) keys.insert(c.key);
  EXPECT_EQ(keys.size(), s.cells.size());
  // The same cell twice collapses; the key does not depend on how the options were written.
  nlohmann::json twice = suite;
  twice["experiments"][0]["methods"] = {"tma", "tma:r=0.23", "tma:r=0.230"};
  const Suite s2 = load_suite(write("t2.json", twice).string());
  EXPECT_EQ(s2.cells.size(), 2u);
  EXPECT_EQ(s2.cells[0].key, s.cells[3].key);
  // A problem file with one number changed is a different cell.
  nlohmann::json p = read_json_file(catalogue_dir() + "/paper-3r.json");
  const fs::path pf = write("p.json", p);
  p["robot"]["tau_max"][0] = 55.0;
  const fs::path pf2 = write("p2.json", p);
  nlohmann::json files = {
      {"experiments", {{{"problems", {{{"file", "p.json"}}, {{"file", "p2.json"}}}}, {"methods", {"hs-pinv"}}}}}};
  const Suite s3 = load_suite(write("t3.json", files).string());
  ASSERT_EQ(s3.cells.size(), 2u);
  EXPECT_NE(s3.cells[0].key, s3.cells[1].key);
  EXPECT_EQ(s3.cells[0].key, s.cells[0].key);  // same content and method as the catalogue's paper-3r
}

TEST_F(SuiteTest, ShippedSuitesLoad) {
  for (const char* name : {"paper", "baselines", "spatial", "sweeps", "scaling", "damping"}) {
    const Suite s = load_suite(name);
    EXPECT_GT(s.cells.size(), 0u) << name;
  }
  // The damping sweep: every method that declares `damping`, six values of k, on four problems.
  std::size_t damped = 0;
  for (const auto& m : method_registry().list())
    for (const auto& o : m.options) damped += o.name == "damping";
  EXPECT_EQ(load_suite("damping").cells.size(), damped * 6 * 4);
  // Every registered method is in the baselines (the planar problems) or the spatial suite (the
  // arms, with series), on every catalogue problem, and each problem is in one of them.
  const Suite b = load_suite("baselines"), sp = load_suite("spatial");
  EXPECT_EQ(b.cells.size() + sp.cells.size(), method_registry().list().size() * catalogue_names().size());
  std::set<std::string> planar, arms;
  for (const auto& pb : b.problems) {
    planar.insert(pb.name);
    EXPECT_TRUE(pb.robot.planar()) << pb.name;
  }
  for (const auto& pb : sp.problems) {
    arms.insert(pb.name);
    EXPECT_TRUE(pb.robot.spatial()) << pb.name;
  }
  for (const auto& name : catalogue_names()) EXPECT_EQ(planar.count(name) + arms.count(name), 1u) << name;
  for (const auto& c : sp.cells) EXPECT_TRUE(c.series);
}

TEST_F(SuiteTest, CrashAndOverrunBecomeStatusesAndTheSuiteGoesOn) {
  const nlohmann::json suite = {
      {"name", "faults"},
      {"defaults", {{"time_limit_s", 1.0}}},
      {"experiments", {{{"problems", {"paper-3r"}}, {"methods", {"test-crash", "test-hang", "hs-pinv"}}}}}};
  SuiteRunOptions o;
  o.out = (dir_ / "out.json").string();
  std::ostringstream log;
  o.log = &log;
  const SuiteOutcome out = run_suite(load_suite(write("f.json", suite).string()), o);
  ASSERT_EQ(out.ran, 3u) << log.str();
  const nlohmann::json doc = document_to_json(out.document);
  const auto& runs = doc["runs"];
  ASSERT_EQ(runs.size(), 3u);
  EXPECT_EQ(runs[0]["status"], "crash");
  // The signal that ended it: SIGSEGV, or SIGABRT under AddressSanitizer, which catches the SEGV
  // and aborts (make sanitize sets abort_on_error).
  const std::string message = runs[0]["message"].get<std::string>();
  EXPECT_TRUE(message.find("signal 11 (SIGSEGV)") != std::string::npos ||
              message.find("signal 6 (SIGABRT)") != std::string::npos)
      << message;
  EXPECT_EQ(runs[1]["status"], "time_limit");
  EXPECT_EQ(runs[2]["status"], "ok");
  EXPECT_GE(runs[1]["wall_s"].get<double>(), 1.0);
  EXPECT_LT(runs[1]["wall_s"].get<double>(), 10.0);
  EXPECT_EQ(out.failed, 2u);
  // The file holds the same, and a line per finished cell went to the log.
  EXPECT_EQ(nlohmann::json::parse(slurp(o.out))["runs"].size(), 3u);
  EXPECT_NE(log.str().find("[3/3] paper-3r / hs-pinv: ok"), std::string::npos) << log.str();
  // --retry-failed runs the two failures again and keeps the finished cell.
  o.retry_failed = true;
  const SuiteOutcome retried = run_suite(load_suite((dir_ / "f.json").string()), o);
  EXPECT_EQ(retried.ran, 2u);
  EXPECT_EQ(retried.reused, 1u);
  EXPECT_EQ(measured(document_to_json(retried.document)["runs"][2]), measured(runs[2]));
}

// Whole-path cells keep to their limit: a solve that overruns it by less than the kill's grace is
// time_limit, not ok, and Ipopt's whole-path solve stops itself at the limit (not killed).
TEST_F(SuiteTest, WholePathCellsOverTheirLimitAreTimeLimit) {
  const nlohmann::json suite = {{"name", "slow"},
                                {"defaults", {{"time_limit_s", 1.0}}},
                                {"experiments",
                                 {{{"problems", {"paper-3r"}}, {"methods", {"test-slow-path"}}},
                                  {{"problems", {"long-3r-circles"}}, {"methods", {"ipopt-inf-global:nodes=2000"}}}}}};
  SuiteRunOptions o;
  o.out = (dir_ / "out.json").string();
  std::ostringstream log;
  o.log = &log;
  const SuiteOutcome out = run_suite(load_suite(write("s.json", suite).string()), o);
  ASSERT_EQ(out.ran, 2u) << log.str();
  const nlohmann::json runs = document_to_json(out.document)["runs"];
  for (const auto& r : runs) {
    EXPECT_EQ(r["status"], "time_limit") << r.dump();
    EXPECT_GE(r["wall_s"].get<double>(), 1.0) << r.dump();
  }
  // The slow test method overruns by less than the grace, so it is never killed. Ipopt's set-up
  // (one call that cannot be stopped) can itself outlast the grace on a slow or instrumented
  // build (it did under AddressSanitizer), so whether its cell was killed is not asserted.
  EXPECT_EQ(runs[0]["message"].get<std::string>().find("killed"), std::string::npos) << runs[0].dump();
  // The same slow method without a limit is ok: the status is the limit's doing.
  const nlohmann::json free = {{"name", "free"},
                               {"experiments", {{{"problems", {"paper-3r"}}, {"methods", {"test-slow-path"}}}}}};
  o.out = (dir_ / "free.json").string();
  const SuiteOutcome f = run_suite(load_suite(write("f.json", free).string()), o);
  EXPECT_EQ(document_to_json(f.document)["runs"][0]["status"], "ok") << log.str();
}

TEST_F(SuiteTest, AResultsFileBeingWrittenByAnotherSuiteIsRefused) {
  const nlohmann::json suite = {{"name", "lock"},
                                {"experiments", {{{"problems", {"paper-3r"}}, {"methods", {"hs-pinv"}}}}}};
  const Suite s = load_suite(write("l.json", suite).string());
  SuiteRunOptions o;
  o.out = (dir_ / "out.json").string();
  std::ostringstream log;
  o.log = &log;
  {
    // Another process holds the lock (a second open file description: flock excludes it as it
    // would another process).
    const int fd = open((o.out + ".lock").c_str(), O_CREAT | O_RDWR, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(flock(fd, LOCK_EX), 0);
    EXPECT_THROW(run_suite(s, o), InputError);
    EXPECT_FALSE(fs::exists(o.out));
    close(fd);
  }
  EXPECT_EQ(run_suite(s, o).ran, 1u);  // free again
  EXPECT_FALSE(fs::exists(o.out + ".lock"));
}

TEST_F(SuiteTest, ResumeSkipsFinishedCellsAndRerunRedoesThem) {
  const nlohmann::json suite = {
      {"name", "resume"}, {"experiments", {{{"problems", {"paper-3r"}}, {"methods", {"hs-pinv", "tma:r=[0.2,0.3]"}}}}}};
  const Suite s = load_suite(write("r.json", suite).string());
  SuiteRunOptions o;
  o.out = (dir_ / "out.json").string();
  std::ostringstream log;
  o.log = &log;
  const SuiteOutcome first = run_suite(s, o);
  ASSERT_EQ(first.ran, 3u);
  const std::string written = slurp(o.out);
  const SuiteOutcome again = run_suite(s, o);
  EXPECT_EQ(again.ran, 0u);
  EXPECT_EQ(again.reused, 3u);
  const auto a = nlohmann::json::parse(written)["runs"], b = nlohmann::json::parse(slurp(o.out))["runs"];
  EXPECT_EQ(a, b);  // reused, not re-measured
  // A partial file (as an interruption leaves it) runs only what is missing.
  nlohmann::json partial = nlohmann::json::parse(written);
  partial["runs"].erase(1);
  std::ofstream(o.out) << partial.dump();
  const SuiteOutcome resumed = run_suite(s, o);
  EXPECT_EQ(resumed.ran, 1u);
  EXPECT_EQ(resumed.reused, 2u);
  const auto c = nlohmann::json::parse(slurp(o.out))["runs"];
  ASSERT_EQ(c.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(measured(c[i]), measured(a[i])) << i;  // in cell order
  o.rerun = true;
  EXPECT_EQ(run_suite(s, o).ran, 3u);
  // A file of another program version is not resumed silently.
  nlohmann::json other = nlohmann::json::parse(slurp(o.out));
  other["runs"][0]["program_version"] = "0.0.1+abc";
  std::ofstream(o.out) << other.dump();
  o.rerun = false;
  try {
    run_suite(s, o);
    ADD_FAILURE() << "resumed a file of another version";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/runs/0/program_version");
  }
}

TEST_F(SuiteTest, ParallelJobsGiveTheSameResultsMarkedNotComparable) {
  const nlohmann::json suite = {
      {"name", "par"},
      {"experiments",
       {{{"problems", {"paper-3r", "chain-4-gravity"}}, {"methods", {"hs-pinv", "tma", "weighted-pinv"}}}}}};
  const Suite s = load_suite(write("p.json", suite).string());
  std::ostringstream log;
  SuiteRunOptions serial;
  serial.log = &log;
  SuiteRunOptions parallel = serial;
  parallel.jobs = 3;
  const auto a = document_to_json(run_suite(s, serial).document)["runs"],
             b = document_to_json(run_suite(s, parallel).document)["runs"];
  ASSERT_EQ(a.size(), 6u);
  ASSERT_EQ(b.size(), 6u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(measured(a[i]), measured(b[i])) << i;
    EXPECT_TRUE(a[i]["timing_comparable"].get<bool>());
    EXPECT_FALSE(b[i]["timing_comparable"].get<bool>());
  }
}

TEST_F(SuiteTest, ShardsMergeIntoTheWholeSuite) {
  const nlohmann::json suite = {
      {"name", "shards"},
      {"experiments",
       {{{"problems", {"paper-3r"}}, {"methods", {"hs-pinv", "hs-inertia-pinv", "tma:r=[0.2,0.3,0.4]"}}}}}};
  const Suite s = load_suite(write("s.json", suite).string());
  std::ostringstream log;
  std::vector<std::string> files;
  for (std::size_t i = 1; i <= 3; ++i) {
    SuiteRunOptions o;
    o.log = &log;
    o.shard = {i, 3};
    o.out = (dir_ / ("shard" + std::to_string(i) + ".json")).string();
    run_suite(s, o);
    files.push_back(o.out);
  }
  SuiteRunOptions whole;
  whole.log = &log;
  const auto all = document_to_json(run_suite(s, whole).document)["runs"];
  files.push_back(files[0]);  // a shard given twice: its cells are kept once
  // With the events beside each shard's file read back, to compare them too.
  const nlohmann::json merged = document_to_json(merge_results(files, /*with_detail=*/true));
  ASSERT_EQ(merged["runs"].size(), all.size());
  EXPECT_EQ(merged["duplicates_dropped"], 2);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(measured(merged["runs"][i]), measured(all[i])) << i;
    EXPECT_TRUE(merged["runs"][i].contains("provenance"));
  }
  // Files of different program versions are refused, naming the file and the run.
  nlohmann::json other = nlohmann::json::parse(slurp(files[1]));
  other["runs"][0]["program_version"] = "9.9.9+0000";
  std::ofstream(dir_ / "other.json") << other.dump();
  try {
    merge_results({files[0], (dir_ / "other.json").string()});
    ADD_FAILURE() << "merged two program versions";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir_ / "other.json").string());
    EXPECT_EQ(e.pointer(), "/runs/0");
  }
}

// The command line: --dry-run lists cells, a finished cell is listed as done, an interrupted suite
// keeps its finished cells and the same command resumes it.
TEST_F(SuiteTest, CommandLineDryRunInterruptAndResume) {
  const nlohmann::json suite = {{"name", "cli"},
                                {"experiments",
                                 {{{"problems", {"paper-3r"}}, {"methods", {"hs-pinv"}}},
                                  {{"problems", {"long-3r-circles"}}, {"methods", {"ipopt-inf-local"}}}}}};
  const fs::path sf = write("cli.json", suite), out = dir_ / "out.json";
  const auto dry = testing::rrbench("suite " + sf.string() + " --dry-run --out " + out.string());
  ASSERT_EQ(dry.status, 0) << dry.text;
  EXPECT_NE(dry.text.find("2 to run, 0 already in"), std::string::npos) << dry.text;
  EXPECT_NE(dry.text.find("paper-3r  hs-pinv"), std::string::npos) << dry.text;
  EXPECT_FALSE(fs::exists(out));

  const std::string cmd = std::string(RRB_RRBENCH) + " suite " + sf.string() + " --out " + out.string();
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", ("exec " + cmd + " >/dev/null 2>&1").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the first cell to be on disk, then interrupt the second (ipopt-inf-local on the 10 s path).
  bool first_written = false;
  for (int i = 0; i < 600 && !first_written; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (fs::exists(out)) {
      const auto j = nlohmann::json::parse(slurp(out), nullptr, false);
      first_written = !j.is_discarded() && j["runs"].size() == 1;
    }
  }
  ASSERT_TRUE(first_written);
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130);
  const auto kept = nlohmann::json::parse(slurp(out));
  ASSERT_EQ(kept["runs"].size(), 1u);
  EXPECT_EQ(kept["runs"][0]["label"], "hs-pinv");
  const auto dry2 = testing::rrbench("suite " + sf.string() + " --dry-run --out " + out.string());
  EXPECT_NE(dry2.text.find("1 to run, 1 already in"), std::string::npos) << dry2.text;
  EXPECT_NE(dry2.text.find("done  #0"), std::string::npos) << dry2.text;
  // No temporary result is left behind by the killed cell.
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_EQ(e.path().filename().string().find("rrbench-" + std::to_string(pid) + "-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace rrb
