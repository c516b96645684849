// A dense primal simplex for small linear programmes with free variables, in active-set form:
//   min c^T x   s.t.   A x = b  (me rows),   G x <= g  (mi rows),   x in R^nv,
// for a few dozen rows at most (lp-inf-local: nv = n + 1, me = 2, mi = 2n). Allocation-free once
// resize() has sized it.
//
// The method moves from vertex to vertex. A vertex is a working set ("basis") of nv - me rows
// that, with the rows of A, make a nonsingular square matrix B; x solves B x = [b; rhs of the
// working rows], and the multipliers lambda solve B^T lambda = -c. A working row is either an
// inequality k held active (entry k < mi) or a temporary row "x_j = fixed[j]" (entry mi + j). The
// temporary rows give a cold start at any feasible point: hold enough coordinates fixed to make B
// square. They leave as soon as their multiplier is nonzero, or, at the end, along a direction that
// costs nothing, so the method always ends on a vertex of the inequalities (unless the optimal set
// contains a line) and such a basis can warm-start the next, nearby, programme.
//
// Each iteration refactorises B (row-equilibrated LU with partial pivoting: nv^3 / 3 flops, a few
// hundred for nv < 10, 12000 at nv = 33) and computes x from scratch, so no error accumulates
// along the iterations and the answer depends only on the final basis, not on the path to it.
// Pricing: Dantzig's (most negative multiplier) until the first degenerate step (a zero step
// length, from ties among active rows), then Bland's smallest-index rule for both the leaving and
// the entering row for the rest of the solve, which cannot cycle; an iteration cap bounds the rest.
#pragma once

#include <Eigen/Core>

namespace rrb {

struct SmallLpSettings {
  // A multiplier counts as negative below -tol; a start vertex is feasible when every inequality
  // holds to tol times max(1, |g_k|, sum_j |G_kj x_j|) (the size of the row's terms: rounding).
  double tol = 1e-10;
  int max_iterations = 100;  // pivots per solve
};

enum class SmallLpOutcome {
  optimal,           // x, the basis and the multipliers are those of an optimal vertex
  singular_start,    // the given working set makes B singular (nothing was done)
  infeasible_start,  // the given working set is a vertex, but not a feasible one (nothing was done)
  iteration_limit,   // max_iterations pivots without reaching an optimum (x is feasible)
  unbounded,         // a descent direction without a blocking row: the programme is unbounded
  singular_basis     // B became singular along the way (rounding; not expected)
};

const char* to_string(SmallLpOutcome o);

class SmallLp {
 public:
  void resize(int nv, int me, int mi);
  int variables() const { return nv_; }

  // The programme, filled in place by the caller (sizes fixed by resize()).
  Eigen::MatrixXd A;  // me x nv
  Eigen::VectorXd b;  // me
  Eigen::MatrixXd G;  // mi x nv
  Eigen::VectorXd g;  // mi
  Eigen::VectorXd c;  // nv
  // Working set (nv - me entries, see the top) and the values of fixed coordinates (nv). The
  // caller sets the start; solve() leaves the final working set here.
  Eigen::VectorXi basis;
  Eigen::VectorXd fixed;

  // Runs the simplex from the working set in `basis`.
  SmallLpOutcome solve(const SmallLpSettings& settings);

  const Eigen::VectorXd& x() const { return x_; }       // the last vertex
  const Eigen::VectorXd& multipliers() const { return mu_; }  // of the working rows, at the last vertex
  int iterations() const { return iterations_; }         // pivots of the last solve
  int degenerate_steps() const { return degenerate_; }   // pivots of zero length in the last solve
  bool basis_has_fixed_rows() const;

 private:
  bool factorise();                         // B from A and the working rows; false when singular
  void solve_b(Eigen::VectorXd& r);   // r <- B^-1 r (after factorise())
  void solve_bt(Eigen::VectorXd& r);  // r <- B^-T r

  int nv_ = 0, me_ = 0, mi_ = 0;
  Eigen::MatrixXd lu_;         // nv x nv: the factors of P D B
  Eigen::VectorXd row_scale_;  // D
  Eigen::VectorXi perm_;       // row i of P D B is row perm_[i] of D B
  Eigen::VectorXd x_, mu_, lambda_, p_, work_;
  Eigen::VectorXi in_basis_;   // mi: 1 when inequality k is a working row
  int iterations_ = 0, degenerate_ = 0;
};

}  // namespace rrb
