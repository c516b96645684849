// --optimise-start: the chosen start lies on the path's start, and its objective agrees with a
// brute-force scan of the self-motion (n = 3: one angle).
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>

#include "bench/run/start_optimiser.hpp"
#include "problems/io/json_input.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/load_measures.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

// beta of hs-pinv's torque at t = 0 for start q (independent of the optimiser's code path: the
// minimum-norm acceleration by an explicit pseudo-inverse here).
double beta0_scan_value(const Problem& p, const VectorXd& q) {
  RobotWorkspace ws(p.robot);
  Matrix2Xd J(2, 3);
  jacobian(*p.robot.planar(), q, *ws.planar, J);
  const Eigen::Matrix2d A = J * J.transpose();
  const VectorXd qd = J.transpose() * (A.inverse() * p.path->eval(0).xd);
  MatrixXd M(3, 3);
  VectorXd h(3), tau(3), tn(3);
  mass_matrix(*p.robot.planar(), q, *ws.planar, M);
  bias_forces(*p.robot.planar(), q, qd, *ws.planar, h);
  const Vector2d b = p.path->eval(0).xdd - jacobian_dot_times_qd(*p.robot.planar(), q, qd, *ws.planar);
  tau = M * (J.transpose() * (A.inverse() * b)) + h;
  normalised_torque(p.robot, tau, tn);
  return load_deviation(tn);
}

TEST(OptimiseStart, ChosenStartIsOnThePathAndMatchesAScan) {
  const Problem p = load_catalogue_problem("paper-3r");
  const StartResult r = optimise_start(p, {});
  RobotWorkspace ws(p.robot);
  EXPECT_LT((end_effector(*p.robot.planar(), r.problem.q0, *ws.planar) - p.path->eval(0).x).norm(), 1e-9);
  const double chosen = r.info["value_chosen"].get<double>();
  EXPECT_LE(chosen, r.info["value_given"].get<double>());
  EXPECT_NEAR(chosen, beta0_scan_value(p, r.problem.q0), 1e-9);  // the reported value is the start's
  // Scan the self-motion: q_0 over [-pi, pi], the last two joints by inverse kinematics on the
  // given elbow branch, written out here.
  const Vector2d x0 = p.path->eval(0).x;
  double best = 1e9;
  for (int i = 0; i <= 20000; ++i) {
    const double q1 = -std::numbers::pi + 2 * std::numbers::pi * i / 20000.0;
    const Vector2d r2 = x0 - Vector2d(std::cos(q1), std::sin(q1));
    const double c = (r2.squaredNorm() - 2.0) / 2.0;
    if (std::abs(c) > 1) continue;
    const double q3 = std::acos(c);  // the given q0 has q3 > 0
    const double phi2 = std::atan2(r2.y(), r2.x()) - std::atan2(std::sin(q3), 1 + std::cos(q3));
    VectorXd q(3);
    q << q1, phi2 - q1, q3;
    best = std::min(best, beta0_scan_value(p, q));
  }
  EXPECT_LT(chosen, best + 0.01) << "scan minimum " << best;
  // The scan has a finite grid: the optimiser may land slightly below its best point, not far.
  EXPECT_GT(chosen, best - 1e-3) << "far below the scan's minimum: the scan or the objective is wrong";
  std::cout << "beta0: given " << r.info["value_given"] << ", chosen " << chosen << ", scan minimum " << best << "\n";
}

TEST(OptimiseStart, PeakObjectiveAndBadInput) {
  const Problem p = load_catalogue_problem("paper-3r");
  StartSearch s;
  s.objective = "peak";
  s.max_evaluations = 60;
  const StartResult r = optimise_start(p, s);
  EXPECT_LE(r.info["value_chosen"].get<double>(), r.info["value_given"].get<double>());
  s.objective = "median";
  EXPECT_THROW(optimise_start(p, s), InputError);
  s.objective = "beta0";
  s.method = "no-such-method";
  EXPECT_THROW(optimise_start(p, s), InputError);
}

}  // namespace
}  // namespace rrb
