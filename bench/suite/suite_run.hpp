// Running a suite's cells, each in its own child process with a wall-clock limit, resuming from the
// results file, in parallel or as one shard of many; and merging shards.
#pragma once

#include <atomic>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/record/run_record.hpp"
#include "bench/run/child_run.hpp"
#include "bench/suite/suite.hpp"

namespace rrb {

struct SuiteRunOptions {
  std::string out;            // results file, rewritten atomically after every cell; empty: none
  int jobs = 1;               // cells at once; above 1 the timings are marked not comparable
  bool rerun = false;         // run cells even when the results file has them
  bool retry_failed = false;  // run again the cells the file has with a status other than ok
  Shard shard;                // the slice of cells to run
  bool progress_bar = false;  // redraw one status line (a terminal); otherwise one line per finished cell
  // A cell longer than its limit is killed after this grace (s, at least 1 s): the limit itself is
  // given to the rollout or the whole-path method, which stops cleanly and reports what it measured
  // (and a whole-path solve that overruns it anyway is recorded time_limit).
  double kill_grace_fraction = kDefaultKillGraceFraction;
  const std::atomic<bool>* stop = nullptr;  // polled; when true, cells in flight are abandoned
  std::ostream* log = nullptr;              // progress and notes (default std::cerr)
};

struct SuiteOutcome {
  ResultsDocument document;  // every run of the results file, this shard's cells in cell order
  std::size_t selected = 0;  // cells in the shard
  std::size_t ran = 0, reused = 0, failed = 0;
  bool interrupted = false;
};

// The cells of `suite` in `shard` that a run would start, and those the results file already has.
struct SuitePlan {
  std::vector<const SuiteCell*> to_run, done;
  std::vector<RunRecord> kept_runs;  // runs of the file reused or kept as they are
};
SuitePlan plan_suite(const Suite& suite, const SuiteRunOptions& options);

SuiteOutcome run_suite(const Suite& suite, const SuiteRunOptions& options);

// Joins results files (shards of one suite, or several suites) into one document: every run keeps
// its own provenance; a cell present twice is kept once (the first); files of different program
// versions are refused (InputError naming the file and run). with_detail loads each run's series and events.
ResultsDocument merge_results(const std::vector<std::string>& files, bool with_detail = false);

}  // namespace rrb
