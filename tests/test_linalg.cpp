// Cholesky (solvers/kernels/linalg.hpp) against Eigen's LLT: random symmetric positive-definite
// matrices of the fixed-size path (n = 1..8) and of Eigen's blocked path above it, and matrices that
// are not positive definite, which compute() must report.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "solvers/kernels/linalg.hpp"

namespace rrb {
namespace {

using Eigen::MatrixXd;

// A random SPD matrix with eigenvalues in [lo, hi] (condition number up to hi / lo).
MatrixXd random_spd(int n, std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), e(std::log(lo), std::log(hi));
  const MatrixXd X = MatrixXd::NullaryExpr(n, n, [&](Eigen::Index, Eigen::Index) { return u(rng); });
  const Eigen::HouseholderQR<MatrixXd> qr(X);
  const MatrixXd Q = qr.householderQ();
  const Eigen::VectorXd d = Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return std::exp(e(rng)); });
  MatrixXd A = Q * d.asDiagonal() * Q.transpose();
  return 0.5 * (A + A.transpose());
}

const int kSizes[] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 12, 20, 40};

TEST(Cholesky, MatchesEigenLLTOnRandomSpdMatrices) {
  std::mt19937 rng(11);
  for (int n : kSizes)
    for (int trial = 0; trial < 50; ++trial) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", trial " + std::to_string(trial));
      const MatrixXd A = random_spd(n, rng, trial % 2 ? 1e-3 : 0.1, 10.0);
      const Eigen::LLT<MatrixXd> ref(A);
      ASSERT_EQ(ref.info(), Eigen::Success);
      // Only the lower triangle may be read: NaN above it.
      MatrixXd A_lower = A;
      A_lower.triangularView<Eigen::StrictlyUpper>().setConstant(std::numeric_limits<double>::quiet_NaN());
      Cholesky c(n);
      ASSERT_TRUE(c.compute(A_lower));
      const MatrixXd L = c.matrixL(), L_ref = ref.matrixL();
      EXPECT_LE((L - L_ref).norm(), 1e-12 * L_ref.norm());
      EXPECT_LE((L * L.transpose() - A).norm(), 1e-13 * A.norm());
      const MatrixXd U = c.matrixU();
      EXPECT_EQ((U - L.transpose()).norm(), 0.0);
      // solveInPlace on a matrix and on a vector.
      MatrixXd B = MatrixXd::NullaryExpr(n, 3, [&](Eigen::Index, Eigen::Index) { return static_cast<double>(1 + rng() % 7); });
      const MatrixXd X_ref = ref.solve(B);
      c.solveInPlace(B);
      EXPECT_LE((B - X_ref).norm(), 1e-9 * X_ref.norm());
      Eigen::VectorXd b = Eigen::VectorXd::Ones(n);
      c.solveInPlace(b);
      EXPECT_LE((A * b - Eigen::VectorXd::Ones(n)).norm(), 1e-9 * std::sqrt(n) * A.norm() * b.norm());
      // The same object again, on another matrix: no state left from the last call.
      const MatrixXd A2 = random_spd(n, rng, 0.5, 2.0);
      ASSERT_TRUE(c.compute(A2));
      const MatrixXd L2 = c.matrixL(), L2_ref = Eigen::LLT<MatrixXd>(A2).matrixL();
      EXPECT_LE((L2 - L2_ref).norm(), 1e-12 * L2_ref.norm());
    }
}

TEST(Cholesky, ReportsMatricesThatAreNotPositiveDefinite) {
  std::mt19937 rng(5);
  for (int n : kSizes) {
    SCOPED_TRACE("n = " + std::to_string(n));
    Cholesky c(n);
    // Indefinite: an SPD matrix with one eigenvalue made negative, at every position of the order.
    for (int trial = 0; trial < 20; ++trial) {
      const MatrixXd A = random_spd(n, rng, 0.1, 10.0);
      Eigen::SelfAdjointEigenSolver<MatrixXd> es(A);
      Eigen::VectorXd d = es.eigenvalues();
      d[trial % n] = -d[trial % n];
      const MatrixXd B = es.eigenvectors() * d.asDiagonal() * es.eigenvectors().transpose();
      EXPECT_FALSE(c.compute(B));
      EXPECT_NE(Eigen::LLT<MatrixXd>(B).info(), Eigen::Success);  // Eigen agrees
    }
    // A negative last pivot only: the rest of the factor is fine.
    MatrixXd D = MatrixXd::Identity(n, n);
    D(n - 1, n - 1) = -1.0;
    EXPECT_FALSE(c.compute(D));
    EXPECT_FALSE(c.compute(MatrixXd::Zero(n, n)));
    // NaN and infinity (Eigen's LLT lets a NaN pivot through).
    MatrixXd N = MatrixXd::Identity(n, n);
    N(n - 1, n - 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_FALSE(c.compute(N));
    N(n - 1, n - 1) = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(c.compute(N));
    // And positive definite again afterwards.
    EXPECT_TRUE(c.compute(MatrixXd::Identity(n, n)));
    EXPECT_EQ((MatrixXd(c.matrixL()) - MatrixXd::Identity(n, n)).norm(), 0.0);
  }
}

TEST(Cholesky, EmptyMatrix) {
  Cholesky c(0);
  EXPECT_TRUE(c.compute(MatrixXd(0, 0)));
}

}  // namespace
}  // namespace rrb
