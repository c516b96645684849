// lp-inf-local's warm start and its simplex: the warm start along a rollout (it holds, and it changes
// nothing) and between unrelated states (it falls back), the updated basis factorisation against a
// fresh one after many pivots, the dual simplex from a primal infeasible warm basis against a cold
// solve, and the pivots a solve along its own rollout at n = 7.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "bench/run/rollout.hpp"
#include "lp_tests.hpp"
#include "problems/io/generate.hpp"
#include "problems/io/problem_file.hpp"
#include "random_states.hpp"
#include "solvers/backends/small_lp.hpp"
#include "solvers/kernels/lp_certificate.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb {
namespace {

using rrb::testing::checked_peak;
using rrb::testing::counter;
using rrb::testing::evaluate;
using rrb::testing::Evaluated;
using rrb::testing::make;
using rrb::testing::peak;
using rrb::testing::RandomStates;
using rrb::testing::rel;
using rrb::testing::sigma_ratio;
constexpr auto& kProblems = rrb::testing::kLpProblems;

TEST(LpInfLocal, WarmStartHoldsAlongARolloutAndChangesNothing) {
  for (const char* name : {"paper-3r", "chain-8-gravity"}) {
    Problem p = load_catalogue_problem(name);
    // The local infinity-norm optimum drives chain-8-gravity into an unstable self-motion (every
    // inf-local method's run diverges there after ~0.27 s, Ipopt's and NLopt's too): compare the
    // part before it.
    if (p.robot.dof() == 8) p.duration = std::min(p.duration, 0.2);
    MadeMethod warm = make("lp-inf-local", p), cold = make("lp-inf-local", p, {{"warm_start", "false"}});
    RolloutOptions o;
    o.record_series = true;
    const RunRecord rw = rollout(p, *warm.method, o), rc = rollout(p, *cold.method, o);
    ASSERT_EQ(rw.status, Status::ok) << rw.message;
    ASSERT_EQ(rc.status, Status::ok) << rc.message;
    ASSERT_EQ(rw.summary.steps, rc.summary.steps);
    const double scale = 1.0 + rc.series.tau.cwiseAbs().maxCoeff();
    const double dtau = (rw.series.tau - rc.series.tau).cwiseAbs().maxCoeff();
    const double dqdd = (rw.series.qdd - rc.series.qdd).cwiseAbs().maxCoeff();
    const double dq = (rw.series.q - rc.series.q).cwiseAbs().maxCoeff();
    EXPECT_LT(dtau, 1e-9 * scale) << name;
    EXPECT_LT(dqdd, 1e-9 * (1.0 + rc.series.qdd.cwiseAbs().maxCoeff())) << name;
    EXPECT_LT(dq, 1e-9) << name;
    EXPECT_LT(std::abs(rw.summary.tau_norm_peak - rc.summary.tau_norm_peak), 1e-9) << name;

    const long solves = rw.counters["solves"].get<long>(), held = rw.counters["warm_starts"].get<long>();
    EXPECT_GE(solves, 4L * rw.summary.steps) << name;  // four stages a step (and the end node)
    EXPECT_GE(held, solves * 95 / 100) << name << ": the warm basis held at " << held << " of " << solves << " stages";
    EXPECT_EQ(rw.counters["cold_starts"].get<long>(), solves - held) << name;
    EXPECT_EQ(rc.counters["warm_starts"].get<long>(), 0) << name;
    EXPECT_EQ(rc.counters["cold_starts"].get<long>(), rc.counters["solves"].get<long>()) << name;
    // Most warm stages need no pivot at all, and a cold one, from the dual vertex of the largest
    // lower bound, none either but for rounding and ties (the warm start saves M's Cholesky and the
    // enumeration of the n dual vertices: time, not pivots).
    const long warm_iterations = rw.counters["iterations"].get<long>();
    const long cold_iterations = rc.counters["iterations"].get<long>();
    EXPECT_LE(10 * cold_iterations, solves) << name;
    EXPECT_EQ(rc.counters["feasible_starts"].get<long>(), 0) << name;
    const double warm_pivots = static_cast<double>(warm_iterations) / static_cast<double>(solves);
    const double cold_pivots = static_cast<double>(cold_iterations) / static_cast<double>(solves);
    std::cout << name << ": warm basis held at " << held << " of " << solves << " stages, " << warm_pivots
              << " pivots a stage warm, " << cold_pivots << " cold; warm vs cold: max |d tau| " << format_number(dtau)
              << ", max |d q_ddot| " << format_number(dqdd) << ", max |d q| " << format_number(dq) << "\n";
    RecordProperty(std::string(name) + "_warm_held", std::to_string(held) + "/" + std::to_string(solves));
  }
}

TEST(LpInfLocal, WarmBasisFromAnUnrelatedStateStillGivesTheOptimum) {
  // Unrelated random states one after the other: the warm basis is often infeasible there, and the
  // solve falls back to a cold start; either way the answer is the cold solve's.
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    MadeMethod warm = make("lp-inf-local", p), cold = make("lp-inf-local", p, {{"warm_start", "false"}});
    RandomStates states(p, 5);
    constexpr int kStates = 60;
    for (int trial = 0; trial < kStates; ++trial) {
      const StageData& s = states.next();
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      const double tw = checked_peak(p, s, evaluate(*warm.method, s), what + " warm");
      const double tc = checked_peak(p, s, evaluate(*cold.method, s), what + " cold");
      EXPECT_LT(rel(tw, tc), 1e-12) << what;
    }
    const long held = counter(*warm.method, "warm_starts"), colds = counter(*warm.method, "cold_starts");
    EXPECT_EQ(held + colds, kStates) << name;
    EXPECT_GE(colds, 1 + kStates / 10) << name << ": expected many fallbacks between unrelated states";
    std::cout << name << ": unrelated states: warm basis held " << held << ", fell back to cold " << colds - 1
              << " times\n";
  }
}

// The rows of the normalised LP at a stage into a SmallLp (as lp-inf-local fills them), and a cold
// start of the test's own: every coordinate fixed at a feasible point (q_ddot = J^+ b, t = its
// peak) but the two columns of J with the largest 2 x 2 minor.
void fill_small_lp(const Problem& p, const StageData& s, SmallLp& lp) {
  const int n = p.robot.dof();
  lp.A.setZero();
  lp.A.leftCols(n) = s.J;
  lp.b = s.b;
  lp.c.setZero();
  lp.c[n] = 1.0;
  for (int i = 0; i < n; ++i) {
    const double up = p.robot.planar()->tau_max[i], down = std::abs(p.robot.planar()->tau_min[i]);
    lp.G.row(i) << s.M.row(i) / up, -1.0;
    lp.g[i] = -s.h[i] / up;
    lp.G.row(n + i) << -s.M.row(i) / down, -1.0;
    lp.g[n + i] = s.h[i] / down;
  }
}
void fixed_start(const Problem& p, const StageData& s, SmallLp& lp) {
  const int n = p.robot.dof();
  const VectorXd q0 = MatrixXd(s.J).completeOrthogonalDecomposition().pseudoInverse() * s.b;
  int a = 0, c = 1;
  double best = -1;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (const double d = std::abs(s.J(0, i) * s.J(1, j) - s.J(0, j) * s.J(1, i)); d > best) {
        best = d;
        a = i;
        c = j;
      }
  int r = 0;
  for (int j = 0; j <= n; ++j)
    if (j != a && j != c) lp.basis[r++] = 2 * n + j;
  lp.fixed.head(n) = q0;
  lp.fixed[n] = peak(p.robot, s.M * q0 + s.h);
}

// The vertex and the multipliers of a working set from its own dense LU (Eigen's full-pivot LU).
void fresh_vertex(const SmallLp& lp, int mi, VectorXd& x, VectorXd& lambda) {
  const int nv = lp.variables(), me = static_cast<int>(lp.A.rows());
  MatrixXd B(nv, nv);
  VectorXd rhs(nv);
  B.topRows(me) = lp.A;
  rhs.head(me) = lp.b;
  for (int r = 0; r < nv - me; ++r) {
    const int e = lp.basis[r];
    if (e < mi) {
      B.row(me + r) = lp.G.row(e);
      rhs[me + r] = lp.g[e];
    } else {
      B.row(me + r).setZero();
      B(me + r, e - mi) = 1.0;
      rhs[me + r] = lp.fixed[e - mi];
    }
  }
  const Eigen::FullPivLU<MatrixXd> lu(B);
  x = lu.solve(rhs);
  lambda = lu.transpose().solve(-lp.c);
}

TEST(LpInfLocal, UpdatedFactorisationMatchesAFreshOneAfterManyPivots) {
  // Cold solves of long chains with the refactorisation turned off (every pivot an eta of the
  // product-form update, nothing recomputed at the end): the vertex and multipliers the updates
  // reach must be those of a fresh factorisation of the final working set, and the optimum that of
  // the default solve (which refactorises and checks at the end).
  for (int n : {16, 32, 64}) {
    const Problem p = generate_chain(n);
    RandomStates states(p, 43);
    SmallLp updated, fresh;
    updated.resize(n + 1, 2, 2 * n, 1000);
    fresh.resize(n + 1, 2, 2 * n);
    SmallLpSettings no_refresh;
    no_refresh.refactor_every = 1000;
    no_refresh.refresh_at_end = false;
    no_refresh.max_iterations = 1000;
    SmallLpSettings defaults;
    defaults.max_iterations = 1000;
    double worst_x = 0, worst_lambda = 0;
    int pivots = 0;
    for (int trial = 0; trial < 5; ++trial) {
      const StageData& s = states.next();
      const std::string what = "n = " + std::to_string(n) + " trial " + std::to_string(trial);
      fill_small_lp(p, s, updated);
      fixed_start(p, s, updated);
      fill_small_lp(p, s, fresh);
      fixed_start(p, s, fresh);
      ASSERT_EQ(updated.solve(no_refresh), SmallLpOutcome::optimal) << what;
      ASSERT_EQ(fresh.solve(defaults), SmallLpOutcome::optimal) << what;
      EXPECT_EQ(updated.refactorisations(), 1) << what << ": only the start is factorised";
      EXPECT_GE(updated.iterations(), n - 1) << what << ": the n - 1 fixed coordinates leave";
      pivots += updated.iterations();
      VectorXd x, lambda;
      fresh_vertex(updated, 2 * n, x, lambda);
      const double dx = (updated.x() - x).cwiseAbs().maxCoeff() / (1 + x.cwiseAbs().maxCoeff());
      const double dl = (updated.multipliers() - lambda.tail(n - 1)).cwiseAbs().maxCoeff();  // they sum to 1
      // Two factorisations of the same B agree to about cond(B) eps, and B's condition grows with
      // M's (~1e6 at n = 32 on these chains): the bounds are those of the duality test above.
      EXPECT_LT(dx, 1e-9) << what;
      EXPECT_LT(dl, 1e-9) << what;
      EXPECT_LT(rel(updated.x()[n], fresh.x()[n]), 1e-10) << what;
      // And the default solve's answer is the fresh factorisation's of its own final basis.
      fresh_vertex(fresh, 2 * n, x, lambda);
      EXPECT_LT((fresh.x() - x).cwiseAbs().maxCoeff() / (1 + x.cwiseAbs().maxCoeff()), 1e-9) << what;
      worst_x = std::max(worst_x, dx);
      worst_lambda = std::max(worst_lambda, dl);
    }
    std::cout << "n = " << n << ": " << pivots / 5.0 << " pivots a cold solve on updates alone; worst |x - x_fresh| "
              << format_number(worst_x) << " (relative), |mu - mu_fresh| " << format_number(worst_lambda) << "\n";
  }
}

// The active rows of an answer (within 1e-9 relative of its peak t).
std::vector<int> active_rows(const Problem& p, const StageData& s, const VectorXd& qdd) {
  const int n = p.robot.dof();
  const VectorXd tau = s.M * qdd + s.h;
  const double t = peak(p.robot, tau);
  std::vector<int> rows;
  for (int k = 0; k < 2 * n; ++k) {
    const int i = k % n;
    const double v = k < n ? tau[i] / p.robot.planar()->tau_max[i] : -tau[i] / std::abs(p.robot.planar()->tau_min[i]);
    if (std::abs(v - t) <= 1e-9 * std::max(1.0, t)) rows.push_back(k);
  }
  return rows;
}

// Whether the vertex of J and the given torque rows at state s is infeasible there (a row outside
// the set is violated by more than 1e-9 relative): from its own dense solve.
bool vertex_infeasible(const Problem& p, const StageData& s, const std::vector<int>& rows) {
  const int n = p.robot.dof();
  MatrixXd B = MatrixXd::Zero(n + 1, n + 1);
  VectorXd rhs(n + 1);
  B.topLeftCorner(2, n) = s.J;
  rhs.head(2) = s.b;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const int k = rows[r], i = k % n;
    const double sign = k < n ? 1.0 : -1.0;
    const double limit = k < n ? p.robot.planar()->tau_max[i] : std::abs(p.robot.planar()->tau_min[i]);
    B.row(2 + static_cast<Eigen::Index>(r)) << sign * s.M.row(i) / limit, -1.0;
    rhs[2 + static_cast<Eigen::Index>(r)] = -sign * s.h[i] / limit;
  }
  const VectorXd x = Eigen::FullPivLU<MatrixXd>(B).solve(rhs);
  const VectorXd tau = s.M * x.head(n) + s.h;
  return peak(p.robot, tau) > x[n] + 1e-9 * std::max(1.0, std::abs(x[n]));
}

TEST(LpInfLocal, DualSimplexFromAnInfeasibleWarmBasisReachesTheColdOptimum) {
  // A state, then the same state with h and b moved further and further: the multipliers of a basis
  // depend on J and M alone, so the previous optimal basis stays dual feasible while the moves make
  // it primal infeasible (checked here by solving for its vertex): the dual simplex continues from it,
  // and must reach the cold solve's optimum.
  for (int n : {3, 7, 16, 32}) {
    const Problem p = generate_chain(n);
    RandomStates states(p, 47);
    MadeMethod warm = make("lp-inf-local", p), cold = make("lp-inf-local", p, {{"warm_start", "false"}});
    std::uniform_real_distribution<double> u(-1, 1);
    int infeasible = 0, compared = 0, certified = 0;
    double worst = 0;
    for (int trial = 0; trial < 10; ++trial) {
      StageData s = states.next();
      std::vector<int> previous;
      for (int k = 0; k < 8; ++k) {
        if (k > 0) {
          const double scale = 0.1 * k;
          for (int i = 0; i < n; ++i) s.h[i] += scale * u(states.rng()) * std::abs(s.h[i]);
          s.b += scale * s.b.norm() * Eigen::Vector2d(u(states.rng()), u(states.rng()));
        }
        const std::string what =
            "n = " + std::to_string(n) + " trial " + std::to_string(trial) + " move " + std::to_string(k);
        const bool was_infeasible = static_cast<int>(previous.size()) == n - 1 && vertex_infeasible(p, s, previous);
        const Evaluated ew = evaluate(*warm.method, s), ec = evaluate(*cold.method, s);
        const double tw = checked_peak(p, s, ew, what + " warm"), tc = checked_peak(p, s, ec, what + " cold");
        // Up to n = 16 the optimum is well determined: the same t to 1e-12 and the same q_ddot. At
        // n = 32, M's condition (~1e6; the tip links are light) leaves t to ~1e-10 (each answer is
        // certified to 1e-10, as in the duality test above, so the two agree to 2e-10) and q_ddot's
        // light-joint components nearly free along the optimal face: there the warm answer is
        // checked by its own duality certificate instead.
        EXPECT_LT(rel(tw, tc), n <= 16 ? 1e-12 : 2e-10) << what;
        if (n <= 16) {
          EXPECT_LT((ew.qdd - ec.qdd).norm(), 1e-9 * (1 + ec.qdd.norm())) << what;
        }
        if (const LpCertificate cert = lp_duality_certificate(p.robot, s, ew.qdd); cert.generic) {
          EXPECT_GE(cert.min_mu, -1e-9) << what;
          EXPECT_LT(rel(tw, cert.dual), 1e-10) << what;
          ++certified;
        }
        worst = std::max(worst, rel(tw, tc));
        infeasible += was_infeasible ? 1 : 0;
        ++compared;
        previous = active_rows(p, s, ec.qdd);
      }
    }
    const long continued = counter(*warm.method, "dual_continuations");
    EXPECT_GE(infeasible, 8) << "n = " << n << ": the moves should make the warm basis infeasible";
    // The warm basis is dual feasible at every move, so each infeasible one is a dual continuation
    // and only the first state of each trial starts cold (the previous trial's basis is unrelated
    // and may be dual infeasible too). At n = 32 the multipliers are ~1e-10 off by rounding (the
    // duality test above), so a basis with a multiplier about zero may count as dual infeasible
    // and start cold: a few are allowed there.
    const int slack = n <= 16 ? 0 : compared / 20;
    EXPECT_GE(continued, infeasible - slack) << "n = " << n;
    EXPECT_LE(counter(*warm.method, "cold_starts"), 10 + slack) << "n = " << n;
    EXPECT_GE(certified, compared / 2) << "n = " << n;
    std::cout << "n = " << n << ": " << infeasible << " of " << compared << " warm bases primal infeasible, "
              << continued << " dual continuations, " << counter(*warm.method, "cold_starts") << " cold starts, "
              << certified << " warm answers certified, " << counter(*warm.method, "dual_pivots")
              << " dual pivots; worst |t_warm - t_cold| / max(1, t) " << format_number(worst) << "\n";
  }
}

TEST(LpInfLocal, FewPivotsASolveAlongARolloutAtN7) {
  // The first 200 nodes of lp-inf-local's own rollout on the generated 7-link chain (its optimal
  // active set changes along it, unlike along hs-pinv's; the run diverges later, as on
  // chain-8-gravity), solved warm: the goal is at most 0.3 pivots a solve (the peers need
  // about 0.2; restarting cold from an infeasible warm basis took 0.68). Each node where the optimal
  // active set changed (from cold solves, independently of the warm path) needs at least one pivot
  // or a cold start (which lands on the optimal vertex directly), so that count bounds the pivots
  // and cold starts from below.
  const Problem p = generate_chain(7);
  MadeMethod hs = make("lp-inf-local", p);
  RolloutOptions o;
  o.record_series = true;
  const RunRecord r = rollout(p, *hs.method, o);
  const int nodes = static_cast<int>(r.series.t.size());
  ASSERT_GE(nodes, 200) << r.message;
  RobotWorkspace ws(p.robot);
  StageData s(p);
  MadeMethod warm = make("lp-inf-local", p), cold = make("lp-inf-local", p, {{"warm_start", "false"}});
  const int first = 0;
  std::vector<int> previous;
  long changes = 0, first_pivots = 0, first_colds = 0;
  for (int k = first; k < first + 200; ++k) {
    const double t = r.series.t[static_cast<std::size_t>(k)];
    evaluate_stage(p, t, p.path->piece_at(t), r.series.q.col(k), r.series.qd.col(k), ws, s);
    const Evaluated ew = evaluate(*warm.method, s), ec = evaluate(*cold.method, s);
    const std::string what = "node " + std::to_string(k);
    EXPECT_LT(rel(checked_peak(p, s, ew, what), checked_peak(p, s, ec, what)), 1e-12) << what;
    if (k == first) {
      first_pivots = counter(*warm.method, "iterations");
      first_colds = counter(*warm.method, "cold_starts");
    }
    const std::vector<int> active = active_rows(p, s, ec.qdd);
    if (k > first && active.size() == 6 && previous.size() == 6 && active != previous) ++changes;
    previous = active;
  }
  const long pivots = counter(*warm.method, "iterations") - first_pivots;
  const double per_solve = static_cast<double>(pivots) / 199.0;
  EXPECT_EQ(counter(*warm.method, "solves"), 200);
  EXPECT_GE(pivots + counter(*warm.method, "cold_starts") - first_colds, changes);
  EXPECT_LE(per_solve, 0.3);
  std::cout << "n = 7 rollout: " << per_solve << " pivots a warm solve (" << pivots << " in 199), " << changes
            << " changes of the optimal active set, " << counter(*warm.method, "cold_starts") << " cold starts, "
            << counter(*warm.method, "dual_continuations") << " dual continuations\n";
}

}  // namespace
}  // namespace rrb
