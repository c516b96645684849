// The shared open-loop rollout: integrates a local method with classic RK4 at the problem's dt,
// evaluating the method at every stage, never stepping across a path breakpoint (docs/methods.md,
// Integration), and records the per-node measures.
#pragma once

#include <atomic>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/record/run_record.hpp"
#include "problems/problem.hpp"
#include "solvers/method.hpp"

namespace rrb {

struct RolloutOptions {
  bool record_series = false;  // keep q, qd, qdd, tau, ... at every node
  double time_limit_s = 0.0;   // wall-clock limit of the rollout; 0 means none
  // A run whose peak |tau'| exceeds this has diverged (an unstable self-motion, a near-singular
  // system): it stops with status diverged rather than carry torques of 1e100 to the results. So
  // does a run whose state runs away (the model overflows at a stage, or q, q_dot become non-finite).
  double divergence_limit = 1e6;
  // Polled once a step; when it reads true the rollout stops (RunRecord::interrupted).
  const std::atomic<bool>* stop = nullptr;
};

// The node times: the grid k dt, every breakpoint of the path inside (0, duration), and duration.
std::vector<double> rollout_nodes(const Problem& p);

// Runs `method` (already reset) from the problem's start state to its end. The record holds the
// measurements (status, summary, events, counters, series, step times); who ran what is the
// caller's to fill (bench/run/runner.hpp).
RunRecord rollout(const Problem& p, LocalMethod& method, const RolloutOptions& options);

// Measures a whole-path method's trajectory at its own times, as the rollout measures its nodes:
// x from f(q), X_des from the path (the piece of each time's right side, the last piece at the end).
// Steps are the trajectory's intervals. Timing fields are left to the caller.
RunRecord measure_trajectory(const Problem& p, const Trajectory& traj, bool record_series);

// Timing statistics of a sample of per-step times.
TimingSummary summarise_times(std::vector<double> us);

}  // namespace rrb
