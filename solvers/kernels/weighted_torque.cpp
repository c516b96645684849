#include "solvers/kernels/weighted_torque.hpp"

namespace rrb {
void WeightedTorqueSolver::resize(int n, int m) {
  d_ = n > m ? n - m : 0;
  lq_.resize(n, m);
  qr_q_.resize(n, m);
  Z_.resize(n, d_);
  A_.resize(n, d_);
  qr_a_.resize(n, d_);
  qp_.resize(n);
  r_.resize(n);
  work_.resize(n);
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

  // Null space of J = L Q: the orthogonal complement of the row space, spanned by the orthonormal
  // columns of Q^T. Its QR, Q^T = Q' [R'; 0], has Q''s columns m..n-1 orthonormal and orthogonal
  // to those of Q^T, so to the rows of J.
  qr_q_.compute(lq_.basis());
  qr_q_.complement_basis(Z_);

  // Hollerbach and Suh 1987, minimum (weighted) torque: with q_ddot = q_p + Z y the torque is
  // tau = M q_p + h + M Z y, so min |W (tau - c)|^2 is min |(W M Z) y + W (M q_p + h - c)|^2.
  A_.noalias() = s.M * Z_;
  A_.array().colwise() *= w.array();
  r_ = s.h - c;
  r_.noalias() += s.M * qp_;
  r_.array() *= -w.array();

  qr_a_.compute(A_);
  const double rcond_a = qr_a_.diagonal_ratio();
  if (!(rcond_a >= kMinRcondWMZ))
    return StepResult::failure(Status::singular, "W M Z lost rank (|R_last|/|R_first| = " + format_number(rcond_a) +
                                                     "): M is not positive definite");
  qr_a_.least_squares(r_, work_, y_);

  qdd = qp_;
  qdd.noalias() += Z_ * y_;  // q_ddot = q_p + Z y: exact tracking, J Z = 0
  return {};
}

}  // namespace rrb
