// The shared rollout: node grid, RK4 order, exact tracking of hs-pinv on the paper's problem,
// failures as statuses with finite results.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>

#include "bench/record/results_io.hpp"
#include "bench/run/rollout.hpp"
#include "problems/io/problem_file.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

RunRecord run(const Problem& p, const std::string& method, RolloutOptions o = {}, const OptionText& opts = {}) {
  MadeMethod m = method_registry().make(method, opts);
  m.method->reset(p);
  return rollout(p, *m.method, o);
}

TEST(Rollout, NodesHoldEveryBreakpointAndNoSliver) {
  const Problem p = load_catalogue_problem("paper-3r");
  const auto nodes = rollout_nodes(p);
  EXPECT_EQ(nodes.front(), 0.0);
  EXPECT_EQ(nodes.back(), p.duration);
  EXPECT_NE(std::find(nodes.begin(), nodes.end(), p.path->breaks()[1]), nodes.end());
  for (std::size_t k = 1; k < nodes.size(); ++k) {
    EXPECT_GT(nodes[k] - nodes[k - 1], 1e-6 * p.dt);
    EXPECT_LE(nodes[k] - nodes[k - 1], p.dt * (1 + 1e-12));
  }
  // 895 grid points below 2T, plus T, plus the end.
  EXPECT_EQ(nodes.size(), 897u);
}

TEST(Rollout, HsPinvTracksThePaperPathBelow1e8) {
  const Problem p = load_catalogue_problem("paper-3r");
  RolloutOptions o;
  o.record_series = true;
  const RunRecord r = run(p, "hs-pinv", o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  EXPECT_LT(r.summary.path_error_max, 1e-8);
  EXPECT_EQ(r.summary.nodes, r.summary.steps + 1);
  ASSERT_EQ(r.series.t.size(), static_cast<std::size_t>(r.summary.nodes));
  // The series and the summary agree: the summary's peak is the series' peak.
  EXPECT_DOUBLE_EQ(r.series.tau_norm.cwiseAbs().maxCoeff(), r.summary.tau_norm_peak);
  // Series torque is inverse dynamics of the recorded state (a second computation).
  RobotWorkspace ws(p.robot);
  VectorXd tau(3);
  for (int k : {0, 300, 447, 448, 896}) {
    inverse_dynamics(*p.robot.planar(), r.series.q.col(k), r.series.qd.col(k), r.series.qdd.col(k), *ws.planar, tau);
    EXPECT_LT((tau - r.series.tau.col(k)).norm(), 1e-9 * (1 + tau.norm())) << k;
  }
}

TEST(Rollout, Rk4ShowsFourthOrderWhenDtHalves) {
  // Richardson: (q_h - q_h/2) / (q_h/2 - q_h/4) -> 2^4 for a fourth-order method.
  Problem p = load_catalogue_problem("paper-3r");
  std::vector<VectorXd> q_end;
  for (double dt : {0.02, 0.01, 0.005, 0.0025}) {
    p.dt = dt;
    RolloutOptions o;
    o.record_series = true;
    const RunRecord r = run(p, "hs-pinv", o);
    ASSERT_EQ(r.status, Status::ok);
    q_end.push_back(r.series.q.col(r.series.q.cols() - 1));
  }
  for (int i = 0; i + 2 < 4; ++i) {
    const double ratio = (q_end[i] - q_end[i + 1]).norm() / (q_end[i + 1] - q_end[i + 2]).norm();
    EXPECT_GT(ratio, 12.0) << "dt level " << i;
    EXPECT_LT(ratio, 20.0) << "dt level " << i;
  }
}

TEST(Rollout, StretchedArmIsSingularWithTimeAndFiniteResults) {
  // A path that pulls a 3R arm straight: J loses rank at the end.
  nlohmann::json j = load_catalogue_problem("paper-3r").content;
  const double x0 = 2 * std::cos(10 * M_PI / 180) + 1;
  j["name"] = "stretch";
  j["initial"] = {{"q_deg", {-10, 20, -10}}, {"qd", {0, 0, 0}}};
  j["path"] = {{"type", "line"}, {"start", {x0, 0}}, {"end", {3.0, 0}}, {"law", "quintic"}};
  j["duration"] = 1.0;
  const Problem p = parse_problem(j, "stretch.json");
  const RunRecord r = run(p, "hs-pinv");
  EXPECT_EQ(r.status, Status::singular) << r.message << " after " << r.summary.steps << " steps";
  EXPECT_NE(r.message.find("t = "), std::string::npos);
  const nlohmann::json out = run_to_json(r);
  EXPECT_EQ(out.dump().find("null"), std::string::npos) << "a NaN reached the results";
  EXPECT_GT(r.summary.steps, 0);
  EXPECT_LT(r.summary.steps, 1000);
  // With the threshold far too low the integration diverges first: still a status, still finite.
  const RunRecord d = run(p, "hs-pinv", {}, {{"min_rcond", "1e-9"}});
  EXPECT_NE(d.status, Status::ok);
  EXPECT_EQ(run_to_json(d).dump().find("null"), std::string::npos) << d.message;
}

// A method that counts its calls and can be told to return NaN, or the largest finite q_ddot (its
// torques left as they are): RK4 then takes q_dot past the largest double.
class Probe final : public LocalMethod {
 public:
  int begins = 0, evaluations = 0;
  int nan_at_evaluation = -1, huge_at_evaluation = -1;
  void reset(const Problem&) override {}
  StepResult begin_step(const StageData&, EventLog&) override {
    ++begins;
    return {};
  }
  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    const Eigen::Matrix2d A = s.J * s.J.transpose();
    qdd = s.J.transpose() * (A.inverse() * s.b);
    tau = s.M * qdd + s.h;
    if (evaluations == nan_at_evaluation) qdd[0] = std::nan("");
    if (evaluations == huge_at_evaluation) qdd.setConstant(std::numeric_limits<double>::max());
    ++evaluations;
    return {};
  }
};

TEST(Rollout, ModeChangesOnlyAtStepBoundaries) {
  const Problem p = load_catalogue_problem("paper-3r");
  Probe probe;
  const RunRecord r = rollout(p, probe, {});
  ASSERT_EQ(r.status, Status::ok);
  EXPECT_EQ(probe.begins, r.summary.steps);
  EXPECT_EQ(probe.evaluations, 4 * r.summary.steps + 1);  // four stages a step, plus the end node
}

TEST(Rollout, NonFiniteOutputIsASolverError) {
  const Problem p = load_catalogue_problem("paper-3r");
  Probe probe;
  probe.nan_at_evaluation = 41;
  const RunRecord r = rollout(p, probe, {});
  EXPECT_EQ(r.status, Status::solver_error);
  EXPECT_EQ(r.summary.steps, 10);
  EXPECT_EQ(probe.evaluations, 42);  // nothing runs after the failure, not even the end node
  EXPECT_TRUE(std::isfinite(r.summary.eps_mean));
}

// A run whose state runs away (here q_dot ~ 1e305 after a huge q_ddot) has diverged: the model
// overflows at the next stage, which is not handed to the method, and the run is not a solver error.
TEST(Rollout, RunawayStateIsDivergedNotASolverError) {
  const Problem p = load_catalogue_problem("paper-3r");
  Probe probe;
  probe.huge_at_evaluation = 41;  // the second stage of step 10 (from 0): finite, but q_dot runs away
  const RunRecord r = rollout(p, probe, {});
  EXPECT_EQ(r.status, Status::diverged) << r.message;
  EXPECT_NE(r.message.find("t = 0.0105 s: the model became non-finite"), std::string::npos) << r.message;
  EXPECT_EQ(r.summary.steps, 10);
  EXPECT_EQ(r.summary.nodes, 11);    // the nodes of steps 0 to 10, none after the state ran away
  EXPECT_EQ(probe.evaluations, 42);  // step 10's first two stages: the third's model overflowed
  EXPECT_EQ(run_to_json(r).dump().find("null"), std::string::npos) << "a NaN reached the results";
}

// The guard stops a run at the first node whose peak |tau'| passes divergence_limit, without
// recording it: against the first such node of the same run without the guard.
TEST(Rollout, TorquesPastTheGuardAreDiverged) {
  const Problem p = load_catalogue_problem("paper-3r");
  RolloutOptions free_run;
  free_run.record_series = true;
  const RunRecord full = run(p, "hs-pinv", free_run);
  ASSERT_EQ(full.status, Status::ok) << full.message;
  const double limit = 0.5 * (full.series.tau_norm.col(0).cwiseAbs().maxCoeff() + full.summary.tau_norm_peak);
  Eigen::Index first_past = -1;
  for (Eigen::Index k = 0; k < full.series.tau_norm.cols() && first_past < 0; ++k)
    if (full.series.tau_norm.col(k).cwiseAbs().maxCoeff() > limit) first_past = k;
  ASSERT_GT(first_past, 0) << "the limit lies between the start's peak and the run's";
  ASSERT_LT(first_past, full.series.tau_norm.cols() - 1) << "the end node is measured without a guard";

  RolloutOptions guarded = free_run;
  guarded.divergence_limit = limit;
  const RunRecord r = run(p, "hs-pinv", guarded);
  EXPECT_EQ(r.status, Status::diverged) << r.message;
  EXPECT_NE(r.message.find("the torques diverged"), std::string::npos) << r.message;
  EXPECT_EQ(r.summary.nodes, first_past);
  EXPECT_EQ(r.summary.steps, first_past);
  EXPECT_LE(r.summary.tau_norm_peak, limit);
}

// A method known to be unstable on the arms (weighted-pinv's equal-load rows on a 3-row task): its
// run ends as diverged, a result of the method, not as a backend's solver_error.
TEST(Rollout, WeightedPinvDivergesOnTheArms) {
  for (const char* name : {"panda-line", "iiwa-line"}) {
    const Problem p = load_catalogue_problem(name);
    const RunRecord r = run(p, "weighted-pinv");
    EXPECT_EQ(r.status, Status::diverged) << name << ": " << r.message;
    EXPECT_LT(r.summary.steps, static_cast<int>(rollout_nodes(p).size()) - 1) << name;
  }
}

// Nodes with a joint outside its range and the largest excursion, recounted from the series' q.
struct RangeCount {
  int nodes = 0;
  double excursion_max = 0.0;
};

RangeCount recount_ranges(const Problem& p, const Eigen::MatrixXd& q) {
  RangeCount c;
  for (Eigen::Index k = 0; k < q.cols(); ++k) {
    double worst = 0.0;
    for (Eigen::Index i = 0; i < q.rows(); ++i) {
      const double lo = p.robot.q_min()[i], hi = p.robot.q_max()[i], v = q(i, k);
      if (v < lo) worst = std::max(worst, lo - v);
      if (v > hi) worst = std::max(worst, v - hi);
    }
    if (worst > 0.0) {
      ++c.nodes;
      c.excursion_max = std::max(c.excursion_max, worst);
    }
  }
  return c;
}

// nk-inv-inertia finishes both arm lines but drives joints out of their URDF ranges.
TEST(Rollout, JointRangeMeasuresMatchARecountOfTheSeries) {
  for (const char* name : {"panda-line", "iiwa-line"}) {
    SCOPED_TRACE(name);
    const Problem p = load_catalogue_problem(name);
    ASSERT_TRUE(p.robot.has_position_limits());
    RolloutOptions o;
    o.record_series = true;
    const RunRecord r = run(p, "nk-inv-inertia", o);
    ASSERT_EQ(r.status, Status::ok) << r.message;
    ASSERT_EQ(r.series.q.cols(), r.summary.nodes);
    const RangeCount c = recount_ranges(p, r.series.q);
    EXPECT_GT(c.nodes, 0) << "nk-inv-inertia is known to leave the range here";
    EXPECT_EQ(r.summary.joint_limit_nodes, c.nodes);
    EXPECT_DOUBLE_EQ(r.summary.joint_limit_excursion_max, c.excursion_max);
    // The start is inside every range.
    EXPECT_EQ(recount_ranges(p, p.q0).nodes, 0);
  }
}

TEST(Rollout, PlanarChainsHaveNoJointRanges) {
  for (const char* name : {"paper-3r", "chain-4-gravity"}) {
    const Problem p = load_catalogue_problem(name);
    EXPECT_FALSE(p.robot.has_position_limits()) << name;
    const RunRecord r = run(p, "hs-pinv");
    ASSERT_EQ(r.status, Status::ok) << r.message;
    EXPECT_EQ(r.summary.joint_limit_nodes, 0) << name;
    EXPECT_EQ(r.summary.joint_limit_excursion_max, 0.0) << name;
  }
}

// A whole-path method's trajectory is measured by the rollout's own node measures: the same
// joint-range count, here on a trajectory built with known excursions.
TEST(MeasureTrajectory, CountsJointRangeExcursions) {
  const Problem p = load_catalogue_problem("panda-line");
  const int n = p.robot.dof();
  Trajectory traj;
  const int nodes = 6;
  for (int k = 0; k < nodes; ++k) traj.t.push_back(p.duration * k / (nodes - 1));
  traj.q = p.q0.replicate(1, nodes);
  traj.qd = traj.qdd = traj.tau = MatrixXd::Zero(n, nodes);
  traj.q(3, 1) = p.robot.q_max()[3] + 0.2;   // node 1: one joint 0.2 above
  traj.q(0, 3) = p.robot.q_min()[0] - 0.05;  // node 3: two joints out, the larger by 0.1
  traj.q(5, 3) = p.robot.q_max()[5] + 0.1;
  traj.q(2, 4) = p.robot.q_max()[2];  // node 4: at the limit is inside
  const RunRecord r = measure_trajectory(p, traj, /*record_series=*/true);
  ASSERT_EQ(r.summary.nodes, nodes);
  EXPECT_EQ(r.summary.joint_limit_nodes, 2);
  EXPECT_NEAR(r.summary.joint_limit_excursion_max, 0.2, 1e-12);
  const RangeCount c = recount_ranges(p, r.series.q);
  EXPECT_EQ(r.summary.joint_limit_nodes, c.nodes);
  EXPECT_EQ(r.summary.joint_limit_excursion_max, c.excursion_max);
}

TEST(Rollout, TimeLimitStopsTheRun) {
  const Problem p = load_catalogue_problem("long-3r-circles");
  RolloutOptions o;
  o.time_limit_s = 1e-9;
  const RunRecord r = run(p, "hs-pinv", o);
  EXPECT_EQ(r.status, Status::time_limit);
  EXPECT_EQ(r.summary.steps, 1);
}

TEST(HsPinv, IsTheMinimumNormSolution) {
  // Against Eigen's complete orthogonal decomposition pseudo-inverse at random states.
  for (const char* name : {"paper-3r", "chain-4-gravity", "chain-8-gravity"}) {
    const Problem p = load_catalogue_problem(name);
    MadeMethod m = method_registry().make("hs-pinv", {});
    m.method->reset(p);
    const int n = p.robot.dof();
    RobotWorkspace ws(p.robot);
    StageData s(p);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (int trial = 0; trial < 20; ++trial) {
      VectorXd q = VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
      VectorXd qd = VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
      evaluate_stage(p, 0.3, 0, q, qd, ws, s);
      VectorXd qdd(n), tau(n);
      ASSERT_TRUE(m.method->evaluate(s, qdd, tau).ok());
      const MatrixXd Jd = s.J;
      const VectorXd ref = Jd.completeOrthogonalDecomposition().pseudoInverse() * s.b;
      EXPECT_LT((qdd - ref).norm(), 1e-10 * (1 + ref.norm())) << name;
      EXPECT_LT((s.J * qdd - s.b).norm(), 1e-10 * (1 + s.b.norm()));
    }
  }
}

}  // namespace
}  // namespace rrb
