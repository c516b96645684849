// The whole-path transcription on a pose task (m = 6: the tip point and 3 orientation rows
// 1/2 vee(E - E^T), E = R_des^T R): the orientation residual and its closed-form Jacobian against
// rotation_angle_between and central finite differences at random configurations, the pose
// projection that initialises the solve, the transcription's constraint Jacobian against central
// differences on a two-piece Panda pose path (so that a breakpoint's continuity rows and their 6
// multipliers are in), its exact Hessian against differences of the Lagrangian's gradient, and
// ipopt-inf-global / ipopt-l2-global on that path: ok, on the position
// and the orientation at every node by forward kinematics of the returned q (independent of the
// NLP's residual), within the joint ranges, and no higher than the best local method that
// finishes ok, on the same grid (and, for the peak, than the best rollout's own peak). And init=auto:
// the start is the candidate with the lowest peak on the grid among those finishing in range.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "bench/record/results_io.hpp"
#include "bench/run/rollout.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/path/orientation.hpp"
#include "solvers/kernels/transcription.hpp"
#include "solvers/kernels/transcription_model.hpp"
#include "solvers/method.hpp"
#include "transcription_checks.hpp"

namespace rrb {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// panda-pose-line over `duration`: a quarter of its line with a bang-bang time law (two pieces, a
// breakpoint in the middle), while the flange turns by `turn` rad about the world z axis from its
// start orientation (angle = turn (t / duration)^2, so w and w_dot are nonzero).
Problem short_pose(double duration, double turn) {
  Problem p = load_catalogue_problem("panda-pose-line");
  EXPECT_EQ(p.task, TaskKind::pose);
  const PathPoint a = p.path->eval(0.0), b = p.path->eval(p.duration);
  const PointVector end = a.x + 0.25 * (b.x - a.x);
  auto line = std::make_shared<StraightLinePath>(a.x, end, TimeLaw::bang_bang, 0.0, duration);
  auto turning = std::make_shared<OrientationPath>(
      a.R, Vector3d::UnitZ(),
      std::vector<OrientationPath::Segment>{{0.0, duration, {0.0, 0.0, turn / (duration * duration)}}});
  p.path = std::make_shared<PosePath>(line, turning);
  p.duration = duration;
  return p;
}

Matrix3d tip_rotation(const Problem& p, const VectorXd& q) {
  SpatialWorkspace ws(*p.robot.spatial());
  Vector3d x;
  Matrix3d R;
  tip_pose(*p.robot.spatial(), q, ws, x, R);
  return R;
}

TEST(InfGlobalPose, OrientationResidualIsSinAngleTimesAxisAndItsJacobianMatchesCentralDifferences) {
  const Problem p = load_catalogue_problem("panda-pose-line");
  const TranscriptionModel model(p);
  ASSERT_EQ(model.task_dim(), 6);
  ASSERT_TRUE(model.pose());
  const int n = model.dof();
  // On the path at the start: the problem's q0 carries its R_des(0).
  VectorXd r(6);
  model.residual(p.q0, p.path->eval(0.0), r);
  EXPECT_LT(r.norm(), 1e-9);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5), angle(0.05, 3.0);
  double worst_sin = 0.0, worst_axis = 0.0, worst_jac = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd q = p.q0;
    for (int j = 0; j < n; ++j) q[j] += u(rng);
    // R_des a rotation away from R(q), about a random axis by angles up to 3 rad (past pi / 2, where
    // sin(angle) turns back, too).
    const Vector3d axis = Vector3d(u(rng), u(rng), u(rng)).normalized();
    PathPoint des = p.path->eval(0.3 * trial / 20.0);
    des.R = Eigen::AngleAxisd(angle(rng), axis).toRotationMatrix() * tip_rotation(p, q);
    model.residual(q, des, r);
    const double a = rotation_angle_between(des.R, tip_rotation(p, q));
    worst_sin = std::max(worst_sin, std::abs(r.tail(3).norm() - std::sin(a)));
    // Its direction: the axis of E = R_des^T R, in R_des's axes.
    const Eigen::AngleAxisd e(Matrix3d(des.R.transpose() * tip_rotation(p, q)));
    worst_axis = std::max(worst_axis, (r.tail(3) - std::sin(e.angle()) * e.axis()).norm());
    MatrixXd Jr(6, n);
    model.residual_jacobian(q, des, Jr);
    const double h = 1e-6;
    VectorXd rp(6), rm(6);
    for (int j = 0; j < n; ++j) {
      VectorXd qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      model.residual(qp, des, rp);
      model.residual(qm, des, rm);
      worst_jac = std::max(worst_jac, ((rp - rm) / (2 * h) - Jr.col(j)).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_LT(worst_sin, 1e-12);
  EXPECT_LT(worst_axis, 1e-12);
  EXPECT_LT(worst_jac, 1e-8);
  // The wrong root: half a turn off, the residual vanishes too, and only the angle tells (which is
  // why the method checks the angle of the returned nodes, not the residual).
  PathPoint flipped = p.path->eval(0.0);
  flipped.R = Eigen::AngleAxisd(M_PI, Vector3d(0.0, 0.6, 0.8)).toRotationMatrix() * tip_rotation(p, p.q0);
  model.residual(p.q0, flipped, r);
  EXPECT_LT(r.tail(3).norm(), 1e-12);
  EXPECT_NEAR(model.orientation_error(p.q0, flipped), M_PI, 1e-9);
}

// The initialisation's projection: from a perturbed configuration onto the pose at a time on the
// path, by the residual's Gauss-Newton steps: both errors at rounding, and the arm moves little.
TEST(InfGlobalPose, ProjectionPutsTheArmOnThePose) {
  const Problem p = short_pose(0.6, 0.2);
  const TranscriptionModel model(p);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (double t : {0.1, 0.3, 0.55}) {
    const PathPoint des = p.path->eval(t);
    VectorXd q = p.q0;
    for (int j = 0; j < q.size(); ++j) q[j] += u(rng);
    const VectorXd start = q;
    ASSERT_TRUE(model.project(des, q)) << "t = " << t;
    PointVector x(3);
    model.tip(q, x);
    EXPECT_LT((x - des.x).norm(), 1e-10);
    EXPECT_LT(rotation_angle_between(des.R, tip_rotation(p, q)), 1e-10);
    EXPECT_LT((q - start).norm(), 1.0);
  }
}

TEST(InfGlobalPose, ConstraintJacobianMatchesCentralDifferences) {
  const Problem p = short_pose(0.6, 0.2);
  const int n = p.robot.dof();
  for (PathObjective obj : {PathObjective::peak, PathObjective::sum_squares}) {
    const Transcription tr(p, 8, obj);
    ASSERT_EQ(tr.breakpoints(), 1);
    const int N = tr.intervals();
    const int torque_rows = (obj == PathObjective::peak ? 2 : 1) * n * tr.torque_points();
    EXPECT_EQ(tr.num_constraints(), 6 * N + n + torque_rows);  // 6 task rows per node, n continuity rows
    const VectorXd x = testing::moving_off_path_start(p, tr);  // lambda_b, all 6, perturbed
    const testing::FdCheck c = testing::check_derivatives(tr, x);
    EXPECT_LT(c.max_rel_error, 1e-6);
    EXPECT_EQ(c.max_outside, 0.0);
    EXPECT_LT(c.max_grad_error, 1e-6);
  }
}

// The exact Hessian on the pose task (the orientation rows' second derivatives in; 6 multipliers
// at the breakpoint) against central differences of the Lagrangian's gradient.
TEST(InfGlobalPose, ExactHessianMatchesCentralDifferencesOfTheLagrangianGradient) {
  const Problem p = short_pose(0.6, 0.2);
  std::mt19937 rng(13);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (PathObjective obj : {PathObjective::peak, PathObjective::sum_squares}) {
    const Transcription tr(p, 6, obj, true);
    ASSERT_EQ(tr.breakpoints(), 1);
    const VectorXd x = testing::moving_off_path_start(p, tr);
    VectorXd lambda(tr.num_constraints());
    for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda[i] = noise(rng);
    const testing::HessianCheck h = testing::check_hessian(tr, x, lambda, 0.7);
    EXPECT_GT(h.entries, 0u);
    EXPECT_LT(h.max_rel_error, 1e-5);
    EXPECT_LT(h.max_outside, 1e-6) << "a non-zero outside the declared structure";
    std::cout << (obj == PathObjective::peak ? "peak" : "sum-squares") << ": exact Hessian, " << h.entries
              << " entries, max relative error " << h.max_rel_error << "\n";
  }
}

// A local method's rollout at the transcription's nodes (the node times are multiples of dt) and
// its peak |tau'| over the whole rollout; empty positions if it did not finish ok within the ranges.
struct LocalRun {
  MatrixXd q;
  double rollout_peak = 0.0;
};
LocalRun local_run(const Problem& p, const std::string& method, const Transcription& tr) {
  RolloutOptions o;
  o.record_series = true;
  const RunRecord r = execute_run(p, MethodSpec{method, method, {}}, o);
  LocalRun out;
  if (r.status != Status::ok || r.summary.joint_limit_nodes > 0) return out;
  out.rollout_peak = r.summary.tau_norm_peak;
  out.q = testing::nearest_node_positions(r, tr);
  return out;
}

TEST(InfGlobalPose, OptimaTrackThePoseAndBeatTheBestLocalMethod) {
  const Problem p = short_pose(0.6, 0.2);
  const int N = 24;
  const Transcription tr(p, N, PathObjective::peak), tr2(p, N, PathObjective::sum_squares);
  // The references: every local method here that finishes ok within the ranges, on the same grid.
  double best_peak = 1e300, best_sum = 1e300, best_rollout_peak = 1e300;
  std::string best_peak_method, best_sum_method;
  for (const char* m : {"hs-pinv", "hs-inertia-pinv", "lp-inf-local"}) {
    const LocalRun l = local_run(p, m, tr);
    if (l.q.size() == 0) continue;
    const double pk = tr.peak(tr.pack(l.q)), sum = tr2.objective_value(tr2.pack(l.q));
    std::cout << m << " on the grid: peak " << pk << ", sum of squares " << sum << " (rollout's peak " << l.rollout_peak
              << ")\n";
    if (pk < best_peak) {
      best_peak = pk;
      best_peak_method = m;
    }
    if (sum < best_sum) {
      best_sum = sum;
      best_sum_method = m;
    }
    best_rollout_peak = std::min(best_rollout_peak, l.rollout_peak);
  }
  ASSERT_FALSE(best_peak_method.empty()) << "no local method finished ok";
  for (const char* method : {"ipopt-inf-global", "ipopt-l2-global"}) {
    RolloutOptions o;
    o.record_series = true;
    const RunRecord r =
        execute_run(p, MethodSpec{method, method, {{"nodes", std::to_string(N)}, {"mesh_check", "false"}}}, o);
    ASSERT_EQ(r.status, Status::ok) << method << ": " << r.message;
    EXPECT_LT(r.counters.at("node_orientation_error_max").get<double>(), 1e-7) << method;
    // Position and orientation at every node from the returned q by forward kinematics.
    ASSERT_EQ(r.series.t.size(), static_cast<std::size_t>(N + 1)) << method;
    SpatialWorkspace ws(*p.robot.spatial());
    double pos = 0.0, ang = 0.0;
    for (std::size_t k = 0; k < r.series.t.size(); ++k) {
      Vector3d x;
      Matrix3d R;
      tip_pose(*p.robot.spatial(), r.series.q.col(static_cast<Eigen::Index>(k)), ws, x, R);
      const PathPoint des = p.path->eval(r.series.t[k]);
      pos = std::max(pos, (x - Vector3d(des.x)).norm());
      ang = std::max(ang, rotation_angle_between(des.R, R));
    }
    EXPECT_LT(pos, 1e-7) << method;
    EXPECT_LT(ang, 1e-7) << method;
    EXPECT_EQ(r.summary.joint_limit_nodes, 0) << method;
    const double pk = r.counters.at("peak_all_points").get<double>();
    const double obj = r.counters.at("objective").get<double>();
    std::cout << method << ": peak " << pk << ", objective " << obj << ", orientation error " << ang << " rad, "
              << r.counters.at("ipopt_iterations") << " iterations (best local on the grid: peak " << best_peak << " "
              << best_peak_method << ", sum " << best_sum << " " << best_sum_method << ")\n";
    if (std::string(method) == "ipopt-inf-global") {
      EXPECT_LE(pk, best_peak + 1e-6);
      // And below every ok rollout's own peak over all its dt steps (lp-inf-local's is the lowest:
      // on the coarser grid its non-smooth self-motion costs it twice that).
      EXPECT_LE(pk, best_rollout_peak + 1e-6);
    } else
      EXPECT_LE(obj, best_sum * (1 + 1e-6));
  }
}

// The init=auto event of a run of ipopt-inf-global.
nlohmann::json init_auto_event(const RunRecord& r) {
  for (const Event& e : r.events)
    if (e.type == "init_auto") return e.data;
  ADD_FAILURE() << "no init_auto event";
  return nlohmann::json::object();
}

// init=auto (issue #15): every candidate rolled out, and the start is the one with the lowest peak
// |tau'| on the grid among those that finish ok within the joint ranges. Each candidate's record is
// checked against a run of its own (status, joint ranges) and its positions on the same grid (peak).
TEST(InfGlobalPose, InitAutoStartsFromTheBestLocalMethodInRange) {
  const Problem p = short_pose(0.6, 0.2);
  const int N = 24;
  const Transcription tr(p, N, PathObjective::peak);
  const RunRecord r = execute_run(
      p, MethodSpec{"ipopt-inf-global", "ipopt-inf-global", {{"nodes", std::to_string(N)}, {"mesh_check", "false"}}},
      RolloutOptions{});
  ASSERT_EQ(r.status, Status::ok) << r.message;
  const nlohmann::json ev = init_auto_event(r);
  ASSERT_EQ(ev.at("candidates").size(), 5u);
  std::string best;
  double best_peak = 1e300;
  for (const nlohmann::json& c : ev.at("candidates")) {
    const std::string m = c.at("method");
    const RunRecord own = execute_run(p, MethodSpec{m, m, {}}, RolloutOptions{.record_series = true});
    ASSERT_EQ(c.at("finished").get<bool>(), own.status == Status::ok) << m;
    if (own.status != Status::ok) continue;
    EXPECT_EQ(c.at("in_range").get<bool>(), own.summary.joint_limit_nodes == 0) << m;
    // Its positions at the nodes (multiples of dt: the rollout's own nodes, on the path already).
    MatrixXd q(p.robot.dof(), N + 1);
    for (int k = 0; k <= N; ++k) {
      std::size_t j = 0;
      while (j + 1 < own.series.t.size() && std::abs(own.series.t[j] - tr.times()[k]) > 1e-9) ++j;
      q.col(k) = own.series.q.col(static_cast<Eigen::Index>(j));
    }
    EXPECT_NEAR(c.at("peak").get<double>(), tr.peak(tr.pack(q)), 1e-6) << m;
    std::cout << m << ": in range " << c.at("in_range") << ", peak on the grid " << c.at("peak") << "\n";
    if (own.summary.joint_limit_nodes == 0 && c.at("peak").get<double>() < best_peak) {
      best_peak = c.at("peak").get<double>();
      best = m;
    }
  }
  ASSERT_FALSE(best.empty());
  EXPECT_EQ(ev.at("used"), best);
  EXPECT_FALSE(ev.at("fallback").get<bool>());
  EXPECT_EQ(r.counters.at("init"), best);
  EXPECT_NEAR(r.counters.at("initial_peak").get<double>(), best_peak, 1e-12);
}

// A solve from the best start that does not converge (here capped at 2 iterations) is run once
// more from the next candidate in range, by the peaks the init_auto event lists, and says so.
TEST(InfGlobalPose, InitAutoRetriesFromTheNextCandidateWhenTheSolveFails) {
  const Problem p = short_pose(0.6, 0.2);
  const RunRecord r = execute_run(
      p,
      MethodSpec{"ipopt-inf-global",
                 "ipopt-inf-global",
                 {{"nodes", "8"}, {"mesh_check", "false"}, {"max_iter", "2"}, {"hessian", "lbfgs"}}},
      RolloutOptions{});
  EXPECT_EQ(r.status, Status::not_converged) << r.message;
  const nlohmann::json ev = init_auto_event(r);
  std::vector<std::pair<double, std::string>> in_range;
  for (const nlohmann::json& c : ev.at("candidates"))
    if (c.at("finished").get<bool>() && c.at("in_range").get<bool>())
      in_range.emplace_back(c.at("peak").get<double>(), c.at("method").get<std::string>());
  ASSERT_GE(in_range.size(), 2u);
  std::sort(in_range.begin(), in_range.end());
  EXPECT_EQ(ev.at("used"), in_range[0].second);
  int retries = 0;
  for (const Event& e : r.events)
    if (e.type == "init_retry") {
      ++retries;
      EXPECT_EQ(e.data.at("from"), in_range[0].second);
      EXPECT_EQ(e.data.at("to"), in_range[1].second);
      EXPECT_EQ(e.data.at("status"), "not_converged");
      EXPECT_EQ(e.data.at("iterations"), 2);
    }
  EXPECT_EQ(retries, 1);
  EXPECT_EQ(r.counters.at("init"), in_range[1].second);
  EXPECT_EQ(r.counters.at("ipopt_iterations"), 4);  // both solves
}

// No candidate within the joint ranges (ranges of 0.01 rad about q0, which the path leaves): the
// old default, hs-pinv on an arm, whichever range it leaves, and the event says it fell back.
TEST(InfGlobalPose, InitAutoFallsBackWhenNoCandidateStaysInRange) {
  Problem p = short_pose(0.6, 0.2);
  SpatialChain c = *p.robot.spatial();
  c.q_min = p.q0.array() - 0.01;
  c.q_max = p.q0.array() + 0.01;
  p.robot = Robot(c);
  const RunRecord r = execute_run(
      p,
      MethodSpec{"ipopt-inf-global", "ipopt-inf-global", {{"nodes", "8"}, {"mesh_check", "false"}, {"max_iter", "2"}}},
      RolloutOptions{});
  const nlohmann::json ev = init_auto_event(r);
  for (const nlohmann::json& cand : ev.at("candidates")) {
    if (cand.at("finished").get<bool>()) {
      EXPECT_FALSE(cand.at("in_range").get<bool>()) << cand;
    }
  }
  EXPECT_EQ(ev.at("used"), "hs-pinv");
  EXPECT_TRUE(ev.at("fallback").get<bool>());
  EXPECT_EQ(r.counters.at("init"), "hs-pinv");
}

}  // namespace
}  // namespace rrb
