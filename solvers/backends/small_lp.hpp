// A dense primal simplex for small linear programmes with free variables, in active-set form:
//   min c^T x   s.t.   A x = b  (me rows),   G x <= g  (mi rows),   x in R^nv,
// for a few dozen rows at most (lp-inf-local: nv = n + 1, me = 2, mi = 2n). Allocation-free once
// resize() has sized it. Measurements (pivots, warm starts, accuracy): docs/performance-lp.md.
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
// Factorisation: a fresh one is a row-equilibrated LU with partial pivoting of B (nv^3 / 3 flops:
// a few hundred for nv < 10, 12000 at nv = 33); a pivot replaces one row of B, and instead of
// refactorising, the new B is kept as the old factors times an eta matrix (the product-form update
// of the revised simplex, Dantzig and Orchard-Hays 1954, in row form: B' = E^T B with E the
// identity but for column r = B^-T a, a the entering row, so B'^-1 = B^-1 E^-T): 2 nv flops an eta
// per solve with B or B^T, instead of nv^3 / 3 a pivot. The vertex and the multipliers are updated
// along the pivot (x += step p, lambda <- E^-1 lambda: O(nv)), the slacks too (O(mi)). Every
// refactor_every pivots, and always before the solve declares a vertex optimal, B is factorised
// afresh and x, the multipliers and the slacks recomputed from it; the optimality and feasibility
// tests are then made again on those, so the answer is still that of the final basis alone, not of
// the path to it (the updates only choose the pivots), and a cold solve costs O(nv^3) instead of
// O(nv^4).
// Pricing: Dantzig's (most negative multiplier) until the first degenerate step (a zero step
// length, from ties among active rows), then Bland's smallest-index rule for both the leaving and
// the entering row for the rest of the solve, which cannot cycle; an iteration cap bounds the rest.
//
// A start basis that is not primal feasible (a warm start at a new programme where a row outside it
// became violated) but is dual feasible (the multipliers of its inequalities are >= -tol, no fixed
// rows) is continued by the dual simplex (Lemke 1954; in active-set form, Goldfarb and Idnani's
// dual method for a linear objective): the most violated row enters, and the working inequality
// whose multiplier reaches zero first, as the entering row's multiplier grows, leaves; each pivot
// keeps the multipliers >= 0 and raises the objective, and the first primal feasible vertex is
// optimal. Bland's rule after the first degenerate dual step (a zero multiplier ratio). The primal
// loop then confirms optimality on a fresh factorisation. A start basis neither primal nor dual
// feasible is refused (infeasible_start), as any start basis when dual_start is off.
#pragma once

#include <Eigen/Core>

namespace rrb {

struct SmallLpSettings {
  // A multiplier counts as negative below -tol; a start vertex is feasible when every inequality
  // holds to tol times max(1, |g_k|, sum_j |G_kj x_j|) (the size of the row's terms: rounding).
  double tol = 1e-10;
  int max_iterations = 100;  // pivots per solve (primal and dual)
  // Pivots between fresh factorisations of B (product-form updates in between). Measured
  // (test_lp_inf_local, cold solves of generated chains with no refactorisation at all): after a
  // whole solve on updates alone (20, 62 and 221 pivots at n = 16, 32, 64) x is within 4e-13,
  // 4e-12 and 6e-11 relative of a fresh factorisation's, so 32 keeps the updates' error well below
  // the 1e-10 the answers are certified to, at one O(nv^3) factorisation per 32 O(nv^2) pivots.
  int refactor_every = 32;  // at most resize()'s max_etas
  bool dual_start = true;   // continue from a primal infeasible, dual feasible start by the dual simplex
  // Recompute the final vertex from a fresh factorisation before declaring it optimal (see the
  // top). Off only in tests, to compare the updated factorisation with a fresh one.
  bool refresh_at_end = true;
};

enum class SmallLpOutcome {
  optimal,           // x, the basis and the multipliers are those of an optimal vertex
  singular_start,    // the given working set makes B singular (nothing was done)
  infeasible_start,  // the start vertex is not feasible, and not dual feasible for the dual simplex
                     // (or the dual simplex found the programme infeasible)
  iteration_limit,   // max_iterations pivots without reaching an optimum (x is feasible)
  unbounded,         // a descent direction without a blocking row: the programme is unbounded
  singular_basis     // B became singular along the way (rounding; not expected)
};

const char* to_string(SmallLpOutcome o);

class SmallLp {
 public:
  // Sizes everything; max_etas bounds refactor_every (the updates kept between factorisations).
  void resize(int nv, int me, int mi, int max_etas = 64);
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

  const Eigen::VectorXd& x() const { return x_; }             // the last vertex
  const Eigen::VectorXd& multipliers() const { return mu_; }  // of the working rows, at the last vertex
  int iterations() const { return iterations_; }              // pivots of the last solve (primal and dual)
  int dual_iterations() const { return dual_iterations_; }    // of which dual simplex pivots
  int degenerate_steps() const { return degenerate_; }        // pivots of zero length in the last solve
  int refactorisations() const { return refactorisations_; }  // fresh factorisations in the last solve
  bool basis_has_fixed_rows() const;

 private:
  bool factorise();                   // B from A and the working rows; false when singular
  bool refresh();                     // factorise() and x, lambda, slacks from it; false when singular
  void solve_b(Eigen::VectorXd& r);   // r <- B^-1 r (the fresh factors, then the etas)
  void solve_bt(Eigen::VectorXd& r);  // r <- B^-T r
  // Row `pos` of B replaced by the row whose B^-T image is d (pivot element d[pos]): one more eta,
  // and lambda updated.
  void replace_row(int pos, const Eigen::VectorXd& d);
  void row_of(int e, Eigen::VectorXd& out) const;  // working entry e's row of B
  double row_size_bound(int k) const;              // an upper bound on the size of row k's terms at x (cheap)
  double row_size(int k) const;                    // the size of row k's terms at x: what its rounding scales with

  int nv_ = 0, me_ = 0, mi_ = 0;
  Eigen::MatrixXd lu_;         // nv x nv: the factors of P D B
  Eigen::VectorXd row_scale_;  // D
  Eigen::VectorXi perm_;       // row i of P D B is row perm_[i] of D B
  Eigen::MatrixXd eta_;        // nv x (refactor_every): eta vectors since the fresh factorisation
  Eigen::VectorXi eta_pos_;    // the row of B each eta replaced
  int etas_ = 0;
  double xmax_ = 0.0;  // max_j |x_j|
  Eigen::VectorXd x_, mu_, lambda_, p_, d_, a_, work_;
  Eigen::VectorXd slack_, gp_;         // mi: g - G x, and G p
  Eigen::VectorXd row_max_, row_abs_;  // mi: max_j |G_kj|, sum_j |G_kj| (per solve)
  Eigen::VectorXi in_basis_;           // mi: 1 when inequality k is a working row
  int iterations_ = 0, dual_iterations_ = 0, degenerate_ = 0, refactorisations_ = 0;
};

}  // namespace rrb
