#include "solvers/backends/small_lp.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace rrb {
namespace {

// LU pivots below this (rows equilibrated to a largest entry of 1) make B singular.
constexpr double kSingularPivot = 1e-12;
// A row enters only if it cuts the edge direction p at more than this (relative) angle; a row
// nearly parallel to p would make the next B nearly singular.
constexpr double kPivotTol = 1e-11;

}  // namespace

const char* to_string(SmallLpOutcome o) {
  switch (o) {
    case SmallLpOutcome::optimal:
      return "optimal";
    case SmallLpOutcome::singular_start:
      return "the start basis is singular";
    case SmallLpOutcome::infeasible_start:
      return "the start basis is infeasible";
    case SmallLpOutcome::iteration_limit:
      return "iteration limit reached";
    case SmallLpOutcome::unbounded:
      return "unbounded";
    case SmallLpOutcome::singular_basis:
      return "the basis became singular";
  }
  return "?";
}

void SmallLp::resize(int nv, int me, int mi, int max_etas) {
  nv_ = nv;
  me_ = me;
  mi_ = mi;
  A = Eigen::MatrixXd::Zero(me, nv);
  b = Eigen::VectorXd::Zero(me);
  G = Eigen::MatrixXd::Zero(mi, nv);
  g = Eigen::VectorXd::Zero(mi);
  c = Eigen::VectorXd::Zero(nv);
  basis = Eigen::VectorXi::Zero(nv - me);
  fixed = Eigen::VectorXd::Zero(nv);
  lu_ = Eigen::MatrixXd::Zero(nv, nv);
  row_scale_ = Eigen::VectorXd::Zero(nv);
  perm_ = Eigen::VectorXi::Zero(nv);
  eta_ = Eigen::MatrixXd::Zero(nv, std::max(1, max_etas));
  eta_pos_ = Eigen::VectorXi::Zero(std::max(1, max_etas));
  etas_ = 0;
  x_ = Eigen::VectorXd::Zero(nv);
  lambda_ = Eigen::VectorXd::Zero(nv);
  p_ = Eigen::VectorXd::Zero(nv);
  d_ = Eigen::VectorXd::Zero(nv);
  a_ = Eigen::VectorXd::Zero(nv);
  work_ = Eigen::VectorXd::Zero(nv);
  mu_ = Eigen::VectorXd::Zero(nv - me);
  slack_ = Eigen::VectorXd::Zero(mi);
  gp_ = Eigen::VectorXd::Zero(mi);
  row_max_ = Eigen::VectorXd::Zero(mi);
  row_abs_ = Eigen::VectorXd::Zero(mi);
  in_basis_ = Eigen::VectorXi::Zero(mi);
  iterations_ = dual_iterations_ = degenerate_ = refactorisations_ = 0;
}

bool SmallLp::basis_has_fixed_rows() const {
  for (Eigen::Index r = 0; r < basis.size(); ++r)
    if (basis[r] >= mi_) return true;
  return false;
}

bool SmallLp::factorise() {
  const int n = nv_;
  for (int r = 0; r < me_; ++r) lu_.row(r) = A.row(r);
  for (int r = 0; r < n - me_; ++r) {
    const int e = basis[r];
    if (e < mi_) {
      lu_.row(me_ + r) = G.row(e);
    } else {
      lu_.row(me_ + r).setZero();
      lu_(me_ + r, e - mi_) = 1.0;
    }
  }
  for (int i = 0; i < n; ++i) {
    const double s = lu_.row(i).cwiseAbs().maxCoeff();
    if (!(s > 0.0) || !std::isfinite(s)) return false;
    row_scale_[i] = 1.0 / s;
    lu_.row(i) *= row_scale_[i];
    perm_[i] = i;
  }
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(lu_(i, k)) > std::abs(lu_(p, k))) p = i;
    if (!(std::abs(lu_(p, k)) > kSingularPivot)) return false;
    if (p != k) {
      lu_.row(k).swap(lu_.row(p));
      std::swap(perm_[k], perm_[p]);
    }
    const double inv = 1.0 / lu_(k, k);
    for (int i = k + 1; i < n; ++i) {
      const double l = lu_(i, k) * inv;
      lu_(i, k) = l;
      for (int j = k + 1; j < n; ++j) lu_(i, j) -= l * lu_(k, j);
    }
  }
  etas_ = 0;
  ++refactorisations_;
  return true;
}

void SmallLp::solve_b(Eigen::VectorXd& r) {
  // B = E_k^T ... E_1^T B0, so B^-1 r = B0^-1 E_1^-T ... E_k^-T r; E^-T is the identity but for its
  // row pos, the eta: the newest eta applies first.
  for (int e = etas_ - 1; e >= 0; --e) r[eta_pos_[e]] = eta_.col(e).dot(r);
  // P D B0 = L U:  L U x = P D r.
  const int n = nv_;
  Eigen::VectorXd& w = work_;
  for (int i = 0; i < n; ++i) w[i] = row_scale_[perm_[i]] * r[perm_[i]];
  for (int i = 1; i < n; ++i)
    for (int j = 0; j < i; ++j) w[i] -= lu_(i, j) * w[j];
  for (int i = n - 1; i >= 0; --i) {
    for (int j = i + 1; j < n; ++j) w[i] -= lu_(i, j) * w[j];
    w[i] /= lu_(i, i);
  }
  r = w;
}

void SmallLp::solve_bt(Eigen::VectorXd& r) {
  // B^T = U^T L^T P D^-1:  U^T w = r, L^T v = w, then y[perm_[i]] = d[perm_[i]] v[i].
  const int n = nv_;
  Eigen::VectorXd& w = work_;
  w = r;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < i; ++j) w[i] -= lu_(j, i) * w[j];
    w[i] /= lu_(i, i);
  }
  for (int i = n - 1; i >= 0; --i)
    for (int j = i + 1; j < n; ++j) w[i] -= lu_(j, i) * w[j];
  for (int i = 0; i < n; ++i) r[perm_[i]] = row_scale_[perm_[i]] * w[i];
  // B^-T = E_k^-1 ... E_1^-1 B0^-T: the oldest eta first; E^-1 is the identity but for its column
  // pos, the eta.
  for (int e = 0; e < etas_; ++e) {
    const int pos = eta_pos_[e];
    const double v = r[pos];
    r += v * eta_.col(e);
    r[pos] = v * eta_(pos, e);
  }
}

void SmallLp::replace_row(int pos, const Eigen::VectorXd& d) {
  // B' = E^T B with E the identity but for column pos = d (d = B^-T a, a the new row); E^-1 is the
  // identity but for column pos = eta: eta_pos = 1 / d_pos, eta_i = -d_i / d_pos.
  const double inv = 1.0 / d[pos];
  auto col = eta_.col(etas_);
  col = -inv * d;
  col[pos] = inv;
  eta_pos_[etas_] = pos;
  ++etas_;
  // The multipliers of the new basis: B'^T lambda' = B^T E lambda' = -c, so lambda' = E^-1 lambda.
  const double v = lambda_[pos];
  lambda_ += v * col;
  lambda_[pos] = v * inv;
}

void SmallLp::row_of(int e, Eigen::VectorXd& out) const {
  if (e < mi_) {
    out = G.row(e).transpose();
  } else {
    out.setZero();
    out[e - mi_] = 1.0;
  }
}

// The size of row k's terms at x: what its rounding error scales with.
double SmallLp::row_size(int k) const {
  double terms = 0.0;
  for (int j = 0; j < nv_; ++j) terms += std::abs(G(k, j) * x_[j]);
  return std::max({1.0, std::abs(g[k]), terms});
}

// An upper bound on row_size(k), in O(1): sum_j |G_kj| max_j |x_j|.
double SmallLp::row_size_bound(int k) const { return std::max({1.0, std::abs(g[k]), row_abs_[k] * xmax_}); }

bool SmallLp::refresh() {
  if (!factorise()) return false;
  const int nb = nv_ - me_;
  x_.head(me_) = b;
  for (int r = 0; r < nb; ++r) x_[me_ + r] = basis[r] < mi_ ? g[basis[r]] : fixed[basis[r] - mi_];
  solve_b(x_);
  lambda_ = -c;
  solve_bt(lambda_);
  slack_ = g;
  slack_.noalias() -= G * x_;
  for (int r = 0; r < nb; ++r)
    if (basis[r] < mi_) slack_[basis[r]] = 0.0;
  xmax_ = x_.cwiseAbs().maxCoeff();
  return x_.allFinite() && lambda_.allFinite();
}

SmallLpOutcome SmallLp::solve(const SmallLpSettings& st) {
  iterations_ = dual_iterations_ = degenerate_ = refactorisations_ = 0;
  etas_ = 0;
  const int nb = nv_ - me_;
  const int max_etas = std::max(1, std::min(st.refactor_every, static_cast<int>(eta_.cols())));
  in_basis_.setZero();
  for (int r = 0; r < nb; ++r) {
    if (basis[r] < 0 || basis[r] >= mi_ + nv_) return SmallLpOutcome::singular_start;
    if (basis[r] < mi_) {
      if (in_basis_[basis[r]]) return SmallLpOutcome::singular_start;  // a row twice
      in_basis_[basis[r]] = 1;
    }
  }
  for (int k = 0; k < mi_; ++k) {
    row_max_[k] = G.row(k).cwiseAbs().maxCoeff();
    row_abs_[k] = G.row(k).cwiseAbs().sum();
  }
  if (!refresh()) return SmallLpOutcome::singular_start;

  // The start vertex: feasible, or continued by the dual simplex (see the top).
  bool feasible = true;
  for (int k = 0; k < mi_ && feasible; ++k)
    if (!in_basis_[k] && -slack_[k] > st.tol * std::max(1.0, std::abs(g[k])) && -slack_[k] > st.tol * row_size(k))
      feasible = false;
  if (!feasible) {
    if (!st.dual_start || basis_has_fixed_rows()) return SmallLpOutcome::infeasible_start;
    for (int r = 0; r < nb; ++r)
      if (lambda_[me_ + r] < -st.tol) return SmallLpOutcome::infeasible_start;
    bool bland = false;
    for (;;) {
      // The entering row: the most violated, relative to the size of its terms (Bland: the first).
      int enter = -1;
      double worst = 0.0;
      for (int k = 0; k < mi_; ++k) {
        if (in_basis_[k] || !(-slack_[k] > st.tol * std::max(1.0, std::abs(g[k])))) continue;
        const double v = -slack_[k] / row_size(k);
        if (!(v > st.tol)) continue;
        if (enter < 0 || (!bland && v > worst)) {
          enter = k;
          worst = v;
        }
      }
      if (enter < 0) break;  // primal feasible, and dual feasible: the primal loop confirms it
      if (iterations_ >= st.max_iterations) return SmallLpOutcome::iteration_limit;
      // Its image d = B^-T G_enter^T: growing its multiplier by theta changes lambda by -theta d.
      row_of(enter, a_);
      d_ = a_;
      solve_bt(d_);
      const double dnorm = d_.tail(nb).cwiseAbs().maxCoeff();
      double theta = std::numeric_limits<double>::infinity();
      for (int r = 0; r < nb; ++r)
        if (d_[me_ + r] > kPivotTol * dnorm) theta = std::min(theta, std::max(0.0, lambda_[me_ + r]) / d_[me_ + r]);
      if (!std::isfinite(theta)) return SmallLpOutcome::infeasible_start;  // dual unbounded: no feasible point
      // The leaving row: a multiplier the step zeroes (to tolerance); Bland: the smallest index,
      // otherwise the largest pivot.
      int leave = -1;
      for (int r = 0; r < nb; ++r) {
        const double dr = d_[me_ + r];
        if (!(dr > kPivotTol * dnorm)) continue;
        if (std::max(0.0, lambda_[me_ + r]) - theta * dr > st.tol) continue;
        if (leave < 0 || (bland ? basis[r] < basis[leave] : dr > d_[me_ + leave])) leave = r;
      }
      // The primal move off the leaving row onto the entering one: x += s p, B p = e_leave.
      p_.setZero();
      p_[me_ + leave] = 1.0;
      solve_b(p_);
      gp_.noalias() = G * p_;
      if (!(gp_[enter] > 0.0)) return SmallLpOutcome::singular_basis;
      const double step = slack_[enter] / gp_[enter];  // < 0
      x_ += step * p_;
      slack_ -= step * gp_;
      xmax_ = x_.cwiseAbs().maxCoeff();
      in_basis_[basis[leave]] = 0;
      basis[leave] = enter;
      in_basis_[enter] = 1;
      slack_[enter] = 0.0;
      replace_row(me_ + leave, d_);
      ++iterations_;
      ++dual_iterations_;
      if (theta <= st.tol) {
        ++degenerate_;
        bland = true;
      }
      if (etas_ >= max_etas && !refresh()) return SmallLpOutcome::singular_basis;
    }
  }

  bool bland = false;
  for (;;) {
    // Its multipliers: c + A^T nu + sum over working rows of mu_r (row r) = 0.
    mu_ = lambda_.tail(nb);

    // The row to leave. (1) A fixed coordinate with a nonzero multiplier: the objective falls
    // along it one way or the other. (2) An inequality with a negative multiplier. (3) A fixed
    // coordinate with a zero multiplier: move along it at no cost until an inequality blocks.
    int leave = -1;
    double sigma = 0.0;
    bool costless = false;
    double largest = st.tol;
    for (int r = 0; r < nb; ++r)
      if (basis[r] >= mi_ && std::abs(mu_[r]) > largest) {
        largest = std::abs(mu_[r]);
        leave = r;
        sigma = mu_[r] > 0 ? 1.0 : -1.0;
      }
    if (leave < 0) {
      double most = -st.tol;
      for (int r = 0; r < nb; ++r) {
        if (basis[r] >= mi_ || !(mu_[r] < -st.tol)) continue;
        if (bland ? (leave < 0 || basis[r] < basis[leave]) : mu_[r] < most) {
          most = mu_[r];
          leave = r;
        }
      }
      sigma = -1.0;  // off the row, into its feasible side
    }
    if (leave < 0) {
      for (int r = 0; r < nb; ++r)
        if (basis[r] >= mi_) {
          leave = r;
          sigma = mu_[r] >= 0 ? 1.0 : -1.0;
          costless = true;
          break;
        }
    }
    // Optimal on updated factors: confirm it on fresh ones (see the top).
    const bool refreshable = etas_ > 0 && st.refresh_at_end;
    if (leave < 0) {
      if (!refreshable) return SmallLpOutcome::optimal;
      if (!refresh()) return SmallLpOutcome::singular_basis;
      continue;
    }
    if (iterations_ >= st.max_iterations) return SmallLpOutcome::iteration_limit;

    // The edge direction p (B p = sigma e_leave) and the ratio test along it.
    int enter = -1;
    bool degenerate = false;
    for (int attempt = 0; attempt < (costless ? 2 : 1) && enter < 0; ++attempt) {
      if (attempt == 1) sigma = -sigma;
      p_.setZero();
      p_[me_ + leave] = sigma;
      solve_b(p_);
      gp_.noalias() = G * p_;
      const double pnorm = p_.cwiseAbs().maxCoeff();
      // First pass: the shortest step to a blocking row.
      double amin = std::numeric_limits<double>::infinity();
      for (int k = 0; k < mi_; ++k) {
        if (in_basis_[k]) continue;
        const double gp = gp_[k];
        if (!(gp > kPivotTol * row_max_[k] * pnorm)) continue;
        amin = std::min(amin, std::max(0.0, slack_[k]) / gp);
      }
      if (!std::isfinite(amin)) continue;
      // Second pass: the rows that the shortest step makes active (to tolerance) tie; take the
      // smallest index under Bland's rule, otherwise the one cutting p most steeply.
      double best_gp = 0.0;
      for (int k = 0; k < mi_; ++k) {
        if (in_basis_[k]) continue;
        const double gp = gp_[k];
        if (!(gp > kPivotTol * row_max_[k] * pnorm)) continue;
        const double slack = std::max(0.0, slack_[k]);
        if (slack - amin * gp > st.tol * row_size_bound(k)) continue;  // cheap: most rows stop here
        const double size = row_size(k);
        if (slack - amin * gp > st.tol * size) continue;
        if (enter < 0 || (bland ? false : gp > best_gp)) {
          enter = k;
          best_gp = gp;
          degenerate = slack <= st.tol * size;
        }
      }
    }
    if (enter < 0) {
      if (!costless) return SmallLpOutcome::unbounded;
      if (!refreshable) return SmallLpOutcome::optimal;
      if (!refresh()) return SmallLpOutcome::singular_basis;
      continue;
    }

    // The pivot: onto the entering row, and the factors updated.
    const double step = std::max(0.0, slack_[enter]) / gp_[enter];
    row_of(enter, a_);
    d_ = a_;
    solve_bt(d_);
    if (!(std::abs(d_[me_ + leave]) > 0.0) || !std::isfinite(d_[me_ + leave])) return SmallLpOutcome::singular_basis;
    x_ += step * p_;
    slack_ -= step * gp_;
    xmax_ = x_.cwiseAbs().maxCoeff();
    if (basis[leave] < mi_) in_basis_[basis[leave]] = 0;
    basis[leave] = enter;
    in_basis_[enter] = 1;
    slack_[enter] = 0.0;
    replace_row(me_ + leave, d_);
    ++iterations_;
    if (degenerate) {
      ++degenerate_;
      bland = true;
    }
    if (etas_ >= max_etas && !refresh()) return SmallLpOutcome::singular_basis;
  }
}

}  // namespace rrb
