// The shared open-loop rollout: integrates a local method with classic RK4 at the problem's dt,
// evaluating the method at every stage, never stepping across a path breakpoint (methods.md,
// Integration), and records the per-node measures.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/problem.hpp"
#include "solvers/method.hpp"

namespace rrb {

struct RolloutOptions {
  bool record_series = false;  // keep q, qd, qdd, tau, ... at every node
  double time_limit_s = 0.0;   // wall-clock limit of the rollout; 0 means none
  // A run whose peak |tau'| exceeds this has diverged (an unstable self-motion, a near-singular
  // system): it stops with status solver_error rather than carry torques of 1e100 to the results.
  double divergence_limit = 1e6;
  // Polled once a step; when it reads true the rollout stops (RunRecord::interrupted).
  const std::atomic<bool>* stop = nullptr;
};

// Per-node series. Node k is time t[k]; the last node is the end of the run.
// Matrices hold one column per node (n rows; x has 2).
struct Series {
  std::vector<double> t, eps, beta, path_error;
  Eigen::MatrixXd q, qd, qdd, tau, tau_norm;
  Matrix2Xd x;
};

struct TimingSummary {
  double median_us = 0.0, p95_us = 0.0, max_us = 0.0;
};

struct RunSummary {
  double eps_mean = 0.0, eps_max = 0.0, beta_mean = 0.0, beta_max = 0.0;
  double tau_norm_peak = 0.0;  // max over nodes and joints of |tau'|
  double path_error_max = 0.0, path_error_rms = 0.0;  // m
  int steps = 0;               // integration steps taken
  int nodes = 0;               // nodes measured (steps + 1 for a finished run)
  int limit_violations = 0;    // nodes where some |tau'| > 1
  TimingSummary time_per_step;  // method time of one step (begin_step + 4 stages, model included)
  double runner_overhead_per_step_us = 0.0;  // median rollout time per step outside the method
  double setup_s = 0.0;        // method construction and reset
  double time_total_s = 0.0;   // the whole rollout, wall clock
};

struct RunRecord {
  bool interrupted = false;      // stopped by RolloutOptions::stop: not a result
  bool whole_path = false;       // a whole-path method's trajectory, measured at its own times
  double time_per_path_s = 0.0;  // whole path: the solve's wall-clock time
  Status status = Status::ok;
  std::string message;
  RunSummary summary;
  EventLog events;
  nlohmann::json counters = nlohmann::json::object();
  Series series;  // filled only with RolloutOptions::record_series
  std::vector<double> step_time_us;  // method time of every step
};

// The node times: the grid k dt, every breakpoint of the path inside (0, duration), and duration.
std::vector<double> rollout_nodes(const Problem& p);

// Runs `method` (already reset) from the problem's start state to its end.
RunRecord rollout(const Problem& p, LocalMethod& method, const RolloutOptions& options);

// Measures a whole-path method's trajectory at its own times, as the rollout measures its nodes:
// x from f(q), X_des from the path (the piece of each time's right side, the last piece at the end).
// Steps are the trajectory's intervals. Timing fields are left to the caller.
RunRecord measure_trajectory(const Problem& p, const Trajectory& traj, bool record_series);

// Timing statistics of a sample of per-step times.
TimingSummary summarise_times(std::vector<double> us);

}  // namespace rrb
