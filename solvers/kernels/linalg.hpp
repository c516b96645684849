// Small linear-algebra pieces shared by methods; allocation-free on pre-sized buffers.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

namespace rrb {

// LQ factorisation of a full-row-rank m x n task Jacobian (m <= 6), J = L Q with L lower
// triangular (m x m) and the rows of Q orthonormal, by Gram-Schmidt with one re-orthogonalisation
// of each row ("twice is enough"). Gives the minimum-norm solution of J x = b without forming
// J J^T, so the condition number is that of J, not its square.
class TaskLQ {
 public:
  using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  TaskLQ() = default;
  TaskLQ(int n, int m) { resize(n, m); }
  void resize(int n, int m) {
    qt_.resize(n, m);
    l_.setZero(m, m);
    y_.resize(m);
  }
  // Factorises J (m x n); returns sigma_min / sigma_max of J (0 when a row is dependent on the ones
  // before it).
  double factorise(const Eigen::Ref<const Eigen::MatrixXd>& J);
  // x = J^+ b, the minimum-norm solution (after factorise()).
  void min_norm_solve(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> x) const;
  // Q^T (n x m): orthonormal columns spanning the row space of J.
  const Eigen::MatrixXd& basis() const { return qt_; }

 private:
  Eigen::MatrixXd qt_;  // n x m, Q^T
  SmallMatrix l_;       // m x m, L
  mutable Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> y_;
};

// x <- H_k x for the k-th Householder reflector of an Eigen QR (HouseholderQR, ColPivHouseholderQR):
// H_k = I - tau_k v v^T, v = [1; the part of column k of matrixQR() below the diagonal]. Q is
// H_0 H_1 ... and Q^T the reverse product. Written out because Eigen 3.4's applyOnTheLeft on a
// vector allocates a temporary per reflector; this touches only x.
template <class QR>
void apply_reflector(const QR& qr, Eigen::Index k, Eigen::Ref<Eigen::VectorXd> x) {
  const auto& packed = qr.matrixQR();
  const Eigen::Index below = packed.rows() - k - 1;
  const auto essential = packed.col(k).tail(below);
  const double tau = qr.hCoeffs()[k];
  const double dot = x[k] + essential.dot(x.tail(below));
  x[k] -= tau * dot;
  x.tail(below) -= (tau * dot) * essential;
}

// Least-squares solution x (cols) of A x ~= b from the column-pivoted QR of A, which must have
// full column rank (qr.rank() == cols): what qr.solve(b) gives, without its temporaries. `work`
// (rows) is overwritten.
void qr_least_squares(const Eigen::ColPivHouseholderQR<Eigen::MatrixXd>& qr, const Eigen::Ref<const Eigen::VectorXd>& b,
                      Eigen::Ref<Eigen::VectorXd> work, Eigen::Ref<Eigen::VectorXd> x);

// Reciprocal condition estimate 1 / (|A|_1 |A^-1|_1) of a square A from its PartialPivLU: the
// algorithm of Eigen's PartialPivLU::rcond() (Hager and Higham, at most 10 solves; Eigen 3.4,
// ConditionEstimator.h) step for step, on buffers sized once, since Eigen's allocates about ten
// temporaries a call. |A|_1 is passed in (Eigen takes it from the matrix it factorised).
class LuRcond {
 public:
  explicit LuRcond(int n = 0) { resize(n); }
  void resize(int n);
  double estimate(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu, double a_norm1);

 private:
  void solve(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu);             // v <- A^-1 v
  void solve_transposed(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu);  // v <- A^-T v
  double inverse_norm1(const Eigen::PartialPivLU<Eigen::MatrixXd>& lu);   // estimate of |A^-1|_1
  Eigen::VectorXd v_, w_, sign_, old_sign_;
};

}  // namespace rrb
