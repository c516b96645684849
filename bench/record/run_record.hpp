// The record of one run: what ran on what (problem, method, options), how it ended (status,
// message), what it measured (summary, counters, events, per-node series) and where (cell of a
// suite, program version, provenance). Every layer of bench/ works on this type; the results file
// format is bench/record/results_io.hpp, the only place that turns it into JSON and back.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/record/optimum_gap.hpp"
#include "solvers/method.hpp"

namespace rrb {

// Per-node series. Node k is time t[k]; the last node is the end of the run. Matrices hold one
// column per node (n rows; x has one row per task coordinate).
struct Series {
  std::vector<double> t, eps, beta, path_error;
  std::vector<double> orientation_error;  // rad, pose tasks only (empty otherwise)
  Eigen::MatrixXd q, qd, qdd, tau, tau_norm;
  Eigen::MatrixXd x;
  Eigen::VectorXd q_min, q_max;  // the joints' position ranges (+-inf: none); empty for a robot without
  bool empty() const { return t.empty(); }
};

struct TimingSummary {
  double median_us = 0.0, p95_us = 0.0, max_us = 0.0;
};

struct RunSummary {
  double eps_mean = 0.0, eps_max = 0.0, beta_mean = 0.0, beta_max = 0.0;
  double tau_norm_peak = 0.0;                         // max over nodes and joints of |tau'|
  double tau_norm_sq_integral = 0.0;                  // s: integral over time of |tau'|^2 (trapezoidal, over the nodes)
  double path_error_max = 0.0, path_error_rms = 0.0;  // m
  double orientation_error_max = 0.0;                 // rad: angle of R_des^T R (0 unless a pose task)
  double orientation_error_rms = 0.0;                 // rad
  int steps = 0;                                      // integration steps taken
  int nodes = 0;                                      // nodes measured (steps + 1 for a finished run)
  int limit_violations = 0;                           // nodes where some |tau'| > 1
  int joint_limit_nodes = 0;                          // nodes where some q_i is outside [q_min_i, q_max_i]
  double joint_limit_excursion_max = 0.0;             // rad or m: largest distance of a q_i beyond its range
                                                      // (both 0 for a robot without ranges: a planar chain)
  TimingSummary time_per_step;                        // method time of one step (begin_step + 4 stages, model included)
  double runner_overhead_per_step_us = 0.0;           // median rollout time per step outside the method
  double setup_s = 0.0;                               // method construction and reset
  double time_per_path_s = 0.0;                       // whole path: the solve's wall-clock time
  double time_total_s = 0.0;                          // the whole rollout or solve, wall clock
};

enum class RunKind { local, whole_path, unknown };  // unknown: a suite cell that measured nothing

std::string_view to_string(RunKind k);

// The suite cell a run belongs to (bench/suite/suite.hpp).
struct CellInfo {
  std::string key;    // 64 lower-case hex digits: SHA-256 of the cell's identity
  std::string suite;  // the suite's name
  std::size_t index = 0;
  bool series = false;
  double time_limit_s = 0.0;
};

struct RunRecord {
  // What ran on what.
  std::string problem, problem_sha256;
  int dof = 0;
  std::string task;    // task_name() of the problem's task; empty in files before schema 6
  std::string method;  // registered name
  std::string label;   // as the user wrote it, e.g. "tma:r=0.3"
  RunKind kind = RunKind::local;
  nlohmann::json options = nlohmann::json::object();  // every option value, defaults included
  int repeat = 1;

  // How it ended and what it measured.
  Status status = Status::ok;
  std::string message;
  bool measured = true;  // false: the run produced no measurement (a crashed or killed cell); summary is empty
  RunSummary summary;
  OptimumGap gap;  // to the problem's whole-path optima, when the runs beside it have them (optimum_gap.hpp)
  nlohmann::json counters = nlohmann::json::object();
  EventLog events;                    // empty when there were none (or they are stored and not loaded)
  std::string events_id;              // set when the events are stored beside the results file
  Series series;                      // empty unless recorded (or not loaded)
  std::string series_id;              // set when the series is stored beside the results file
  nlohmann::json start_optimisation;  // null unless --optimise-start

  // Where and how.
  std::optional<CellInfo> cell;   // set for a run of a suite
  std::string program_version;    // "VERSION+COMMIT" of the program that ran it
  nlohmann::json provenance;      // null: the document's
  double wall_s = 0.0;            // a suite cell's wall-clock time
  int jobs = 1;                   // cells at once when it ran
  bool timing_comparable = true;  // false when it ran beside other cells

  // Only while running (not in the results file).
  bool interrupted = false;          // stopped by RolloutOptions::stop: not a result
  std::vector<double> step_time_us;  // method time of every step
};

// A results file: the runs and where the file came from.
struct ResultsDocument {
  int schema_version = 0;
  nlohmann::json provenance;  // of the program that wrote the file
  std::vector<RunRecord> runs;
  nlohmann::json suite;                // a suite's file: {name, file, sha256, cells, shard}
  int jobs = 0;                        // a suite's file: cells at once (0: not recorded)
  nlohmann::json merged_from;          // a merged file: each input's name, run count and suite
  std::size_t duplicates_dropped = 0;  // a merged file: cells given twice, kept once
};

}  // namespace rrb
