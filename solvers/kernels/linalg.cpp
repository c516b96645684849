#include "solvers/kernels/linalg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rrb {

double TaskLQ::factorise(const Eigen::Ref<const Eigen::Matrix<double, 2, Eigen::Dynamic>>& J) {
  l11_ = J.row(0).norm();
  if (!(l11_ > 0.0)) return 0.0;
  q1_ = J.row(0).transpose() / l11_;
  l21_ = q1_.dot(J.row(1));
  q2_ = J.row(1).transpose() - l21_ * q1_;
  const double c = q1_.dot(q2_);  // re-orthogonalise once ("twice is enough")
  q2_ -= c * q1_;
  l21_ += c;
  l22_ = q2_.norm();
  if (!(l22_ > 0.0)) return 0.0;
  q2_ /= l22_;
  // Singular values of L (those of J): s1 s2 = |det L|, s1^2 + s2^2 = |L|_F^2.
  const double det = l11_ * l22_;
  const double fro2 = l11_ * l11_ + l21_ * l21_ + l22_ * l22_;
  const double smax2 = 0.5 * (fro2 + std::sqrt(std::max(0.0, fro2 * fro2 - 4.0 * det * det)));
  const double smax = std::sqrt(smax2);
  return (det / smax) / smax;
}

void TaskLQ::min_norm_solve(const Eigen::Vector2d& b, Eigen::Ref<Eigen::VectorXd> x) const {
  // J x = L Q x = b with x in the row space: x = Q^T y, L y = b.
  const double y1 = b[0] / l11_;
  const double y2 = (b[1] - l21_ * y1) / l22_;
  x = y1 * q1_ + y2 * q2_;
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
