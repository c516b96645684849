#include "solvers/kernels/weighted_torque.hpp"

#include <cmath>

namespace rrb {
void WeightedTorqueSolver::resize(int n, int m) {
  m_ = m;
  d_ = n > m ? n - m : 0;
  lq_.resize(n, m);
  Jt_.resize(n, m);
  qr_jt_ = Eigen::HouseholderQR<MatrixXd>(n, m);
  Z_.resize(n, d_);
  A_.resize(n, d_);
  qr_a_ = Eigen::ColPivHouseholderQR<MatrixXd>(n, d_);
  qp_.resize(n);
  r_.resize(n);
  y_.resize(d_);
}

StepResult WeightedTorqueSolver::solve(const StageData& s, const Ref<const VectorXd>& w, const Ref<const VectorXd>& c,
                                       double min_rcond, Ref<VectorXd> qdd) {
  // Particular solution of eq. 4, q_p = J^+ b; its factorisation also measures the rank of J.
  const double rcond = lq_.factorise(s.J);
  if (!(rcond >= min_rcond))  // NaN counts as singular
    return StepResult::failure(Status::singular, "J is singular (sigma_min/sigma_max = " + format_number(rcond) + ")");
  lq_.min_norm_solve(s.b, qp_);
  if (d_ == 0) {  // no redundancy: q_p is the only solution
    qdd = qp_;
    return {};
  }

  // Null space of J: J^T = Q [R; 0], so Q's columns m..n-1 are orthonormal and orthogonal to the
  // rows of J. Column k of Z is Q e_(k+m) = H_0 ... H_(m-1) e_(k+m), formed without the n x n Q.
  Jt_ = s.J.transpose();
  qr_jt_.compute(Jt_);
  for (int k = 0; k < d_; ++k) {
    Z_.col(k).setUnit(k + m_);
    for (int j = m_; j-- > 0;) apply_reflector(qr_jt_, j, Z_.col(k));
  }

  // Hollerbach and Suh 1987, minimum (weighted) torque: with q_ddot = q_p + Z y the torque is
  // tau = M q_p + h + M Z y, so min |W (tau - c)|^2 is min |(W M Z) y + W (M q_p + h - c)|^2.
  A_.noalias() = s.M * Z_;
  A_.array().colwise() *= w.array();
  r_ = s.h - c;
  r_.noalias() += s.M * qp_;
  r_.array() *= -w.array();

  qr_a_.compute(A_);
  const double r_first = std::abs(qr_a_.matrixR()(0, 0));
  const double r_last = std::abs(qr_a_.matrixR()(d_ - 1, d_ - 1));
  const double rcond_a = r_first > 0.0 ? r_last / r_first : 0.0;
  if (!(rcond_a >= kMinRcondWMZ))
    return StepResult::failure(Status::singular, "W M Z lost rank (|R_last|/|R_first| = " + format_number(rcond_a) +
                                                     "): M is not positive definite");

  // Least squares by the QR: A P = Q R gives R (P^T y) = (Q^T r)_head, solved in place.
  for (int k = 0; k < d_; ++k) apply_reflector(qr_a_, k, r_);  // r <- Q^T r = H_(d-1) ... H_0 r
  qr_a_.matrixR().topLeftCorner(d_, d_).triangularView<Eigen::Upper>().solveInPlace(r_.head(d_));
  const auto& perm = qr_a_.colsPermutation().indices();
  for (int i = 0; i < d_; ++i) y_[perm[i]] = r_[i];

  qdd = qp_;
  qdd.noalias() += Z_ * y_;  // q_ddot = q_p + Z y: exact tracking, J Z = 0
  return {};
}

}  // namespace rrb
