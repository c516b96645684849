#include "solvers/kernels/linalg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/SVD>

namespace rrb {

double TaskLQ::factorise(const Eigen::Ref<const Eigen::MatrixXd>& J) {
  const Eigen::Index m = J.rows();
  l_.setZero();
  for (Eigen::Index i = 0; i < m; ++i) {
    auto v = qt_.col(i);
    v = J.row(i).transpose();
    for (int pass = 0; pass < 2; ++pass)
      for (Eigen::Index j = 0; j < i; ++j) {
        const double c = qt_.col(j).dot(v);
        v -= c * qt_.col(j);
        l_(i, j) += c;
      }
    l_(i, i) = v.norm();
    if (!(l_(i, i) > 0.0)) return 0.0;
    v /= l_(i, i);
  }
  if (m == 1) return 1.0;
  if (m == 2) {
    // Singular values of L (those of J): s1 s2 = |det L|, s1^2 + s2^2 = |L|_F^2.
    const double det = l_(0, 0) * l_(1, 1);
    const double fro2 = l_.squaredNorm();
    const double smax2 = 0.5 * (fro2 + std::sqrt(std::max(0.0, fro2 * fro2 - 4.0 * det * det)));
    const double smax = std::sqrt(smax2);
    return (det / smax) / smax;
  }
  const Eigen::JacobiSVD<SmallMatrix, Eigen::NoQRPreconditioner> svd(l_);
  const auto& sv = svd.singularValues();
  return sv[0] > 0.0 ? sv[m - 1] / sv[0] : 0.0;
}

void TaskLQ::min_norm_solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const {
  // J x = L Q x = b with x in the row space: x = Q^T y, L y = b.
  y_ = l_.triangularView<Eigen::Lower>().solve(b);
  x.noalias() = qt_ * y_;
}

void qr_least_squares(const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& b,
                      Eigen::Ref<Eigen::VectorXd> work, Eigen::Ref<Eigen::VectorXd> x) {
  // A P = Q R: R (P^T x) = (Q^T b)_head.
  const Eigen::Index n = qr.cols();
  work = b;
  for (Eigen::Index k = 0; k < n; ++k) apply_reflector(qr, k, work);  // Q^T b = H_(n-1) ... H_0 b
  qr.matrixR().topLeftCorner(n, n).triangularView<Eigen::Upper>().solveInPlace(work.head(n));
  const auto& perm = qr.colsPermutation().indices();
  for (Eigen::Index i = 0; i < n; ++i) x[perm[i]] = work[i];
}

void LuRcond::resize(int n) {
  v_.resize(n);
  w_.resize(n);
  sign_.resize(n);
  old_sign_.resize(n);
}

void LuRcond::solve(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  // P A = L U: A^-1 v = U^-1 L^-1 P v.
  w_.noalias() = lu.permutationP() * v_;
  lu.matrixLU().triangularView<Eigen::UnitLower>().solveInPlace(w_);
  lu.matrixLU().triangularView<Eigen::Upper>().solveInPlace(w_);
  v_ = w_;
}

void LuRcond::solve_transposed(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  // A^T = U^T L^T P: A^-T v = P^T L^-T U^-T v.
  lu.matrixLU().triangularView<Eigen::Upper>().transpose().solveInPlace(v_);
  lu.matrixLU().triangularView<Eigen::UnitLower>().transpose().solveInPlace(v_);
  w_.noalias() = lu.permutationP().transpose() * v_;
  v_ = w_;
}

double LuRcond::inverse_norm1(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu) {
  const Eigen::Index n = lu.rows();
  v_.setConstant(1.0 / static_cast<double>(n));
  solve(lu);
  double lower_bound = v_.lpNorm<1>();
  if (n == 1) return lower_bound;
  // Gradient ascent towards the simplex vertex e_j that maximises |A^-1 e_j|_1.
  double old_lower_bound = lower_bound;
  Eigen::Index j = -1, old_j = -1;
  for (int k = 0; k < 4; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) sign_[i] = v_[i] < 0.0 ? -1.0 : 1.0;
    if (k > 0 && sign_ == old_sign_) break;  // stagnated
    v_ = sign_;
    solve_transposed(lu);
    v_.cwiseAbs().maxCoeff(&j);
    if (j == old_j) break;  // stagnated
    v_.setUnit(j);
    solve(lu);
    lower_bound = v_.lpNorm<1>();
    if (lower_bound <= old_lower_bound) break;  // no increase
    old_sign_ = sign_;
    old_j = j;
    old_lower_bound = lower_bound;
  }
  // Higham's independent estimate from a vector of alternating sign and slowly growing magnitude.
  double alternating = 1.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    v_[i] = alternating * (1.0 + static_cast<double>(i) / static_cast<double>(n - 1));
    alternating = -alternating;
  }
  solve(lu);
  const double alternate_lower_bound = (2.0 * v_.lpNorm<1>()) / (3.0 * static_cast<double>(n));
  return std::max(lower_bound, alternate_lower_bound);
}

double LuRcond::estimate(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, double a_norm1) {
  if (lu.rows() == 0) return std::numeric_limits<double>::infinity();
  if (a_norm1 == 0.0) return 0.0;
  if (lu.rows() == 1) return 1.0;
  const double inv = inverse_norm1(lu);
  return inv == 0.0 ? 0.0 : (1.0 / inv) / a_norm1;
}

}  // namespace rrb
