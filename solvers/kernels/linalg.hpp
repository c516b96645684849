// Small linear-algebra pieces shared by methods; allocation-free on pre-sized buffers.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

namespace rrb {

// Cholesky factorisation A = L L^T of a symmetric positive-definite n x n matrix (the inertia M of
// a stage), on a buffer sized by resize(). Up to kFixed rows, a loop of compile-time size in place,
// in the LDL^T order (linalg.cpp): Eigen 3.4's LLT<MatrixXd> is about twice as slow at a control
// step's sizes (it copies the matrix, takes its L1 norm for rcond(), and its loop waits on a
// square root and then a division per column). Larger matrices go to Eigen's blocked LLT, in
// place. Only the lower triangle of A is read. The accessors mirror Eigen's LLT: matrixL(),
// matrixU() as triangular views of the factor, solveInPlace().
class Cholesky {
 public:
  static constexpr Eigen::Index kFixed = 8;
  Cholesky() = default;
  explicit Cholesky(int n) { resize(n); }
  void resize(int n) { l_.setIdentity(n, n); }
  // Factorises A (n x n, the size of resize()). False when A is not positive definite to the
  // working precision: a pivot <= 0 or not finite (NaN in A included); the factor is then partial.
  bool compute(const Eigen::Ref<const Eigen::MatrixXd>& A);
  auto matrixL() const { return l_.triangularView<Eigen::Lower>(); }
  auto matrixU() const { return l_.transpose().triangularView<Eigen::Upper>(); }
  // B <- A^-1 B (n rows), after a successful compute().
  template <class B>
  void solveInPlace(B&& b) const {
    matrixL().solveInPlace(b);
    matrixU().solveInPlace(b);
  }
  // L on and below the diagonal; what is above it is unspecified.
  const Eigen::MatrixXd& matrixLLT() const { return l_; }

 private:
  Eigen::MatrixXd l_;
};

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

// Householder QR with column pivoting of a small dense A (rows >= cols), A P = Q R, written out on
// buffers sized by resize(): Eigen 3.4's ColPivHouseholderQR costs several times the arithmetic at
// the sizes of a control step (a 7 x 4 or 9 x 7 matrix), and its applyOnTheLeft on a vector
// allocates a temporary per reflector. The pivot is the remaining column of largest norm, its norm
// recomputed at every step rather than downdated (the columns are few and short, and recomputing
// has none of the downdate's cancellation), so |R_00| >= |R_11| >= ... and the diagonal reveals
// the rank as the usual pivoted QR's does. Q = H_0 H_1 ... H_(cols-1), H_k = I - tau_k v_k v_k^T
// with v_k = [0 (k entries); 1; the part of column k of the packed factor below the diagonal].
class PivotedQR {
 public:
  PivotedQR() = default;
  PivotedQR(int rows, int cols) { resize(rows, cols); }
  void resize(int rows, int cols);
  void compute(const Eigen::Ref<const Eigen::MatrixXd>& A);

  // |R_kk|: non-increasing in k.
  double abs_diagonal(Eigen::Index k) const { return std::abs(qr_(k, k)); }
  // The number of |R_kk| above threshold * |R_00| (Eigen's ColPivHouseholderQR::rank() with that
  // threshold).
  Eigen::Index rank(double threshold) const;
  // |R_last| / |R_first| (0 for a zero matrix): a rank check, not a condition number.
  double diagonal_ratio() const;

  // x <- Q^T x (x has rows entries).
  void apply_qt(Eigen::Ref<Eigen::VectorXd> x) const;
  // x <- Q x.
  void apply_q(Eigen::Ref<Eigen::VectorXd> x) const;
  // The last rows - cols columns of Q (rows x (rows - cols)): an orthonormal basis of the orthogonal
  // complement of A's column space when A has full column rank.
  void complement_basis(Eigen::Ref<Eigen::MatrixXd> Z) const;
  // The least-squares solution x (cols) of A x ~= b; A must have full column rank. `work` (rows) is
  // overwritten.
  void least_squares(const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> work,
                     Eigen::Ref<Eigen::VectorXd> x) const;

 private:
  void apply_reflector(Eigen::Index k, Eigen::Ref<Eigen::VectorXd> x) const;  // x <- H_k x
  Eigen::MatrixXd qr_;    // rows x cols: R on and above the diagonal, the v_k below
  Eigen::VectorXd tau_;   // cols
  Eigen::VectorXi perm_;  // cols: column k of A P is column perm_[k] of A
};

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
