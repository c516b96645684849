#include "bench/run/rollout.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "problems/load_measures.hpp"
#include "problems/path/orientation.hpp"

namespace rrb {
namespace {

using Clock = std::chrono::steady_clock;

double micros(Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count(); }

bool finite(const Eigen::Ref<const VectorXd>& v) { return v.allFinite(); }

// The per-node measures of a run, shared by the rollout and by whole-path trajectories.
class NodeMeter {
 public:
  NodeMeter(const Problem& p, std::size_t max_nodes, bool series, RunRecord& rec)
      : p_(p),
        series_(series),
        rec_(rec),
        tau_norm_(p.robot.dof()),
        ranges_(p.robot.has_position_limits()),
        oriented_(p.task == TaskKind::pose) {
    if (!series) return;
    const auto N = static_cast<Eigen::Index>(max_nodes);
    const int n = p.robot.dof();
    Series& ser = rec.series;
    for (auto* v : {&ser.t, &ser.eps, &ser.beta, &ser.path_error}) v->reserve(max_nodes);
    if (oriented_) ser.orientation_error.reserve(max_nodes);
    for (auto* m : {&ser.q, &ser.qd, &ser.qdd, &ser.tau, &ser.tau_norm}) m->resize(n, N);
    ser.x.resize(p.robot.point_dim(), N);  // the tip point
    if (ranges_) {
      ser.q_min = p.robot.q_min();
      ser.q_max = p.robot.q_max();
    }
  }
  // tau'(tau) and its peak, in the meter's buffer.
  double peak(const VectorXd& tau) {
    normalised_torque(p_.robot, tau, tau_norm_);
    return tau_norm_.cwiseAbs().maxCoeff();
  }
  // R: the tip rotation; des: the path at t (its orientation read for a pose task only).
  void add(double t, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd, const VectorXd& tau,
           const PointVector& x, const Eigen::Matrix3d& R, const PathPoint& des) {
    RunSummary& sum = rec_.summary;
    const double pk = peak(tau);
    const double eps = load_mean(tau_norm_), beta = load_deviation(tau_norm_);
    const double err = (x - des.x).norm();
    const double rot_err = oriented_ ? rotation_angle_between(des.R, R) : 0.0;
    rot2_sum_ += rot_err * rot_err;
    sum.orientation_error_max = std::max(sum.orientation_error_max, rot_err);
    // The integral of |tau'|^2 over time, by the trapezoidal rule over the nodes measured.
    const double sq = tau_norm_.squaredNorm();
    if (sum.nodes > 0) sum.tau_norm_sq_integral += 0.5 * (t - t_prev_) * (sq + sq_prev_);
    t_prev_ = t;
    sq_prev_ = sq;
    eps_sum_ += eps;
    beta_sum_ += beta;
    err2_sum_ += err * err;
    sum.eps_max = std::max(sum.eps_max, eps);
    sum.beta_max = std::max(sum.beta_max, beta);
    sum.tau_norm_peak = std::max(sum.tau_norm_peak, pk);
    sum.path_error_max = std::max(sum.path_error_max, err);
    if (pk > 1.0) ++sum.limit_violations;
    if (ranges_) {
      // How far q lies outside its range (a continuous joint's +-inf bounds never count).
      const double excursion = std::max((p_.robot.q_min() - q).maxCoeff(), (q - p_.robot.q_max()).maxCoeff());
      if (excursion > 0.0) {
        ++sum.joint_limit_nodes;
        sum.joint_limit_excursion_max = std::max(sum.joint_limit_excursion_max, excursion);
      }
    }
    if (series_) {
      Series& ser = rec_.series;
      const Eigen::Index c = sum.nodes;
      ser.t.push_back(t);
      ser.eps.push_back(eps);
      ser.beta.push_back(beta);
      ser.path_error.push_back(err);
      if (oriented_) ser.orientation_error.push_back(rot_err);
      ser.q.col(c) = q;
      ser.qd.col(c) = qd;
      ser.qdd.col(c) = qdd;
      ser.tau.col(c) = tau;
      ser.tau_norm.col(c) = tau_norm_;
      ser.x.col(c) = x;
    }
    ++sum.nodes;
  }
  void finish() {
    RunSummary& sum = rec_.summary;
    if (sum.nodes > 0) {
      sum.eps_mean = eps_sum_ / sum.nodes;
      sum.beta_mean = beta_sum_ / sum.nodes;
      sum.path_error_rms = std::sqrt(err2_sum_ / sum.nodes);
      sum.orientation_error_rms = std::sqrt(rot2_sum_ / sum.nodes);
    }
    if (series_) {
      Series& ser = rec_.series;
      const int n = p_.robot.dof();
      for (auto* m : {&ser.q, &ser.qd, &ser.qdd, &ser.tau, &ser.tau_norm}) m->conservativeResize(n, sum.nodes);
      ser.x.conservativeResize(p_.robot.point_dim(), sum.nodes);
    }
  }

 private:
  const Problem& p_;
  bool series_;
  RunRecord& rec_;
  VectorXd tau_norm_;
  bool ranges_;    // the robot has joint position ranges (a spatial arm; a planar chain has none)
  bool oriented_;  // a pose task: the orientation error is measured
  double eps_sum_ = 0.0, beta_sum_ = 0.0, err2_sum_ = 0.0, rot2_sum_ = 0.0;
  double t_prev_ = 0.0, sq_prev_ = 0.0;  // the last node's time and |tau'|^2
};

}  // namespace

std::vector<double> rollout_nodes(const Problem& p) {
  // Grid points closer than this fraction of dt to a breakpoint give way to the breakpoint, so no
  // step is a sliver of rounding size.
  constexpr double kMerge = 1e-6;
  const double T = p.duration, dt = p.dt;
  std::vector<double> breaks;
  for (double b : p.path->breaks())
    if (b > kMerge * dt && b < T - kMerge * dt) breaks.push_back(b);
  std::vector<double> nodes;
  const auto steps = static_cast<long>(std::ceil(T / dt - kMerge));
  nodes.reserve(static_cast<std::size_t>(steps) + breaks.size() + 1);  // one allocation, whatever the length
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    const bool near_break =
        std::any_of(breaks.begin(), breaks.end(), [&](double b) { return std::abs(b - t) < kMerge * dt; });
    if (!near_break) nodes.push_back(t);
  }
  nodes.insert(nodes.end(), breaks.begin(), breaks.end());
  nodes.push_back(T);
  std::sort(nodes.begin(), nodes.end());
  return nodes;
}

TimingSummary summarise_times(std::vector<double> us) {
  TimingSummary s;
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  const auto at = [&](double f) {
    return us[static_cast<std::size_t>(
        std::min<double>(static_cast<double>(us.size() - 1), std::floor(f * static_cast<double>(us.size()))))];
  };
  s.median_us = at(0.5);
  s.p95_us = at(0.95);
  s.max_us = us.back();
  return s;
}

RunRecord measure_trajectory(const Problem& p, const Trajectory& traj, bool record_series) {
  RunRecord rec;
  NodeMeter meter(p, traj.t.size(), record_series, rec);
  RobotWorkspace ws(p.robot);
  PointVector x;
  Eigen::Matrix3d R;
  for (std::size_t k = 0; k < traj.t.size(); ++k) {
    const auto c = static_cast<Eigen::Index>(k);
    const VectorXd q = traj.q.col(c), qd = traj.qd.col(c), qdd = traj.qdd.col(c), tau = traj.tau.col(c);
    if (!(q.allFinite() && qd.allFinite() && qdd.allFinite() && tau.allFinite())) {
      rec.status = Status::solver_error;
      rec.message = "t = " + format_number(traj.t[k]) + " s: the trajectory holds a non-finite value";
      break;
    }
    tip_point(p.robot, q, ws, x, &R);
    meter.add(traj.t[k], q, qd, qdd, tau, x, R, p.path->eval(traj.t[k]));
  }
  meter.finish();
  rec.summary.steps = std::max(0, rec.summary.nodes - 1);
  return rec;
}

RunRecord rollout(const Problem& p, LocalMethod& method, const RolloutOptions& options) {
  const Clock::time_point run_start = Clock::now();
  const int n = p.robot.dof();
  const std::vector<double> nodes = rollout_nodes(p);
  const int steps = static_cast<int>(nodes.size()) - 1;

  RunRecord rec;
  RobotWorkspace ws(p.robot);
  StageData s(p);
  VectorXd q = p.q0, qd = p.qd0;
  VectorXd a1(n), a2(n), a3(n), a4(n), tau(n), tau_stage(n), qs(n), qds(n);
  rec.step_time_us.reserve(static_cast<std::size_t>(steps));
  std::vector<double> overhead_us;
  overhead_us.reserve(static_cast<std::size_t>(steps));
  RunSummary& sum = rec.summary;
  NodeMeter meter(p, nodes.size(), options.record_series, rec);
  // Measures at a node from the first-stage values in s, a1 and tau.
  auto record_node = [&](double t) { meter.add(t, s.q, s.qd, a1, tau, s.x, s.R, s.des); };
  auto fail = [&](const StepResult& r, double t) {
    rec.status = r.status;
    rec.message = "t = " + format_number(t) + " s: " + r.message;
  };
  // One stage: model, then method. Returns false (after recording the failure) when it fails.
  double method_us = 0.0;
  auto stage = [&](double t, int piece, const VectorXd& qq, const VectorXd& qqd, VectorXd& acc, VectorXd& torque,
                   bool first) {
    const auto t0 = Clock::now();
    evaluate_stage(p, t, piece, qq, qqd, ws, s);
    StepResult r;
    // A stage state so large that the model overflows (h and J_dot q_dot grow as q_dot^2) has run
    // away: the method is not asked, and the run has diverged.
    if (!(finite(s.h) && finite(s.b)))
      r = StepResult::failure(Status::diverged,
                              "the model became non-finite at the state reached: the integration diverged");
    if (first && r.ok()) r = method.begin_step(s, rec.events);
    if (r.ok()) r = method.evaluate(s, acc, torque);
    method_us += micros(Clock::now() - t0);
    if (r.ok() && !(finite(acc) && finite(torque)))
      r = StepResult::failure(Status::solver_error, "the method returned a non-finite q_ddot or tau");
    if (!r.ok()) fail(r, t);
    return r.ok();
  };

  bool ok = true;
  for (int k = 0; k < steps && ok; ++k) {
    const auto step_start = Clock::now();
    method_us = 0.0;
    const double t0 = nodes[k], h = nodes[k + 1] - t0;
    const int piece = p.path->piece_at(t0 + 0.5 * h);
    // Classic RK4 on (q, q_dot); q_new = q + h qd + h^2/6 (a1 + a2 + a3).
    ok = stage(t0, piece, q, qd, a1, tau, true);
    if (!ok) break;
    if (const double peak = meter.peak(tau); peak > options.divergence_limit) {
      // The diverged node is not recorded: the summary describes the run up to it.
      fail(StepResult::failure(Status::diverged, "the torques diverged: max |tau'| = " + format_number(peak) + " > " +
                                                     format_number(options.divergence_limit)),
           t0);
      ok = false;
      break;
    }
    record_node(t0);
    qs = q + 0.5 * h * qd;
    qds = qd + 0.5 * h * a1;
    ok = stage(t0 + 0.5 * h, piece, qs, qds, a2, tau_stage, false);
    if (ok) {
      qs = q + 0.5 * h * qds;
      qds = qd + 0.5 * h * a2;
      ok = stage(t0 + 0.5 * h, piece, qs, qds, a3, tau_stage, false);
    }
    if (ok) {
      qs = q + h * qds;
      qds = qd + h * a3;
      ok = stage(t0 + h, piece, qs, qds, a4, tau_stage, false);
    }
    if (!ok) break;
    q += h * qd + (h * h / 6.0) * (a1 + a2 + a3);
    qd += (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    if (!(finite(q) && finite(qd))) {
      fail(StepResult::failure(Status::diverged, "the state became non-finite: the integration diverged"),
           nodes[k + 1]);
      ok = false;
      break;
    }
    ++sum.steps;
    if (options.stop && options.stop->load(std::memory_order_relaxed)) {
      rec.interrupted = true;
      ok = false;
      break;
    }
    rec.step_time_us.push_back(method_us);
    overhead_us.push_back(micros(Clock::now() - step_start) - method_us);
    if (options.time_limit_s > 0.0 &&
        std::chrono::duration<double>(Clock::now() - run_start).count() > options.time_limit_s) {
      fail(StepResult::failure(Status::time_limit,
                               "the run's time limit of " + format_number(options.time_limit_s) + " s was reached"),
           nodes[k + 1]);
      ok = false;
    }
  }
  // The end node: measured in the last piece's mode, without a step of its own.
  if (ok && stage(nodes.back(), p.path->num_pieces() - 1, q, qd, a1, tau, false)) record_node(nodes.back());

  meter.finish();
  sum.time_per_step = summarise_times(rec.step_time_us);
  sum.runner_overhead_per_step_us = summarise_times(overhead_us).median_us;
  rec.counters = method.counters();
  sum.time_total_s = std::chrono::duration<double>(Clock::now() - run_start).count();
  return rec;
}

}  // namespace rrb
