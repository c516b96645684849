// Weighted least torque under exact tracking, shared by hs-min-torque and hs-min-torque-range
// (Hollerbach and Suh, 1987; docs/methods.md, "Hollerbach-Suh local torque optimisation"):
//
//     minimise |W (M q_ddot + h - c)|^2   subject to   J q_ddot = b,
//
// W = diag(w) with w > 0 and c an offset, both n-vectors. Solved by the null-space method: a
// particular solution q_p = J^+ b, an orthonormal basis Z (n x (n-m)) of the null space of J, and
// the unconstrained least squares (W M Z) y = -W (M q_p + h - c), q_ddot = q_p + Z y. Nothing is
// squared: the conditioning is that of J and of W M Z, not of the KKT matrix with M^T W^2 M.
// J is factorised once (TaskLQ: q_p, the rank of J and an orthonormal basis Q^T of its row space);
// Z is the orthogonal complement of Q^T, from a Householder QR of that n x m matrix.
// Every buffer is sized by resize(n, m); solve() does not allocate on the heap afterwards.
#pragma once

#include <Eigen/Core>

#include "solvers/kernels/linalg.hpp"
#include "solvers/stage.hpp"
#include "solvers/status.hpp"

namespace rrb {

class WeightedTorqueSolver {
 public:
  // Floor on |R_last| / |R_first| of the column-pivoted QR of W M Z. W M Z has full column rank
  // whenever M is positive definite, so this is a rounding-level check that only catches a
  // numerically indefinite M; it is not a tuning knob and not an option.
  static constexpr double kMinRcondWMZ = 1e-12;

  void resize(int n, int m);
  // q_ddot of the problem above at the stage s; Status::singular when sigma_min/sigma_max of J is
  // below min_rcond or W M Z loses rank (q_ddot is then left untouched).
  StepResult solve(const StageData& s, const Ref<const VectorXd>& w, const Ref<const VectorXd>& c, double min_rcond,
                   Ref<VectorXd> qdd);

 private:
  int d_ = 0;       // redundancy n - m (0 for n <= m)
  TaskLQ lq_;       // J = L Q, for q_p = J^+ b, the rank of J and Q^T
  PivotedQR qr_q_;  // Q^T = Q' R' (n x m); Q''s last n-m columns span null(J)
  MatrixXd Z_;      // n x (n-m), orthonormal null-space basis
  MatrixXd A_;      // n x (n-m), W M Z
  PivotedQR qr_a_;  // W M Z P = Q R, rank-revealing
  VectorXd qp_;     // n, J^+ b
  VectorXd r_;      // n, -W (M q_p + h - c)
  VectorXd work_;   // n
  VectorXd y_;      // n-m, null-space coordinates
};

}  // namespace rrb
