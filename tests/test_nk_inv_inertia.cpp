// nk-inv-inertia against an independent KKT solve of  min tau^T M^-1 tau  s.t.  J q_ddot = b.
// Everything else it promises is checked by the parameterised tests in test_methods.cpp.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <random>

#include "problems/io/problem_file.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

TEST(NkInvInertia, MatchesTheKktSolution) {
  for (const char* name : {"paper-3r", "chain-4-gravity", "chain-8-gravity"}) {
    const Problem p = load_catalogue_problem(name);
    const int n = p.robot.dof();
    MadeMethod m = method_registry().make("nk-inv-inertia", {});
    m.method->reset(p);
    RobotWorkspace ws(p.robot);
    StageData s(p);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.2, 1.2);
    double worst = 0;
    for (int trial = 0; trial < 25; ++trial) {
      const VectorXd q = p.q0 + VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
      const VectorXd qd = VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
      evaluate_stage(p, 0.2, 0, q, qd, ws, s);
      VectorXd qdd(n), tau(n);
      if (!m.method->evaluate(s, qdd, tau).ok()) continue;  // a singular state
      // Stationarity of (M q + h)^T M^-1 (M q + h) + 2 lambda^T (J q - b): M q + h + J^T lambda = 0.
      MatrixXd K = MatrixXd::Zero(n + 2, n + 2);
      K.topLeftCorner(n, n) = s.M;
      K.topRightCorner(n, 2) = s.J.transpose();
      K.bottomLeftCorner(2, n) = s.J;
      VectorXd rhs(n + 2);
      rhs << -s.h, s.b;
      const VectorXd ref = K.fullPivLu().solve(rhs).head(n);
      worst = std::max(worst, (qdd - ref).norm() / (1 + ref.norm()));
      // Its cost is not above that of hs-inertia-pinv's solution (a feasible competitor).
      MadeMethod other = method_registry().make("hs-inertia-pinv", {});
      other.method->reset(p);
      VectorXd q2(n), t2(n);
      ASSERT_TRUE(other.method->evaluate(s, q2, t2).ok());
      const Eigen::LLT<MatrixXd> llt(s.M);
      EXPECT_LE(tau.dot(llt.solve(tau)), t2.dot(llt.solve(t2)) * (1 + 1e-12) + 1e-12);
    }
    EXPECT_LT(worst, 1e-9) << name;
  }
}

}  // namespace
}  // namespace rrb
