#include "bench/run/runner.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "bench/record/provenance.hpp"
#include "solvers/method.hpp"

namespace rrb {

Trajectory trajectory_of(const Series& s) {
  Trajectory t;
  t.t = s.t;
  t.q = s.q;
  t.qd = s.qd;
  t.qdd = s.qdd;
  t.tau = s.tau;
  return t;
}

RunRecord run_local(const Problem& p, const MethodSpec& spec, const RolloutOptions& options) {
  MadeMethod m = make_method(spec);
  if (!m.method) throw std::invalid_argument(spec.method + " is not a local method");
  m.method->reset(p);
  return rollout(p, *m.method, options);
}

namespace {

// A whole-path method: solve (timed), then measure the trajectory like a rollout. The method gets
// the run's stop flag and time limit; a solve that overruns the limit anyway is not ok, and one
// stopped by the flag is interrupted, as a rollout would be.
RunRecord run_whole_path(const Problem& p, PathMethod& method, const RolloutOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PathContext context;
  context.stop = options.stop;
  context.time_limit_s = options.time_limit_s;
  context.rollout_local = [&p, &options, t0](const std::string& text) {
    const MethodSpec spec = parse_method_spec(text, "whole-path method", "its initialising method " + text);
    if (!make_method(spec).method) return Trajectory{};
    RolloutOptions o;
    o.record_series = true;
    o.stop = options.stop;
    if (options.time_limit_s > 0.0)  // what is left of the run's limit (0 would mean none)
      o.time_limit_s = std::max(1e-9, options.time_limit_s - std::chrono::duration<double>(Clock::now() - t0).count());
    const RunRecord r = run_local(p, spec, o);
    return r.status == Status::ok && !r.interrupted ? trajectory_of(r.series) : Trajectory{};
  };
  PathResult pr = method.solve(p, context);
  const double solve_s = std::chrono::duration<double>(Clock::now() - t0).count();
  RunRecord r = measure_trajectory(p, pr.trajectory, options.record_series);
  if (pr.status != Status::ok || r.status == Status::ok) {
    r.status = pr.status;
    r.message = pr.message;
  }
  if (options.time_limit_s > 0.0 && solve_s > options.time_limit_s && r.status != Status::time_limit) {
    r.status = Status::time_limit;
    r.message = "the run's time limit of " + format_number(options.time_limit_s) + " s was reached (the solve took " +
                format_number(solve_s) + " s" + (pr.message.empty() ? "" : "; " + pr.message) + ")";
  }
  r.interrupted = options.stop && options.stop->load();
  r.kind = RunKind::whole_path;
  r.summary.time_per_path_s = solve_s;
  r.events = std::move(pr.events);
  r.counters = std::move(pr.counters);
  r.summary.time_total_s = solve_s;
  // Per step: the solve's time spread over the trajectory's intervals, for the same table column.
  const double per_step = r.summary.steps > 0 ? solve_s * 1e6 / r.summary.steps : 0.0;
  r.step_time_us.assign(static_cast<std::size_t>(std::max(1, r.summary.steps)), per_step);
  return r;
}

}  // namespace

RunRecord execute_run(const Problem& p, const MethodSpec& spec, const RolloutOptions& options, int repeat) {
  using Clock = std::chrono::steady_clock;
  RunRecord first;
  nlohmann::json option_values;
  std::vector<double> pooled;
  for (int rep = 0; rep < repeat; ++rep) {
    const auto t0 = Clock::now();
    MadeMethod made = make_method(spec);
    if (made.method) made.method->reset(p);
    const double setup = std::chrono::duration<double>(Clock::now() - t0).count();
    RolloutOptions o = options;
    o.record_series = options.record_series && rep == 0;
    RunRecord r = made.method ? rollout(p, *made.method, o) : run_whole_path(p, *made.path_method, o);
    r.summary.setup_s = setup;
    pooled.insert(pooled.end(), r.step_time_us.begin(), r.step_time_us.end());
    const bool interrupted = r.interrupted;
    if (rep == 0) {
      first = std::move(r);
      option_values = std::move(made.options);
    }
    if (interrupted) {  // any repetition cut short: the run as a whole is
      first.interrupted = true;
      break;
    }
  }
  first.summary.time_per_step = summarise_times(pooled);
  first.problem = p.name;
  first.problem_sha256 = p.sha256;
  first.dof = p.robot.dof();
  first.task = task_name(p.task);
  first.method = spec.method;
  first.label = spec.label;
  first.options = std::move(option_values);
  first.repeat = repeat;
  first.program_version = program_version();
  return first;
}

RunRecord unmeasured_run(const Problem& p, const MethodSpec& spec, int repeat, Status status,
                         const std::string& message) {
  RunRecord r;
  r.problem = p.name;
  r.problem_sha256 = p.sha256;
  r.dof = p.robot.dof();
  r.task = task_name(p.task);
  r.method = spec.method;
  r.label = spec.label;
  r.options = make_method(spec).options;
  r.repeat = repeat;
  r.program_version = program_version();
  r.kind = RunKind::unknown;
  r.status = status;
  r.message = message;
  r.measured = false;
  return r;
}

}  // namespace rrb
