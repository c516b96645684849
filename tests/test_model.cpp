// Unit tests of the planar-chain model (problems/model/: the chain, its derivatives, inverse
// kinematics) against independent references: finite differences of the kinematics and energies,
// the Lagrangian (Christoffel) form of the equations of motion, an energy balance along a simulated
// motion and the textbook two-link arm.
#include "problems/model/inverse_kinematics.hpp"
#include "problems/model/planar_chain.hpp"
#include "problems/model/planar_chain_derivatives.hpp"
#include "planar_chain_cases.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace {

using namespace rrb::testing;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;
using rrb::ChainWorkspace;
using rrb::Matrix2Xd;
using rrb::PlanarChain;

// ---------------------------------------------------------------------------------------------
// 1. Kinematics: J by central differences of end_effector; J_dot q_dot by differences of J q_dot.

TEST(PlanarChainKinematics, JacobianMatchesFiniteDifferencesOfEndEffector) {
  std::mt19937 rng(1001);
  const double step = 1e-6, tol = 1e-8;
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    const int n = c.dof();
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, n, -kPi, kPi);
      Vector2d x;
      Matrix2Xd J(2, n);
      rrb::jacobian(c, q, ws, J, &x);
      EXPECT_LE((x - rrb::end_effector(c, q, ws)).norm(), 1e-14);
      for (int j = 0; j < n; ++j) {
        VectorXd qp = q, qm = q;
        qp[j] += step;
        qm[j] -= step;
        const Vector2d fd = (rrb::end_effector(c, qp, ws) - rrb::end_effector(c, qm, ws)) / (2.0 * step);
        EXPECT_LE((J.col(j) - fd).norm(), tol) << "column " << j;
      }
    }
  }
}

TEST(PlanarChainKinematics, EndEffectorMatchesDirectSumOfLinks) {
  // Independent forward kinematics: X = sum_i l_i (cos phi_i, sin phi_i).
  std::mt19937 rng(1002);
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, c.dof(), -kPi, kPi);
      Vector2d x = Vector2d::Zero();
      double phi = 0.0;
      for (int i = 0; i < c.dof(); ++i) {
        phi += q[i];
        x += c.links[i].length * Vector2d(std::cos(phi), std::sin(phi));
      }
      EXPECT_LE((rrb::end_effector(c, q, ws) - x).norm(), 1e-12);
    }
  }
}

TEST(PlanarChainKinematics, JacobianDotTimesQdMatchesFiniteDifferences) {
  std::mt19937 rng(1003);
  const double step = 1e-6, tol = 1e-7;
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    const int n = c.dof();
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, n, -kPi, kPi);
      const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
      // d/ds [J(q + s qd)] qd at s = 0.
      const VectorXd qp = q + step * qd, qm = q - step * qd;
      const Vector2d fd = (jac(c, qp, ws) * qd - jac(c, qm, ws) * qd) / (2.0 * step);
      const Vector2d a = rrb::jacobian_dot_times_qd(c, q, qd, ws);
      EXPECT_LE((a - fd).norm(), tol * std::max(1.0, fd.norm()))
          << "analytic " << a.transpose() << " fd " << fd.transpose();
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 2. Mass matrix: symmetric, positive definite, and 0.5 qd^T M qd equals the kinetic energy.

TEST(PlanarChainDynamics, MassMatrixSymmetricPositiveDefinite) {
  std::mt19937 rng(2001);
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, c.dof(), -kPi, kPi);
      const MatrixXd M = mass_matrix(c, q, ws);
      EXPECT_LE(max_abs(M - M.transpose()), 1e-14 * max_abs(M));
      Eigen::LLT<MatrixXd> llt(M);
      EXPECT_EQ(llt.info(), Eigen::Success);
      Eigen::SelfAdjointEigenSolver<MatrixXd> eig(M);
      ASSERT_EQ(eig.info(), Eigen::Success);
      EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    }
  }
}

TEST(PlanarChainDynamics, MassMatrixQuadraticFormEqualsKineticEnergy) {
  std::mt19937 rng(2002);
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, c.dof(), -kPi, kPi);
      const VectorXd qd = random_vector(rng, c.dof(), -2.0, 2.0);
      const MatrixXd M = mass_matrix(c, q, ws);
      const double T = rrb::kinetic_energy(c, q, qd, ws);
      EXPECT_NEAR(0.5 * qd.dot(M * qd), T, 1e-12 * std::max(1.0, T));
      EXPECT_GT(T, 0.0);
    }
  }
}

TEST(PlanarChainDynamics, KineticEnergyMatchesIndependentComVelocities) {
  // T = sum 0.5 m |v_com|^2 + 0.5 I omega^2 with v_com = J_com qd from finite differences of
  // COM positions computed here from scratch.
  std::mt19937 rng(2003);
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    const int n = c.dof();
    ChainWorkspace ws(c);
    auto coms = [&](const VectorXd& q) {
      Matrix2Xd r(2, n);
      Vector2d p = Vector2d::Zero();
      double phi = 0.0;
      for (int i = 0; i < n; ++i) {
        phi += q[i];
        const Vector2d u(std::cos(phi), std::sin(phi));
        r.col(i) = p + c.links[i].com * u;
        p += c.links[i].length * u;
      }
      return r;
    };
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, n, -kPi, kPi);
      const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
      const double step = 1e-6;
      const Matrix2Xd v = (coms(q + step * qd) - coms(q - step * qd)) / (2.0 * step);
      double T = 0.0, omega = 0.0;
      for (int i = 0; i < n; ++i) {
        omega += qd[i];
        T += 0.5 * c.links[i].mass * v.col(i).squaredNorm() + 0.5 * c.links[i].inertia * omega * omega;
      }
      EXPECT_NEAR(rrb::kinetic_energy(c, q, qd, ws), T, 1e-7 * std::max(1.0, T));
      // Potential energy from the same independent COM positions.
      const Matrix2Xd r = coms(q);
      double V = 0.0;
      for (int i = 0; i < n; ++i) V -= c.links[i].mass * c.gravity.dot(r.col(i));
      EXPECT_NEAR(rrb::potential_energy(c, q, ws), V, 1e-12 * std::max(1.0, std::abs(V)));
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 3. Bias forces against the Lagrangian form: h_i = sum_jk c_ijk qd_j qd_k + g_i.

TEST(PlanarChainDynamics, BiasForcesMatchChristoffelForm) {
  std::mt19937 rng(3001);
  const double step = 1e-6;
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    const int n = c.dof();
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, n, -kPi, kPi);
      const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
      // dM[k] = dM/dq_k by central differences; g = grad V by central differences.
      std::vector<MatrixXd> dM(static_cast<std::size_t>(n));
      VectorXd g(n);
      for (int k = 0; k < n; ++k) {
        VectorXd qp = q, qm = q;
        qp[k] += step;
        qm[k] -= step;
        dM[static_cast<std::size_t>(k)] = (mass_matrix(c, qp, ws) - mass_matrix(c, qm, ws)) / (2.0 * step);
        g[k] = (rrb::potential_energy(c, qp, ws) - rrb::potential_energy(c, qm, ws)) / (2.0 * step);
      }
      auto dm = [&](int i, int j, int k) { return dM[static_cast<std::size_t>(k)](i, j); };
      VectorXd ref(n);
      for (int i = 0; i < n; ++i) {
        double v = g[i];
        for (int j = 0; j < n; ++j)
          for (int k = 0; k < n; ++k) v += 0.5 * (dm(i, j, k) + dm(i, k, j) - dm(j, k, i)) * qd[j] * qd[k];
        ref[i] = v;
      }
      const VectorXd h = bias(c, q, qd, ws);
      const double scale = std::max(1.0, max_abs(ref));
      EXPECT_LE(max_abs(h - ref), 1e-6 * scale) << "h   " << h.transpose() << "\nref " << ref.transpose();
      // Gravity alone: bias forces at rest are the gradient of the potential energy.
      const VectorXd h0 = bias(c, q, VectorXd::Zero(n), ws);
      EXPECT_LE(max_abs(h0 - g), 1e-6 * std::max(1.0, max_abs(g)))
          << "h(qd=0) " << h0.transpose() << "\ngrad V  " << g.transpose();
    }
  }
}

TEST(PlanarChainDynamics, NoGravityMeansNoStaticBias) {
  std::mt19937 rng(3002);
  for (const auto& tc : test_chains()) {
    if (tc.chain.gravity.norm() != 0.0) continue;
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, c.dof(), -kPi, kPi);
      EXPECT_LE(max_abs(bias(c, q, VectorXd::Zero(c.dof()), ws)), 1e-12);
      EXPECT_NEAR(rrb::potential_energy(c, q, ws), 0.0, 1e-15);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// 4. RNEA consistency with CRBA: tau = M qdd + h, and M from unit accelerations.

TEST(PlanarChainDynamics, InverseDynamicsEqualsMassMatrixTimesQddPlusBias) {
  std::mt19937 rng(4001);
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    const int n = c.dof();
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, n, -kPi, kPi);
      const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
      const VectorXd qdd = random_vector(rng, n, -5.0, 5.0);
      const VectorXd tau = rnea(c, q, qd, qdd, ws);
      const VectorXd ref = mass_matrix(c, q, ws) * qdd + bias(c, q, qd, ws);
      const double scale = std::max(1.0, max_abs(ref));
      EXPECT_LE(max_abs(tau - ref), 1e-10 * scale) << "tau " << tau.transpose() << "\nref " << ref.transpose();
    }
  }
}

TEST(PlanarChainDynamics, MassMatrixColumnsFromUnitAccelerationRnea) {
  std::mt19937 rng(4002);
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    const int n = c.dof();
    ChainWorkspace ws(c);
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, n, -kPi, kPi);
      const VectorXd zero = VectorXd::Zero(n);
      const VectorXd tau0 = rnea(c, q, zero, zero, ws);
      MatrixXd Mr(n, n);
      for (int j = 0; j < n; ++j) Mr.col(j) = rnea(c, q, zero, VectorXd::Unit(n, j), ws) - tau0;
      const MatrixXd M = mass_matrix(c, q, ws);
      EXPECT_LE(max_abs(M - Mr), 1e-10 * max_abs(M)) << "CRBA\n" << M << "\nRNEA\n" << Mr;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Inverse kinematics (problems/model/inverse_kinematics.hpp): each helper against the forward
// kinematics it inverts.

// The one-pass stage gives what the separate functions give (each checked above against an
// independent reference), at states visited in turn, so that nothing carries over from the last.
TEST(PlanarChainStage, OnePassEqualsTheSeparateFunctions) {
  std::mt19937 rng(2601);
  for (const auto& tc : test_chains()) {
    SCOPED_TRACE(tc.name);
    const PlanarChain& c = tc.chain;
    const int n = c.dof();
    ChainWorkspace ws(c), apart(c);
    Matrix2Xd J(2, n);
    MatrixXd M(n, n);
    VectorXd h(n);
    Vector2d x, Jdqd;
    for (int s = 0; s < kStates; ++s) {
      const VectorXd q = random_vector(rng, n, -kPi, kPi), qd = random_vector(rng, n, -2.0, 2.0);
      rrb::planar_stage(c, q, qd, ws, x, J, Jdqd, M, h);
      Vector2d x_apart;
      Matrix2Xd J_apart(2, n);
      rrb::jacobian(c, q, apart, J_apart, &x_apart);
      EXPECT_EQ(x, x_apart);
      EXPECT_EQ(J, J_apart);
      EXPECT_EQ(Jdqd, rrb::jacobian_dot_times_qd(c, q, qd, apart));
      EXPECT_EQ(M, mass_matrix(c, q, apart));
      EXPECT_EQ(h, bias(c, q, qd, apart));
    }
  }
}

TEST(PlanarChainInverseKinematics, HelpersInvertTheForwardKinematics) {
  std::mt19937 rng(23);
  for (const auto& [name, c] : test_chains()) {
    const int n = c.dof();
    ChainWorkspace ws(c);
    for (int k = 0; k < kStates; ++k) {
      const VectorXd q = random_vector(rng, n, -2.5, 2.5);
      const Vector2d x = rrb::end_effector(c, q, ws);
      // Gauss-Newton projection from a nearby configuration lands on x.
      VectorXd moved = q + random_vector(rng, n, -0.05, 0.05);
      ASSERT_TRUE(rrb::project_to_point(c, x, moved, ws)) << name;
      EXPECT_LE((rrb::end_effector(c, moved, ws) - x).norm(), 1e-10) << name;
      // The closed-form last two joints recover the tip, with the elbow's sign.
      if (n > 2) {
        VectorXd completed;
        ASSERT_TRUE(rrb::complete_last_two(c, q.head(n - 2), x, q[n - 1], completed)) << name;
        EXPECT_LE((rrb::end_effector(c, completed, ws) - x).norm(), 1e-9) << name;
        EXPECT_EQ(completed.head(n - 2), q.head(n - 2)) << name;
        EXPECT_EQ(completed[n - 1] < 0, q[n - 1] < 0) << name;
        // Out of reach of the last two links.
        const Vector2d far = x + Vector2d(100.0, 0.0);
        EXPECT_FALSE(rrb::complete_last_two(c, q.head(n - 2), far, 1.0, completed)) << name;
      }
      // Minimum-norm rates: J q_dot = xd, and q_dot in the row space of J.
      const Vector2d xd = random_vector(rng, 2, -1.0, 1.0);
      const VectorXd qd = rrb::min_norm_rates(c, q, xd, ws);
      const Matrix2Xd J = jac(c, q, ws);
      EXPECT_LE((J * qd - xd).norm(), 1e-10 * (1.0 + qd.norm())) << name;
      const Eigen::Vector2d y = (J * J.transpose()).ldlt().solve(J * qd);
      EXPECT_LE((qd - J.transpose() * y).norm(), 1e-9 * (1.0 + qd.norm())) << name;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Dynamics derivatives by dual numbers (problems/model/planar_chain_derivatives.hpp) against
// central differences of the Newton-Euler recursion.

TEST(PlanarChainDerivatives, DynamicsDerivativesMatchCentralDifferences) {
  std::mt19937 rng(3);
  for (const auto& [name, c] : test_chains()) {
    const int n = c.dof();
    ChainWorkspace ws(c);
    const VectorXd q = random_vector(rng, n, -1.5, 1.5), qd = random_vector(rng, n, -1.5, 1.5),
                   qdd = random_vector(rng, n, -1.5, 1.5);
    MatrixXd dq(n, n), dqd(n, n), dqdd(n, n);
    rrb::inverse_dynamics_derivatives(c, q, qd, qdd, dq, dqd, dqdd);
    const MatrixXd M = mass_matrix(c, q, ws);
    EXPECT_LT((dqdd - M).norm(), 1e-12 * M.norm()) << name;  // d tau / d qdd = M, exactly
    const double step = 1e-6;
    for (int which = 0; which < 2; ++which)
      for (int j = 0; j < n; ++j) {
        VectorXd a = which == 0 ? q : qd, b = a;
        a[j] += step;
        b[j] -= step;
        const VectorXd tp = which == 0 ? rnea(c, a, qd, qdd, ws) : rnea(c, q, a, qdd, ws);
        const VectorXd tm = which == 0 ? rnea(c, b, qd, qdd, ws) : rnea(c, q, b, qdd, ws);
        const VectorXd fd = (tp - tm) / (2 * step);
        const VectorXd ex = which == 0 ? VectorXd(dq.col(j)) : VectorXd(dqd.col(j));
        EXPECT_LT((fd - ex).cwiseAbs().maxCoeff(), 1e-7 * (1 + ex.cwiseAbs().maxCoeff()))
            << name << " " << which << " " << j;
      }
  }
}

}  // namespace
