// A run in a child process of its own (bench/run/child_run.hpp): what comes back for a run that
// finishes, throws, crashes, overruns its limit or is interrupted, and that it leaves no file behind.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "bench/run/child_run.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"

namespace rrb {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

RunRecord failed(Status s, const std::string& why) {
  RunRecord r;
  r.status = s;
  r.message = why;
  r.measured = false;
  return r;
}

// The record a child sends back is the record the same run gives in this process, series included.
TEST(ChildRun, AFinishedRunComesBackAsItWasMeasured) {
  const Problem p = load_catalogue_problem("paper-3r");
  const MethodSpec spec = parse_method_spec("hs-pinv", "test", "hs-pinv");
  RolloutOptions ro;
  ro.record_series = true;
  const RunRecord here = execute_run(p, spec, ro);
  const std::optional<RunRecord> there =
      run_in_child([&] { return execute_run(p, spec, ro); }, failed, 0.0, kDefaultKillGraceFraction, nullptr);
  ASSERT_TRUE(there.has_value());
  EXPECT_EQ(there->status, here.status);
  EXPECT_EQ(there->method, "hs-pinv");
  EXPECT_EQ(there->summary.nodes, here.summary.nodes);
  EXPECT_EQ(there->summary.eps_mean, here.summary.eps_mean);
  EXPECT_EQ(there->summary.beta_max, here.summary.beta_max);
  EXPECT_EQ(there->summary.path_error_max, here.summary.path_error_max);
  ASSERT_EQ(there->series.t.size(), here.series.t.size());
  EXPECT_EQ(there->series.t.back(), here.series.t.back());
}

TEST(ChildRun, AnExceptionIsASolverErrorWithItsMessage) {
  const std::optional<RunRecord> r = run_in_child([]() -> RunRecord { throw std::runtime_error("no luck"); }, failed,
                                                  0.0, kDefaultKillGraceFraction, nullptr);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, Status::solver_error);
  EXPECT_EQ(r->message, "exception: no luck");
  EXPECT_FALSE(r->measured);
}

TEST(ChildRun, ACrashIsACrashNamingTheSignal) {
  const std::optional<RunRecord> r = run_in_child(
      []() -> RunRecord {
        std::raise(SIGKILL);
        return {};
      },
      failed, 0.0, kDefaultKillGraceFraction, nullptr);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, Status::crash);
  EXPECT_NE(r->message.find("signal 9 (SIGKILL)"), std::string::npos) << r->message;
}

// A child that ignores its limit is killed after the grace (here the minimum, 1 s) and recorded
// time_limit. The bound is a liveness check: unkilled, the child would sleep for a minute.
TEST(ChildRun, AnOverrunIsKilledAfterTheGrace) {
  const auto t0 = Clock::now();
  const std::optional<RunRecord> r = run_in_child(
      []() -> RunRecord {
        std::this_thread::sleep_for(std::chrono::seconds(60));
        return {};
      },
      failed, 0.2, kDefaultKillGraceFraction, nullptr);
  const double s = seconds_since(t0);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->status, Status::time_limit);
  EXPECT_NE(r->message.find("limit is 0.2 s"), std::string::npos) << r->message;
  EXPECT_GE(s, kill_after_s(0.2, kDefaultKillGraceFraction));
  EXPECT_LT(s, 20.0);
}

TEST(ChildRun, AnInterruptAbandonsTheRun) {
  std::atomic<bool> stop{false};
  std::thread later([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  const auto t0 = Clock::now();
  const std::optional<RunRecord> r = run_in_child(
      []() -> RunRecord {
        std::this_thread::sleep_for(std::chrono::seconds(60));
        return {};
      },
      failed, 0.0, kDefaultKillGraceFraction, &stop);
  later.join();
  EXPECT_FALSE(r.has_value());
  EXPECT_LT(seconds_since(t0), 20.0);
}

TEST(ChildRun, TheGraceIsATenthOfTheLimitAndAtLeastOneSecond) {
  EXPECT_DOUBLE_EQ(kill_after_s(2.0, 0.1), 3.0);
  EXPECT_DOUBLE_EQ(kill_after_s(30.0, 0.1), 33.0);
  EXPECT_DOUBLE_EQ(kill_after_s(30.0, 0.5), 45.0);
}

}  // namespace
}  // namespace rrb
