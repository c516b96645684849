#include "solvers/kernels/linalg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace rrb {

namespace {

// Cholesky of an N x N matrix whose lower triangle is in l (column-major), in place, through
// A = W D^-1 W^T (the LDL^T form, W = L_unit D): the chain from one column to the next is then a
// division and the trailing update, and the square roots, one per column, come after it,
// independent of one another (with L = W D^-1/2 done column by column, every column waits for a
// square root and then a division: twice the latency at N = 7).
template <int N>
bool cholesky_fixed(double* l) {
  double inv[N];
  for (int j = 0; j < N; ++j) {
    const double* cj = l + j * N;
    const double d = cj[j];
    if (!(d > 0.0) || !(d <= std::numeric_limits<double>::max())) return false;
    inv[j] = 1.0 / d;
    for (int k = j + 1; k < N; ++k) {
      double* const ck = l + k * N;
      const double wk = cj[k] * inv[j];
      for (int i = k; i < N; ++i) ck[i] -= cj[i] * wk;
    }
  }
  for (int j = 0; j < N; ++j) {  // L = W D^-1/2
    double* const cj = l + j * N;
    const double r = std::sqrt(inv[j]);
    for (int i = j; i < N; ++i) cj[i] *= r;
  }
  return true;
}

template <int N>
bool cholesky_fixed(const Eigen::Ref<const Eigen::MatrixXd>& A, double* l) {
  for (int j = 0; j < N; ++j)
    for (int i = j; i < N; ++i) l[i + j * N] = A(i, j);
  return cholesky_fixed<N>(l);
}

}  // namespace

bool Cholesky::compute(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  double* const l = l_.data();
  switch (l_.rows()) {
    case 0:
      return true;
    case 1:
      return cholesky_fixed<1>(A, l);
    case 2:
      return cholesky_fixed<2>(A, l);
    case 3:
      return cholesky_fixed<3>(A, l);
    case 4:
      return cholesky_fixed<4>(A, l);
    case 5:
      return cholesky_fixed<5>(A, l);
    case 6:
      return cholesky_fixed<6>(A, l);
    case 7:
      return cholesky_fixed<7>(A, l);
    case 8:
      return cholesky_fixed<8>(A, l);
    default: {
      l_ = A;
      Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(l_);  // in place, blocked
      return llt.info() == Eigen::Success && l_.diagonal().allFinite();
    }
  }
}

namespace {

// sigma_min / sigma_max of a 3 x 3 lower-triangular L without an iterative SVD (a JacobiSVD per
// factorisation is most of a Panda stage's TaskLQ). The singular values of the cofactor matrix of L
// (adj(L)^T = det(L) L^-T) are s2 s3, s1 s3 and s1 s2, so s3 / s1 = |det L| / (s1 * s1 s2), with s1
// and s1 s2 the largest singular values of L and of its cofactor matrix: square roots of the largest
// eigenvalues of two 3 x 3 Gram matrices (Eigen's closed form). Only largest eigenvalues are used,
// which a Gram matrix determines to rounding relative to itself, and |det L| is a product of three
// diagonal entries; the one cofactor with cancellation (b e - c d) errs by eps |L|^2, so s1 s2 and
// the ratio err by about eps s1 / s2 <= eps / (s3 / s1) relative: the order of the SVD's own error
// in s3, whereas the smallest eigenvalue of L^T L would square it. L is scaled to a largest entry of
// 1 first so that neither det L nor the Gram matrices underflow or overflow.
double sigma_ratio_lower_3x3(const TaskLQ::SmallMatrix& l0) {
  const double scale = l0.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return 0.0;
  const Eigen::Matrix3d l = l0.topLeftCorner<3, 3>() / scale;
  const double a = l(0, 0), b = l(1, 0), c = l(1, 1), d = l(2, 0), e = l(2, 1), f = l(2, 2);
  Eigen::Matrix3d cof;
  cof << c * f, -b * f, b * e - c * d, 0.0, a * f, -a * e, 0.0, 0.0, a * c;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(l.transpose() * l, Eigen::EigenvaluesOnly);
  const double s1 = std::sqrt(eig.eigenvalues().maxCoeff());
  eig.computeDirect(cof.transpose() * cof, Eigen::EigenvaluesOnly);
  const double s12 = std::sqrt(eig.eigenvalues().maxCoeff());
  return s1 > 0.0 && s12 > 0.0 ? (std::abs(a * c * f) / s12) / s1 : 0.0;
}

}  // namespace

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
  if (m == 3) return sigma_ratio_lower_3x3(l_);
  const Eigen::JacobiSVD<SmallMatrix, Eigen::NoQRPreconditioner> svd(l_);
  const auto& sv = svd.singularValues();
  return sv[0] > 0.0 ? sv[m - 1] / sv[0] : 0.0;
}

void TaskLQ::min_norm_solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const {
  // J x = L Q x = b with x in the row space: x = Q^T y, L y = b.
  y_ = l_.triangularView<Eigen::Lower>().solve(b);
  x.noalias() = qt_ * y_;
}

void PivotedQR::resize(int rows, int cols) {
  qr_.resize(rows, cols);
  tau_.resize(cols);
  perm_.resize(cols);
}

void PivotedQR::compute(const Eigen::Ref<const Eigen::MatrixXd>& A) {
  qr_ = A;
  const Eigen::Index rows = qr_.rows(), cols = qr_.cols();
  for (Eigen::Index k = 0; k < cols; ++k) perm_[k] = static_cast<int>(k);
  for (Eigen::Index k = 0; k < cols; ++k) {
    const Eigen::Index below = rows - k - 1;
    // Pivot: the remaining column whose part in rows k.. has the largest norm (the first on a tie).
    Eigen::Index p = k;
    double best = qr_.col(k).tail(rows - k).squaredNorm();
    for (Eigen::Index j = k + 1; j < cols; ++j) {
      const double nj = qr_.col(j).tail(rows - k).squaredNorm();
      if (nj > best) {
        best = nj;
        p = j;
      }
    }
    if (p != k) {
      qr_.col(k).swap(qr_.col(p));
      std::swap(perm_[k], perm_[p]);
    }
    // The reflector that maps the column's part x (rows k..) to beta e_0, as Eigen's
    // makeHouseholder: beta = -sign(x_0) |x|, v = x / (x_0 - beta) with v_0 = 1, tau = (beta - x_0) / beta.
    auto x = qr_.col(k).tail(rows - k);
    const double x0 = x[0];
    const double tail_sq = x.tail(below).squaredNorm();
    if (tail_sq <= std::numeric_limits<double>::min()) {  // already triangular in this column: H_k = I
      tau_[k] = 0.0;
      x.tail(below).setZero();
      continue;
    }
    double beta = std::sqrt(x0 * x0 + tail_sq);
    if (x0 >= 0.0) beta = -beta;
    x.tail(below) /= x0 - beta;
    x[0] = beta;
    const double tau = (beta - x0) / beta;
    tau_[k] = tau;
    // H_k on the remaining columns.
    const auto v = qr_.col(k).tail(below);
    for (Eigen::Index j = k + 1; j < cols; ++j) {
      auto c = qr_.col(j).tail(rows - k);
      const double dot = tau * (c[0] + v.dot(c.tail(below)));
      c[0] -= dot;
      c.tail(below) -= dot * v;
    }
  }
}

Eigen::Index PivotedQR::rank(double threshold) const {
  const Eigen::Index cols = qr_.cols();
  if (cols == 0) return 0;
  const double floor = threshold * abs_diagonal(0);
  Eigen::Index r = 0;
  for (Eigen::Index k = 0; k < cols; ++k)
    if (abs_diagonal(k) > floor) ++r;
  return r;
}

double PivotedQR::diagonal_ratio() const {
  const Eigen::Index cols = qr_.cols();
  if (cols == 0) return 1.0;
  const double first = abs_diagonal(0);
  return first > 0.0 ? abs_diagonal(cols - 1) / first : 0.0;
}

void PivotedQR::apply_reflector(Eigen::Index k, Eigen::Ref<Eigen::VectorXd> x) const {
  const double tau = tau_[k];
  if (tau == 0.0) return;
  const Eigen::Index below = qr_.rows() - k - 1;
  const auto v = qr_.col(k).tail(below);
  const double dot = tau * (x[k] + v.dot(x.tail(below)));
  x[k] -= dot;
  x.tail(below) -= dot * v;
}

void PivotedQR::apply_qt(Eigen::Ref<Eigen::VectorXd> x) const {
  for (Eigen::Index k = 0; k < qr_.cols(); ++k) apply_reflector(k, x);  // H_(cols-1) ... H_0 x
}

void PivotedQR::apply_q(Eigen::Ref<Eigen::VectorXd> x) const {
  for (Eigen::Index k = qr_.cols(); k-- > 0;) apply_reflector(k, x);  // H_0 ... H_(cols-1) x
}

void PivotedQR::complement_basis(Eigen::Ref<Eigen::MatrixXd> Z) const {
  const Eigen::Index cols = qr_.cols();
  for (Eigen::Index j = 0; j < Z.cols(); ++j) {
    Z.col(j).setUnit(cols + j);  // column cols + j of Q is Q e_(cols+j)
    apply_q(Z.col(j));
  }
}

void PivotedQR::least_squares(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> work,
                              Eigen::Ref<Eigen::VectorXd> x) const {
  // A P = Q R: R (P^T x) = (Q^T b)_head.
  const Eigen::Index cols = qr_.cols();
  work = b;
  apply_qt(work);
  qr_.topLeftCorner(cols, cols).triangularView<Eigen::Upper>().solveInPlace(work.head(cols));
  for (Eigen::Index i = 0; i < cols; ++i) x[perm_[i]] = work[i];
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
