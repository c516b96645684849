// lp-inf-local: the local infinity-norm problem (docs/methods.md, "Infinity-norm formulations") at every
// RK4 stage, solved exactly by a dense simplex of its own (solvers/backends/small_lp.hpp); the same LP as
// ipopt-inf-local and nlopt-inf-local, with each torque row divided by its limit:
//   x = (q_ddot, t):  min t  s.t.  J q_ddot = b,
//                     (M_i q_ddot + h_i) / tau_max_i <= t,   -(M_i q_ddot + h_i) / |tau_min_i| <= t.
// n + 1 unknowns, 2 equalities, 2n inequalities; an optimal vertex has n - 1 torque rows active.
//
// Cold start, for a task of m = 2 rows (the planar chains): straight onto the optimal vertex, from
// the dual. An optimal vertex has the torque rows of every joint but one, j, active; for each j
// there is one dual feasible basis of that shape (with t >= 0), and its t is a lower bound on the
// optimum, attained by the optimal j (weak duality). The multipliers mu of such a basis satisfy
// J^T nu + M u = 0 with u_i = mu_i s_i / L_i (s_i the active side of joint i, L_i its limit on that
// side) and u_j = 0, so u = Y v with Y = M^-1 J^T (n x 2, one Cholesky solve) and v perpendicular
// to row j of Y; mu >= 0 fixes s_i = sign(u_i), sum mu = 1 the scale, and the dual objective is
//   t_j = |v . (b + Y^T h)| / sum_i |u_i| L_i      (the sign of v chosen to make it positive).
// All n of them cost O(n^2); the basis of the largest is optimal but for rounding and ties, and the
// simplex confirms it with one factorisation and no pivot (the dual simplex continues from it if a
// row outside turns out violated). Measured against the feasible start below: docs/performance-lp.md.
// For other m, or when that basis is refused (singular or, by rounding, not dual feasible): the
// feasible start. q_ddot0 = J^+ b and t0 = its peak |tau'| is feasible, and it is a vertex of the
// simplex's working set {J rows; the row that attains the peak; q_ddot_j fixed for the n - m
// joints outside a well-conditioned m x m minor of J}. The simplex drops the fixed coordinates as it
// goes, in about 2n pivots from a random state at n = 32 and 64, each an O(n^2) update of the basis
// factorisation (small_lp.hpp). Ties (several torque rows at the peak, both rows of a joint at
// t = 0) make degenerate pivots; after the first one the simplex follows Bland's rule, which cannot
// cycle.
// Warm start: the optimal set of active torque rows of the previous solve. Along a path it is
// almost always still optimal (one factorisation, one feasibility check, one multiplier solve, no
// pivot), or a pivot away. When the new stage makes it primal infeasible (a row outside it became
// violated) its multipliers, which depend on J and M alone, have usually stayed >= 0, and the dual
// simplex continues from it (small_lp.hpp), usually a pivot or two. (From a basis far from the
// optimal one that can take more pivots than a cold start from the dual vertex, which takes none:
// docs/performance-lp.md.) When it is singular, or neither primal nor dual feasible, the solve
// starts cold. How many pivots
// and how often the warm basis holds, measured: docs/performance-lp.md.
//
// The warm basis is a cache of the last solve, not a mode: it changes the work, not the answer,
// wherever the LP's optimal q_ddot is unique (the generic case), because the answer is computed
// from the optimal basis, however it was reached (warm and cold rollouts of paper-3r agree to the
// last bit). Where it is not unique (an optimal edge rather than a vertex), any optimal vertex is
// an answer, with the same t.
//
// Counters: solves (LP solves, one a stage), iterations (simplex pivots, primal and dual, warm and
// cold), warm_starts (stages where the warm basis held: it was nonsingular, and feasible or dual
// feasible, and the simplex from it reached the optimum), cold_starts (the rest, the first stage
// included), degenerate_pivots (pivots of zero length), dual_continuations (warm starts continued by
// the dual simplex from a primal infeasible basis), dual_pivots (their pivots, and those from a
// cold start's dual vertex), feasible_starts (cold starts by the feasible start: m != 2, or the dual
// vertex refused).
#include <cmath>
#include <string>

#include <Eigen/QR>

#include "solvers/backends/small_lp.hpp"
#include "solvers/kernels/inf_norm_lp.hpp"
#include "solvers/kernels/linalg.hpp"
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

struct LpInfLocalOptions {
  // The multipliers sum to 1 (the t column is -1 in every torque row), so this absolute tolerance
  // on their sign is relative to t; a warm vertex is feasible when every torque row holds to tol
  // times the size of its terms. Measured at the optimum of random states: multipliers within
  // 1e-10 of zero occur at n = 32 (rounding); for n <= 16 all were positive.
  double tol = 1e-10;
  // Pivots per LP solve: a cold start from the dual vertex usually none, from the feasible start
  // about 2n at n = 32 and 64 (see the top), a warm one usually none.
  int max_iterations = 100;
  bool warm_start = true;  // start from the previous solve's optimal basis
  // Cold starts (m = 2) at the dual vertex of the largest lower bound (see the top), instead of the
  // feasible start (which m != 2 and a refused dual vertex use anyway): off to compare the two.
  bool dual_vertex_start = true;
  // A warm basis that the new stage makes primal infeasible (a row outside it became violated) but
  // whose multipliers are still >= 0 is continued by the dual simplex instead of a cold restart.
  bool dual_simplex = true;
  // Pivots between fresh factorisations of the simplex basis (product-form updates in between;
  // small_lp.hpp, where the default is measured).
  int refactor_every = 32;
  double min_rcond = 1e-3;  // J is singular below this sigma_min / sigma_max (as ipopt-inf-local, hs-pinv)
  // Null-space damping k (1/s), added to the LP's optimum and projected in the inertia metric
  // (docs/methods.md): the sum tracks exactly but its peak |tau'| is above the LP's.
  double damping = 0.0;

  static void declare(OptionBinder<LpInfLocalOptions>& b) {
    b.real("tol", &LpInfLocalOptions::tol,
           "simplex tolerance: on the sign of multipliers (which sum to 1) and on the feasibility of a warm basis",
           Range::open(0.0, 1e-3));
    b.integer("max_iterations", &LpInfLocalOptions::max_iterations,
              "simplex pivots per LP solve; more is a not_converged status", 1, 100000);
    b.boolean(
        "warm_start", &LpInfLocalOptions::warm_start,
        "start from the previous solve's optimal set of active torque rows (cold when it is infeasible or singular)");
    b.boolean("dual_vertex_start", &LpInfLocalOptions::dual_vertex_start,
              "start cold (m = 2) at the dual vertex of the largest lower bound instead of a feasible point");
    b.boolean("dual_simplex", &LpInfLocalOptions::dual_simplex,
              "continue from a primal infeasible, dual feasible warm basis by the dual simplex (else start cold)");
    b.integer("refactor_every", &LpInfLocalOptions::refactor_every,
              "simplex pivots between fresh factorisations of the basis (product-form updates in between)", 1, 64);
    b.real("min_rcond", &LpInfLocalOptions::min_rcond,
           "J counts as singular when sigma_min/sigma_max of J is below this", Range::open(0.0, 1.0));
    declare_damping(b, &LpInfLocalOptions::damping);
  }
};

class LpInfLocal final : public LocalMethod {
 public:
  using Options = LpInfLocalOptions;
  static constexpr MethodFamily kFamily = MethodFamily::optimisation;
  explicit LpInfLocal(const Options& o) : options_(o) {
    settings_.tol = o.tol;
    settings_.max_iterations = o.max_iterations;
    settings_.refactor_every = o.refactor_every;
    settings_.dual_start = o.dual_simplex;
  }

  void reset(const Problem& p) override {
    const int n = p.robot.dof();
    n_ = n;
    builder_ = InfNormLp(p.robot, p.task_dim());
    lq_.resize(n, p.task_dim());
    damping_.resize(n, p.task_dim());
    qdd0_.resize(n);
    const int m = p.task_dim();
    lp_.resize(n + 1, m, 2 * n, options_.refactor_every);
    lp_.c.setZero();
    lp_.c[n] = 1.0;
    warm_basis_.resize(n + 1 - m);
    free_.resize(m);
    qr_j_ = Eigen::ColPivHouseholderQR<MatrixXd>(m, n);
    have_warm_ = false;
    llt_m_.resize(n);
    y_.resize(n, m);
    up_ = p.robot.tau_max();
    down_ = -p.robot.tau_min();
    solves_ = iterations_ = warm_starts_ = cold_starts_ = degenerate_ = dual_continuations_ = dual_pivots_ = 0;
    feasible_starts_ = 0;
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    const int n = n_;
    const double rcond = lq_.factorise(s.J);
    if (!(rcond >= options_.min_rcond))  // NaN counts as singular
      return StepResult::failure(Status::singular,
                                 "J is singular (sigma_min/sigma_max = " + format_number(rcond) + ")");
    // The programme at this stage, from the one builder of this LP (kernels/inf_norm_lp.hpp).
    builder_.set_stage_scaled(s, lp_.A, lp_.b, lp_.G, lp_.g);
    ++solves_;
    SmallLpOutcome out = SmallLpOutcome::singular_start;
    if (options_.warm_start && have_warm_) {
      lp_.basis = warm_basis_;
      out = lp_.solve(settings_);
      iterations_ += lp_.iterations();
      degenerate_ += lp_.degenerate_steps();
      dual_pivots_ += lp_.dual_iterations();
      if (out == SmallLpOutcome::optimal) {
        ++warm_starts_;
        if (lp_.dual_iterations() > 0) ++dual_continuations_;
      }
    }
    if (out != SmallLpOutcome::optimal) {
      ++cold_starts_;
      if (options_.dual_vertex_start && s.m == 2 && dual_vertex_start(s)) {
        out = lp_.solve(settings_);
        iterations_ += lp_.iterations();
        degenerate_ += lp_.degenerate_steps();
        dual_pivots_ += lp_.dual_iterations();
      }
      if (out != SmallLpOutcome::optimal) {
        ++feasible_starts_;
        feasible_start(s);
        out = lp_.solve(settings_);
        iterations_ += lp_.iterations();
        degenerate_ += lp_.degenerate_steps();
        dual_pivots_ += lp_.dual_iterations();
      }
    }
    have_warm_ = false;
    if (out == SmallLpOutcome::iteration_limit)
      return StepResult::failure(Status::not_converged, "simplex: no optimum within max_iterations = " +
                                                            std::to_string(options_.max_iterations) + " pivots");
    if (out != SmallLpOutcome::optimal)
      return StepResult::failure(Status::solver_error, std::string("simplex: ") + to_string(out));
    qdd = lp_.x().head(n);
    if (StepResult r = damping_.add(s, options_.damping, qdd); !r.ok()) return r;  // - k (I - J_M^+ J) q_dot
    tau.noalias() = s.M * qdd;
    tau += s.h;
    if (!lp_.basis_has_fixed_rows()) {
      warm_basis_ = lp_.basis;
      have_warm_ = true;
    }
    return {};
  }

  nlohmann::json counters() const override {
    return {
        {"solves", solves_},           {"iterations", iterations_},        {"warm_starts", warm_starts_},
        {"cold_starts", cold_starts_}, {"degenerate_pivots", degenerate_}, {"dual_continuations", dual_continuations_},
        {"dual_pivots", dual_pivots_}, {"feasible_starts", feasible_starts_}};
  }

 private:
  // The dual vertex of the largest t_j (see the top) into lp_.basis, for m = 2; false when M is not
  // positive definite or no t_j is finite.
  bool dual_vertex_start(const StageData& s) {
    const int n = n_;
    if (!llt_m_.compute(s.M)) return false;
    y_ = s.J.transpose();
    llt_m_.solveInPlace(y_);  // Y = M^-1 J^T
    const double g0 = s.b[0] + y_.col(0).dot(s.h), g1 = s.b[1] + y_.col(1).dot(s.h);  // b + Y^T h
    const VectorXd &up = up_, &down = down_;
    int best_j = -1;
    double best_t = -1.0, best_sign = 1.0;
    for (int j = 0; j < n; ++j) {
      const double v0 = y_(j, 1), v1 = -y_(j, 0);  // v perpendicular to row j of Y
      const double num = v0 * g0 + v1 * g1;
      const double sign = num >= 0.0 ? 1.0 : -1.0;
      double den = 0.0;
      for (int i = 0; i < n; ++i) {
        if (i == j) continue;
        const double u = sign * (y_(i, 0) * v0 + y_(i, 1) * v1);
        den += u > 0.0 ? u * up[i] : -u * down[i];
      }
      const double t = std::abs(num) / den;
      if (std::isfinite(t) && t > best_t) {
        best_t = t;
        best_j = j;
        best_sign = sign;
      }
    }
    if (best_j < 0) return false;
    const double v0 = y_(best_j, 1), v1 = -y_(best_j, 0);
    for (int i = 0, r = 0; i < n; ++i) {
      if (i == best_j) continue;
      const double u = best_sign * (y_(i, 0) * v0 + y_(i, 1) * v1);
      lp_.basis[r++] = u > 0.0 ? i : n + i;  // the upper row of joint i, or its lower one
    }
    return true;
  }

  // The feasible working set (see the top), after lq_.factorise(s.J).
  void feasible_start(const StageData& s) {
    const int n = n_;
    lq_.min_norm_solve(s.b, qdd0_);
    // The row attaining the peak at (q_ddot0, t): the smallest index among ties.
    int peak_row = 0;
    double peak = -INFINITY;
    for (int k = 0; k < 2 * n; ++k) {
      const double v = lp_.G.row(k).head(n).dot(qdd0_) - lp_.g[k];
      if (v > peak) {
        peak = v;
        peak_row = k;
      }
    }
    // m columns of J with a well-conditioned square minor stay free: for m = 2 the pair with the
    // largest |2 x 2 minor|, otherwise the first m pivots of a column-pivoted QR of J (greedy).
    if (s.m == 2) {
      double best = -1.0;
      free_ << 0, 1;
      for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
          const double d = std::abs(s.J(0, i) * s.J(1, j) - s.J(0, j) * s.J(1, i));
          if (d > best) {
            best = d;
            free_ << i, j;
          }
        }
    } else {
      qr_j_.compute(s.J);
      free_ = qr_j_.colsPermutation().indices().head(s.m);
    }
    int r = 0;
    for (int j = 0; j < n; ++j)
      if ((free_.array() != j).all()) lp_.basis[r++] = 2 * n + j;  // fixed coordinate j
    lp_.basis[r] = peak_row;
    lp_.fixed.head(n) = qdd0_;
    lp_.fixed[n] = 0.0;
  }

  Options options_;
  SmallLpSettings settings_;
  int n_ = 0;
  InfNormLp builder_;
  TaskLQ lq_;
  InertiaNullSpaceDamping damping_;
  VectorXd qdd0_;
  SmallLp lp_;
  Eigen::VectorXi warm_basis_;
  Eigen::VectorXi free_;                       // m coordinates of q_ddot left free in the feasible start
  Eigen::ColPivHouseholderQR<MatrixXd> qr_j_;  // of J (m x n), to choose them for m > 2
  Cholesky llt_m_;                             // of M, for the dual vertex start
  MatrixXd y_;                                 // M^-1 J^T
  VectorXd up_, down_;                         // tau_max, |tau_min|
  bool have_warm_ = false;
  long solves_ = 0, iterations_ = 0, warm_starts_ = 0, cold_starts_ = 0, degenerate_ = 0;
  long dual_continuations_ = 0, dual_pivots_ = 0, feasible_starts_ = 0;
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(LpInfLocal, "lp-inf-local",
                          "Local infinity-norm torque minimisation (an LP in q_ddot and t) by a warm-started dense "
                          "simplex at each stage");

}  // namespace rrb
