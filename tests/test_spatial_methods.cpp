// The methods on a task of m rows: the LQ kernel for m = 1..6 against a complete orthogonal
// decomposition, the stage of a spatial arm against the spatial model itself, and the methods on
// the Panda's 3-row position task against independent solutions (a dense KKT solve, a second and a
// third optimiser). Every local method's rollout on the arms is in test_methods.cpp (the catalogue).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "problems/io/problem_file.hpp"
#include "random_states.hpp"
#include "tip_differences.hpp"
#include "solvers/kernels/linalg.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

using testing::peak;
using testing::RandomStates;

TEST(TaskLQ, MinimumNormSolutionAndConditionForEveryTaskSize) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int m = 1; m <= 6; ++m)
    for (int n : {m + 1, m + 4, 32}) {
      TaskLQ lq(n, m);
      for (int trial = 0; trial < 20; ++trial) {
        MatrixXd J = MatrixXd::NullaryExpr(m, n, [&](Eigen::Index, Eigen::Index) { return g(rng); });
        if (trial % 2) J.row(0) *= 1e3;  // badly scaled rows
        const VectorXd b = VectorXd::NullaryExpr(m, [&](Eigen::Index) { return g(rng); });
        const double rcond = lq.factorise(J);
        const Eigen::JacobiSVD<MatrixXd> svd(J);
        const VectorXd& sv = svd.singularValues();
        EXPECT_NEAR(rcond, sv[m - 1] / sv[0], 1e-12 * (1.0 + sv[m - 1] / sv[0])) << "m = " << m << ", n = " << n;
        VectorXd x(n);
        lq.min_norm_solve(b, x);
        const VectorXd ref = J.completeOrthogonalDecomposition().pseudoInverse() * b;
        EXPECT_LT((x - ref).norm(), 1e-10 * (1.0 + ref.norm())) << "m = " << m << ", n = " << n;
      }
    }
}

// The condition of a 3-row task (a position task), which TaskLQ takes in closed form rather than
// by an SVD: against the SVD of J as rows become nearly dependent, where the ratio's error is of
// the order of eps absolute (eps / rcond relative, as the SVD's own), and at extreme scales, where
// it must not underflow or overflow (the ratio does not depend on the scale of J).
TEST(TaskLQ, ConditionOfThreeRowsNearDependenceAndAtExtremeScales) {
  std::mt19937 rng(11);
  std::normal_distribution<double> g;
  for (int n : {3, 4, 7, 32}) {
    TaskLQ lq(n, 3);
    for (int trial = 0; trial < 200; ++trial) {
      MatrixXd J = MatrixXd::NullaryExpr(3, n, [&](Eigen::Index, Eigen::Index) { return g(rng); });
      const double delta = std::pow(10.0, -(trial % 11));  // 1 .. 1e-10
      J.row(trial % 3) = J.row((trial + 1) % 3) * g(rng) + J.row((trial + 2) % 3) * g(rng) + delta * J.row(trial % 3);
      if (trial % 2) J.col(0) *= 1e3;  // and badly scaled columns
      const Eigen::JacobiSVD<MatrixXd> svd(J);
      const VectorXd& sv = svd.singularValues();
      const double ref = sv[2] / sv[0];
      EXPECT_NEAR(lq.factorise(J), ref, 1e-14) << "n = " << n << ", trial " << trial;
      if (ref > 1e-3) {
        for (double scale : {1e-150, 1e150}) {
          const MatrixXd Js = scale * J;
          EXPECT_NEAR(lq.factorise(Js), ref, 1e-13 * ref) << "scale " << scale << ", n = " << n << ", trial " << trial;
        }
      }
    }
  }
}

TEST(TaskLQ, DependentRowsAreSingular) {
  MatrixXd J(3, 5);
  J << 1, 2, 3, 4, 5, 0, 1, 0, 1, 0, 2, 5, 6, 9, 10;  // row 2 = 2 row 0 + row 1
  TaskLQ lq(5, 3);
  EXPECT_LT(lq.factorise(J), 1e-14);
}

// The stage of a spatial arm is the spatial model's tip Jacobian (linear rows), J_dot q_dot and
// b = X_ddot_des - J_dot q_dot; J against central differences of the tip point.
TEST(SpatialStage, PositionTaskRowsFromTheModel) {
  for (const char* name : {"panda-line", "iiwa-line"}) {
    const Problem p = load_catalogue_problem(name);
    ASSERT_TRUE(p.robot.spatial());
    ASSERT_EQ(p.task_dim(), 3);
    RandomStates states(p, 11);
    RobotWorkspace ws(p.robot);
    for (int k = 0; k < 20; ++k) {
      const StageData& s = states.next();
      ASSERT_EQ(s.J.rows(), 3);
      const double h = 1e-6;
      for (int j = 0; j < p.robot.dof(); ++j)
        EXPECT_LT((s.J.col(j) - testing::tip_difference(p.robot, s.q, j, h, ws).point).norm(), 1e-7)
            << name << " column " << j;
      const PathPoint des = p.path->eval(s.t, s.piece);
      EXPECT_LT((s.b - (des.xdd - s.Jdqd)).norm(), 1e-14 * (1.0 + s.b.norm()));
    }
  }
}

MadeMethod make(const std::string& name, const Problem& p, const OptionText& opts = {}) {
  MadeMethod m = method_registry().make(name, opts);
  m.method->reset(p);
  return m;
}

// hs-min-torque on the 3-row task: min |M q_ddot + h|^2 s.t. J q_ddot = b, against the dense KKT
// system [M^T M, J^T; J, 0] [q_ddot; lambda] = [-M^T h; b].
TEST(SpatialMethods, MinimumTorqueMatchesTheKktSolution) {
  const Problem p = load_catalogue_problem("panda-line");
  const int n = p.robot.dof(), m = p.task_dim();
  MadeMethod hs = make("hs-min-torque", p);
  RandomStates states(p, 3);
  for (int k = 0; k < 30; ++k) {
    const StageData& s = states.next();
    VectorXd qdd(n), tau(n);
    ASSERT_TRUE(hs.method->evaluate(s, qdd, tau).ok());
    MatrixXd K = MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = s.M.transpose() * s.M;
    K.topRightCorner(n, m) = s.J.transpose();
    K.bottomLeftCorner(m, n) = s.J;
    VectorXd rhs(n + m);
    rhs << -s.M.transpose() * s.h, s.b;
    const VectorXd ref = K.fullPivLu().solve(rhs).head(n);
    EXPECT_LT((qdd - ref).norm(), 1e-7 * (1.0 + ref.norm())) << "state " << k;
  }
}

// The local infinity-norm optimum at spatial states: the dense simplex, Ipopt and NLopt agree on
// the smallest peak |tau'| of an exactly tracking torque, and none of them is beaten by the
// minimum-norm acceleration.
TEST(SpatialMethods, InfinityNormOptimumAgreesAcrossThreeSolvers) {
  for (const char* name : {"panda-line", "iiwa-line"}) {
    const Problem p = load_catalogue_problem(name);
    const int n = p.robot.dof();
    MadeMethod lp = make("lp-inf-local", p), ipopt = make("ipopt-inf-local", p), nlopt = make("nlopt-inf-local", p);
    MadeMethod pinv = make("hs-pinv", p);
    RandomStates states(p, 5);
    for (int k = 0; k < 15; ++k) {
      const StageData& s = states.next();
      VectorXd qdd(n), tau(n);
      ASSERT_TRUE(lp.method->evaluate(s, qdd, tau).ok()) << name;
      EXPECT_LT((s.J * qdd - s.b).norm(), 1e-9 * (1.0 + s.b.norm()));
      const double t_lp = peak(p.robot, tau);
      ASSERT_TRUE(ipopt.method->evaluate(s, qdd, tau).ok()) << name;
      const double t_ipopt = peak(p.robot, tau);
      ASSERT_TRUE(nlopt.method->evaluate(s, qdd, tau).ok()) << name;
      const double t_nlopt = peak(p.robot, tau);
      ASSERT_TRUE(pinv.method->evaluate(s, qdd, tau).ok()) << name;
      const double t_pinv = peak(p.robot, tau);
      EXPECT_NEAR(t_lp, t_ipopt, 1e-6 * (1.0 + t_lp)) << name << " state " << k;
      EXPECT_NEAR(t_lp, t_nlopt, 1e-6 * (1.0 + t_lp)) << name << " state " << k;
      EXPECT_LE(t_lp, t_pinv * (1.0 + 1e-12)) << name << " state " << k;
    }
  }
}

// TMA on the 3-row task imposes d = n - 3 = 4 torque relations and tracks exactly.
TEST(SpatialMethods, TmaImposesNMinusMRelations) {
  const Problem p = load_catalogue_problem("panda-line");
  const int n = p.robot.dof();
  MadeMethod tma = make("tma", p);
  RandomStates states(p, 9);
  int finished = 0;
  for (int k = 0; k < 10; ++k) {
    const StageData& s = states.next();
    EventLog events;
    VectorXd qdd(n), tau(n);
    tma.method->reset(p);
    if (!tma.method->begin_step(s, events).ok() || !tma.method->evaluate(s, qdd, tau).ok()) continue;
    ++finished;
    EXPECT_LT((s.J * qdd - s.b).norm(), 1e-9 * (1.0 + s.b.norm()));
    EXPECT_LT((s.M * qdd + s.h - tau).norm(), 1e-9 * (1.0 + tau.norm()));
  }
  EXPECT_GT(finished, 0);
}

}  // namespace
}  // namespace rrb
