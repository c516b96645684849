// A run in a child process of its own: the parent can stop it at any moment, whatever call it is in
// (a whole-path solver's set-up cannot be interrupted from inside), and a crash takes only the child.
// Suites run every cell this way; `rrbench run` runs this way when it has a time limit.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "bench/record/run_record.hpp"

namespace rrb {

// Wall-clock seconds since t0 (steady clock): the child runner's and the suite runner's clock.
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A private folder (mkdtemp, under the system's temporary folder) for children's result files,
// removed with everything in it.
struct PrivateFolder {
  std::filesystem::path path;
  PrivateFolder();
  ~PrivateFolder();
  PrivateFolder(const PrivateFolder&) = delete;
  PrivateFolder& operator=(const PrivateFolder&) = delete;
};

// Starts `work` in a forked child, which writes the record it returns as JSON to `result_file` and
// exits (status 0; 4 when `work` threw, with the exception's message in the file instead). The
// child ignores SIGINT and SIGTERM (the parent decides when it stops) and dies with the parent.
// Returns the child's pid; throws std::runtime_error if fork fails.
pid_t start_child_run(const std::function<RunRecord()>& work, const std::string& result_file);

// What a finished child left, read from `result_file` (which is then removed): its record, or why
// there is none as a status (crash, or solver_error for an exception in the child) and a message.
struct ChildResult {
  std::optional<RunRecord> run;
  Status status = Status::crash;
  std::string message;
};
ChildResult collect_child_run(const std::string& result_file, int wait_status);

// When a child that overruns its time limit is killed: the limit, plus a grace of
// max(1 s, fraction x limit) in which a method that checks its clock stops by itself and reports
// what it measured.
double kill_after_s(double time_limit_s, double grace_fraction);
inline constexpr double kDefaultKillGraceFraction = 0.1;

// Runs `work` in a child and waits for it, polling `stop` (when it turns true the child is killed and
// nullopt returned: an interrupted run is not a result). A child still running kill_after_s(limit)
// after it started is killed and recorded `time_limit` through `failed` (which makes the record of a
// run that measured nothing, from a status and a message); so is one that crashed or threw.
std::optional<RunRecord> run_in_child(const std::function<RunRecord()>& work,
                                      const std::function<RunRecord(Status, const std::string&)>& failed,
                                      double time_limit_s, double grace_fraction, const std::atomic<bool>* stop);

}  // namespace rrb
