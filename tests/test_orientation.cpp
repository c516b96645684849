// Pose tasks (m = 6): orientation paths against finite differences of their own rotations, the
// pose path's breakpoints, the orientation error against a second formula, the stage's angular
// rows against finite differences of the arm's tip rotation, the loader's start check, and the
// smooth-start circle's rates against finite differences.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "bench/run/runner.hpp"
#include "problems/io/json_input.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/path/orientation.hpp"
#include "random_states.hpp"
#include "tip_differences.hpp"
#include "solvers/stage.hpp"

namespace rrb {
namespace {

using testing::rate_between;
using testing::tip_difference;

OrientationPath tilting_path() {
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  // A cubic and a quadratic piece joined at t = 1 with equal angle and rate (the acceleration jumps).
  return OrientationPath(R0, Eigen::Vector3d(0, 0.6, 0.8),
                         {{0.0, 1.0, {0.0, 0.0, 0.5, -0.1}}, {1.0, 2.0, {-0.8, 1.7, -0.5}}});
}

TEST(OrientationPath, RatesAreTheDerivativesOfItsRotations) {
  const OrientationPath o = tilting_path();
  ASSERT_EQ(o.breaks(), (std::vector<double>{0.0, 1.0, 2.0}));
  const double h = 1e-5;
  for (double t : {0.1, 0.5, 0.9, 1.2, 1.7}) {
    const int piece = o.piece_at(t);
    Eigen::Matrix3d R, Rm, Rp;
    Eigen::Vector3d w, wd, wm, wp, unused;
    o.eval(t, piece, R, w, wd);
    o.eval(t - h, piece, Rm, wm, unused);
    o.eval(t + h, piece, Rp, wp, unused);
    EXPECT_LT((rate_between(Rm, Rp, 2 * h) - w).norm(), 1e-8) << t;
    EXPECT_LT(((wp - wm) / (2 * h) - wd).norm(), 1e-7) << t;
    EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  }
  // Both sides of the join agree in rotation and rate.
  Eigen::Matrix3d Ra, Rb;
  Eigen::Vector3d wa, wb, da, db;
  o.eval(1.0, 0, Ra, wa, da);
  o.eval(1.0, 1, Rb, wb, db);
  EXPECT_LT(rotation_angle_between(Ra, Rb), 1e-14);
  EXPECT_LT((wa - wb).norm(), 1e-14);
  EXPECT_GT((da - db).norm(), 0.1);
}

TEST(OrientationPath, ErrorAngleAgreesWithTheTraceFormula) {
  const Eigen::Matrix3d A = Eigen::AngleAxisd(1.1, Eigen::Vector3d(0, 1, 1).normalized()).toRotationMatrix();
  for (double angle : {1e-9, 1e-4, 0.3, 2.0, 3.1}) {
    const Eigen::Matrix3d B = A * Eigen::AngleAxisd(angle, Eigen::Vector3d(3, -1, 2).normalized()).toRotationMatrix();
    const double e = rotation_angle_between(A, B);
    EXPECT_NEAR(e, angle, 1e-14 * (1 + angle) + (angle > 1e-3 ? 0 : 1e-16));
    if (angle > 1e-3) {
      EXPECT_NEAR(e, std::acos(std::clamp(((A.transpose() * B).trace() - 1) / 2, -1.0, 1.0)), 1e-9);
    }
  }
}

TEST(PosePath, BreaksAreTheUnionAndEachPartKeepsItsSide) {
  auto line = std::make_shared<StraightLinePath>(PointVector(Eigen::Vector3d(0, 0, 0)),
                                                 PointVector(Eigen::Vector3d(1, 0, 0)), TimeLaw::bang_bang, 0.0, 2.0);
  auto o = std::make_shared<OrientationPath>(tilting_path());
  // The line breaks at 1 (its midpoint) as the orientation does: one break, both jumps on its sides.
  const PosePath same(line, o);
  EXPECT_EQ(same.breaks(), (std::vector<double>{0.0, 1.0, 2.0}));
  auto shifted = std::make_shared<OrientationPath>(
      o->start_rotation(), o->axis(),
      std::vector<OrientationPath::Segment>{{0.0, 0.5, {0.0, 0.0, 0.5}}, {0.5, 2.0, {-0.125, 0.5}}});
  const PosePath both(line, shifted);
  ASSERT_EQ(both.breaks(), (std::vector<double>{0.0, 0.5, 1.0, 2.0}));
  // At 0.5 the orientation's acceleration jumps, the line's does not; at 1 the reverse.
  const PathPoint a = both.eval(0.5, 0), b = both.eval(0.5, 1);
  EXPECT_TRUE(a.oriented && b.oriented);
  EXPECT_LT((a.xdd - b.xdd).norm(), 1e-15);
  EXPECT_NEAR((a.wd - b.wd).norm(), 1.0, 1e-12);  // 2 * 0.5 rad/s^2, then none
  const PathPoint c = both.eval(1.0, 1), d = both.eval(1.0, 2);
  EXPECT_GT((c.xdd - d.xdd).norm(), 1.0);
  EXPECT_LT((c.wd - d.wd).norm(), 1e-15);
}

// The stage's angular rows: J's bottom rows against central differences of the tip rotation, and b's
// angular part w_dot_des - (J_dot q_dot)_ang with J_dot q_dot's angular part against differences of
// the tip's angular velocity J_ang(q) q_dot along q_dot.
TEST(PoseStage, AngularRowsFromTheModel) {
  const Problem p = load_catalogue_problem("panda-pose-line");
  ASSERT_EQ(p.task, TaskKind::pose);
  ASSERT_EQ(p.task_dim(), 6);
  testing::RandomStates states(p, 5);
  RobotWorkspace ws(p.robot);
  StageData other(p);
  for (int k = 0; k < 10; ++k) {
    const StageData& s = states.next();
    ASSERT_EQ(s.J.rows(), 6);
    const double h = 1e-6;
    for (int j = 0; j < p.robot.dof(); ++j)
      EXPECT_LT((s.J.col(j).tail(3) - tip_difference(p.robot, s.q, j, h, ws).angular).norm(), 1e-7) << "column " << j;
    const VectorXd q = s.q, qd = s.qd;
    const double e = 1e-6;
    evaluate_stage(p, s.t, s.piece, q + e * qd, qd, ws, other);
    const Eigen::Vector3d wp = other.J.bottomRows(3) * qd;
    evaluate_stage(p, s.t, s.piece, q - e * qd, qd, ws, other);
    const Eigen::Vector3d wm = other.J.bottomRows(3) * qd;
    const Eigen::Vector3d jdqd_ang = (wp - wm) / (2 * e);
    const PathPoint des = p.path->eval(s.t, s.piece);
    EXPECT_LT((s.b.tail(3) - (des.wd - jdqd_ang)).norm(), 1e-6 * (1.0 + s.b.norm()));
    EXPECT_LT((s.b.head(3) - (des.xdd - s.Jdqd.head(3))).norm(), 1e-14 * (1.0 + s.b.norm()));
  }
}

// The start must carry the path's orientation: panda-pose-line's own start passes, and the loader
// measures the orientation error it refuses with the same angle the meter uses.
TEST(PoseProblem, StartOrientationIsChecked) {
  const Problem p = load_catalogue_problem("panda-pose-line");
  RobotWorkspace ws(p.robot);
  PointVector x;
  Eigen::Matrix3d R;
  tip_point(p.robot, p.q0, ws, x, &R);
  EXPECT_LT(rotation_angle_between(p.path->eval(0.0).R, R), 1e-9);
  nlohmann::json c = p.content;
  c["robot"]["file"] = (std::filesystem::path(catalogue_dir()) / "../robots/panda.urdf").string();
  c["orientation"]["rpy"][0] = 1e-3;
  try {
    parse_problem(c, "tilted.json");
    ADD_FAILURE() << "a start 1e-3 rad off the path's orientation was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/initial/q");
    EXPECT_NE(std::string(e.what()).find("0.001"), std::string::npos) << e.what();
  }
}

// A rollout on the pose task: the meter's orientation error is the angle recomputed from the
// recorded joint positions, and an exact method keeps it at rounding level.
TEST(PoseRollout, OrientationErrorIsMeasuredAtEveryNode) {
  const Problem p = load_catalogue_problem("panda-pose-line");
  RolloutOptions o;
  o.record_series = true;
  const RunRecord r = execute_run(p, MethodSpec{"hs-pinv", "hs-pinv", {}}, o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  ASSERT_EQ(r.series.orientation_error.size(), r.series.t.size());
  RobotWorkspace ws(p.robot);
  double worst = 0.0, sq = 0.0;
  for (std::size_t k = 0; k < r.series.t.size(); ++k) {
    PointVector x;
    Eigen::Matrix3d R;
    tip_point(p.robot, r.series.q.col(static_cast<Eigen::Index>(k)), ws, x, &R);
    const double e = rotation_angle_between(p.path->eval(r.series.t[k]).R, R);
    EXPECT_NEAR(r.series.orientation_error[k], e, 1e-15);
    worst = std::max(worst, e);
    sq += e * e;
  }
  EXPECT_EQ(r.summary.orientation_error_max, worst);
  EXPECT_NEAR(r.summary.orientation_error_rms, std::sqrt(sq / static_cast<double>(r.series.t.size())), 1e-18);
  EXPECT_LT(r.summary.orientation_error_max, 1e-9);
  EXPECT_LT(r.summary.path_error_max, 1e-9);
  // A position task measures no orientation.
  const RunRecord line = execute_run(load_catalogue_problem("panda-line"), MethodSpec{"hs-pinv", "hs-pinv", {}}, o);
  EXPECT_TRUE(line.series.orientation_error.empty());
  EXPECT_EQ(line.summary.orientation_error_max, 0.0);
}

// The smooth-start circle: rates against central differences of its points, continuous across the
// ramp's end, from rest, and at the constant rate after it.
TEST(SmoothStartCircle, RatesAreTheDerivativesOfItsPoints) {
  const Problem p = load_catalogue_problem("panda-circle");
  const Path& c = *p.path;
  ASSERT_EQ(c.breaks(), (std::vector<double>{0.0, 0.5, 4.0}));
  const double h = 1e-6;
  for (double t : {0.05, 0.25, 0.45, 0.7, 2.0, 3.9}) {
    const int k = c.piece_at(t);
    const PathPoint a = c.eval(t, k), m = c.eval(t - h, k), q = c.eval(t + h, k);
    EXPECT_LT(((q.x - m.x) / (2 * h) - a.xd).norm(), 1e-8) << t;
    EXPECT_LT(((q.xd - m.xd) / (2 * h) - a.xdd).norm(), 1e-6) << t;
  }
  const PathPoint l = c.eval(0.5, 0), r = c.eval(0.5, 1);
  EXPECT_LT((l.x - r.x).norm() + (l.xd - r.xd).norm() + (l.xdd - r.xdd).norm(), 1e-12);
  EXPECT_LT(c.eval(0.0).xd.norm(), 1e-15);
  // One revolution of 2 pi 0.15 m at a constant speed v after the ramp (which covers v * ramp / 2).
  const double v = 2 * std::numbers::pi * 0.15 / (4.0 - 0.25);
  EXPECT_NEAR(c.eval(2.0).xd.norm(), v, 1e-12);
  EXPECT_LT((c.eval(4.0, 1).x - c.eval(0.0).x).norm(), 1e-12);
}

}  // namespace
}  // namespace rrb
