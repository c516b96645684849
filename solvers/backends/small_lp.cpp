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
    case SmallLpOutcome::optimal: return "optimal";
    case SmallLpOutcome::singular_start: return "the start basis is singular";
    case SmallLpOutcome::infeasible_start: return "the start basis is infeasible";
    case SmallLpOutcome::iteration_limit: return "iteration limit reached";
    case SmallLpOutcome::unbounded: return "unbounded";
    case SmallLpOutcome::singular_basis: return "the basis became singular";
  }
  return "?";
}

void SmallLp::resize(int nv, int me, int mi) {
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
  x_ = Eigen::VectorXd::Zero(nv);
  lambda_ = Eigen::VectorXd::Zero(nv);
  p_ = Eigen::VectorXd::Zero(nv);
  work_ = Eigen::VectorXd::Zero(nv);
  mu_ = Eigen::VectorXd::Zero(nv - me);
  in_basis_ = Eigen::VectorXi::Zero(mi);
  iterations_ = degenerate_ = 0;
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
  return true;
}

void SmallLp::solve_b(Eigen::VectorXd& r) {
  // P D B = L U:  L U x = P D r.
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
}

namespace {

// The size of row k's terms at x: what its rounding error scales with.
double row_size(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::VectorXd& x, int k) {
  double s = std::max(1.0, std::abs(g[k]));
  double terms = 0.0;
  for (Eigen::Index j = 0; j < x.size(); ++j) terms += std::abs(G(k, j) * x[j]);
  return std::max(s, terms);
}

}  // namespace

SmallLpOutcome SmallLp::solve(const SmallLpSettings& st) {
  iterations_ = degenerate_ = 0;
  const int nb = nv_ - me_;
  in_basis_.setZero();
  for (int r = 0; r < nb; ++r) {
    if (basis[r] < 0 || basis[r] >= mi_ + nv_) return SmallLpOutcome::singular_start;
    if (basis[r] < mi_) in_basis_[basis[r]] = 1;
  }
  bool bland = false;
  for (;;) {
    if (!factorise()) return iterations_ == 0 ? SmallLpOutcome::singular_start : SmallLpOutcome::singular_basis;

    // The vertex.
    x_.head(me_) = b;
    for (int r = 0; r < nb; ++r) x_[me_ + r] = basis[r] < mi_ ? g[basis[r]] : fixed[basis[r] - mi_];
    solve_b(x_);
    if (!x_.allFinite()) return iterations_ == 0 ? SmallLpOutcome::singular_start : SmallLpOutcome::singular_basis;
    if (iterations_ == 0) {
      for (int k = 0; k < mi_; ++k)
        if (!in_basis_[k] && G.row(k).dot(x_) - g[k] > st.tol * row_size(G, g, x_, k))
          return SmallLpOutcome::infeasible_start;
    }

    // Its multipliers: c + A^T nu + sum over working rows of mu_r (row r) = 0.
    lambda_ = -c;
    solve_bt(lambda_);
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
    if (leave < 0) return SmallLpOutcome::optimal;
    if (iterations_ >= st.max_iterations) return SmallLpOutcome::iteration_limit;

    // The edge direction p (B p = sigma e_leave) and the ratio test along it.
    int enter = -1;
    bool degenerate = false;
    for (int attempt = 0; attempt < (costless ? 2 : 1) && enter < 0; ++attempt) {
      if (attempt == 1) sigma = -sigma;
      p_.setZero();
      p_[me_ + leave] = sigma;
      solve_b(p_);
      const double pnorm = p_.cwiseAbs().maxCoeff();
      // First pass: the shortest step to a blocking row.
      double amin = std::numeric_limits<double>::infinity();
      for (int k = 0; k < mi_; ++k) {
        if (in_basis_[k]) continue;
        const double gp = G.row(k).dot(p_);
        if (!(gp > kPivotTol * G.row(k).cwiseAbs().maxCoeff() * pnorm)) continue;
        const double slack = std::max(0.0, g[k] - G.row(k).dot(x_));
        amin = std::min(amin, slack / gp);
      }
      if (!std::isfinite(amin)) continue;
      // Second pass: the rows that the shortest step makes active (to tolerance) tie; take the
      // smallest index under Bland's rule, otherwise the one cutting p most steeply.
      double best_gp = 0.0;
      for (int k = 0; k < mi_; ++k) {
        if (in_basis_[k]) continue;
        const double gp = G.row(k).dot(p_);
        if (!(gp > kPivotTol * G.row(k).cwiseAbs().maxCoeff() * pnorm)) continue;
        const double slack = std::max(0.0, g[k] - G.row(k).dot(x_));
        const double size = row_size(G, g, x_, k);
        if (slack - amin * gp > st.tol * size) continue;
        if (enter < 0 || (bland ? false : gp > best_gp)) {
          enter = k;
          best_gp = gp;
          degenerate = slack <= st.tol * size;
        }
      }
    }
    if (enter < 0) return costless ? SmallLpOutcome::optimal : SmallLpOutcome::unbounded;

    if (basis[leave] < mi_) in_basis_[basis[leave]] = 0;
    basis[leave] = enter;
    in_basis_[enter] = 1;
    ++iterations_;
    if (degenerate) {
      ++degenerate_;
      bland = true;
    }
  }
}

}  // namespace rrb
