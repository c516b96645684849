// lp-inf-local (the local infinity-norm LP by a warm-started dense simplex) against references that
// share no code with it: ipopt-inf-local at a tight tolerance, and the LP solved by enumerating its
// vertices; the warm start along a rollout (it holds, and it changes nothing); degenerate vertices
// and ties; the simplex's updated factorisation against a fresh one, and its dual simplex from a
// primal infeasible warm basis against a cold solve; failures as statuses; no heap allocation in
// evaluate().
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "bench/run/rollout.hpp"
#include "problems/io/generate.hpp"
#include "problems/io/problem_file.hpp"
#include "random_states.hpp"
#include "solvers/backends/small_lp.hpp"
#include "solvers/kernels/lp_certificate.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

// Heap allocations are counted by interposing glibc's malloc family (Eigen allocates through
// malloc, operator new does too). Not under a sanitizer, which interposes them itself.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RRB_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define RRB_COUNT_MALLOC 0
#endif
#endif
#if !defined(RRB_COUNT_MALLOC) && defined(__GLIBC__)
#define RRB_COUNT_MALLOC 1
#endif
#ifndef RRB_COUNT_MALLOC
#define RRB_COUNT_MALLOC 0
#endif

#if RRB_COUNT_MALLOC
namespace {

std::atomic<long> g_allocations{0};
}
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void* malloc(std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
void* realloc(void* p, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** p, std::size_t alignment, std::size_t size) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *p = __libc_memalign(alignment, size);
  return *p ? 0 : ENOMEM;
}
}
#endif

namespace rrb {
namespace {

using rrb::testing::peak;
using rrb::testing::RandomStates;
using rrb::testing::sigma_ratio;

MadeMethod make(const std::string& name, const Problem& p, const OptionText& opts = {}) {
  MadeMethod m = method_registry().make(name, opts);
  m.method->reset(p);
  return m;
}

// ipopt-inf-local made tight enough for a 1e-9 comparison: tol 1e-12 (it keeps the LP's bounds
// exact, bound_relax_factor = 0, without which Ipopt's peak sits up to ~1.5e-8 above the optimum at
// any tol).
MadeMethod make_tight_ipopt(const Problem& p) { return make("ipopt-inf-local", p, {{"tol", "1e-12"}}); }

struct Evaluated {
  StepResult result;
  VectorXd qdd, tau;
};
Evaluated evaluate(LocalMethod& m, const StageData& s) {
  const auto n = s.M.rows();
  Evaluated e{{}, VectorXd::Zero(n), VectorXd::Zero(n)};
  e.result = m.evaluate(s, e.qdd, e.tau);
  return e;
}

// Checks what every answer must satisfy and returns its peak |tau'|.
double checked_peak(const Problem& p, const StageData& s, const Evaluated& e, const std::string& what) {
  EXPECT_TRUE(e.result.ok()) << what << ": " << e.result.message;
  EXPECT_LT((s.J * e.qdd - s.b).norm(), 1e-10 * (1 + s.b.norm())) << what;
  EXPECT_LT((e.tau - (s.M * e.qdd + s.h)).norm(), 1e-12 * (1 + e.tau.norm())) << what;
  return peak(p.robot, e.tau);
}

double rel(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

// The LP min t s.t. J x = b, tau'_i(x) <= t and -tau'_i(x) <= t, by enumeration of its vertices
// (rows built here in normalised form). With n + 1 unknowns and 2 equalities a vertex has n - 1
// active inequalities among the 2n; the feasible set has no line (t >= |tau'_i| and M is
// invertible), so the bounded optimum is at a vertex.
double vertex_enumeration_reference(const Problem& p, const StageData& s, int* vertices = nullptr) {
  const int n = p.robot.dof();
  MatrixXd G(2 * n, n + 1);  // G x <= g
  VectorXd g(2 * n);
  for (int i = 0; i < n; ++i) {
    const double up = p.robot.planar()->tau_max[i], down = std::abs(p.robot.planar()->tau_min[i]);
    G.row(i) << s.M.row(i) / up, -1.0;
    g[i] = -s.h[i] / up;
    G.row(n + i) << -s.M.row(i) / down, -1.0;
    g[n + i] = s.h[i] / down;
  }
  double best = INFINITY;
  int feasible = 0;
  std::vector<int> pick(2 * n, 0);
  std::fill(pick.begin(), pick.begin() + (n - 1), 1);
  MatrixXd A(n + 1, n + 1);
  VectorXd r(n + 1);
  A.topLeftCorner(2, n) = s.J;
  A.topRightCorner(2, 1).setZero();
  r.head(2) = s.b;
  do {
    for (int i = 0, k = 2; i < 2 * n; ++i)
      if (pick[i]) {
        A.row(k) = G.row(i);
        r[k++] = g[i];
      }
    const Eigen::FullPivLU<MatrixXd> lu(A);
    if (!lu.isInvertible()) continue;
    const VectorXd x = lu.solve(r);
    if ((A * x - r).norm() > 1e-9 * (1 + r.norm())) continue;
    if ((G * x - g).maxCoeff() > 1e-10 * std::max(1.0, std::abs(x[n]))) continue;
    ++feasible;
    best = std::min(best, x[n]);
  } while (std::prev_permutation(pick.begin(), pick.end()));
  if (vertices) *vertices = feasible;
  return best;
}

long counter(const LocalMethod& m, const char* name) { return m.counters()[name].get<long>(); }

const char* const kProblems[] = {"paper-3r", "chain-4-gravity", "chain-8-gravity"};

TEST(LpInfLocal, SameOptimumAsIpoptOnRandomStates) {
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    MadeMethod lp = make("lp-inf-local", p), ipopt = make_tight_ipopt(p);
    RandomStates states(p, 7);
    double worst = 0;
    constexpr int kStates = 40;
    for (int trial = 0; trial < kStates; ++trial) {
      const StageData& s = states.next();
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      const double t_lp = checked_peak(p, s, evaluate(*lp.method, s), what + " lp");
      const Evaluated ei = evaluate(*ipopt.method, s);
      ASSERT_TRUE(ei.result.ok()) << what << " ipopt: " << ei.result.message;
      const double t_ipopt = peak(p.robot, ei.tau);
      EXPECT_LT(rel(t_lp, t_ipopt), 1e-9) << what << ": lp " << t_lp << ", ipopt " << t_ipopt;
      // Ipopt's interior point sits on the feasible side, so its peak is never the lower one.
      EXPECT_LE(t_lp, t_ipopt + 1e-12 * std::max(1.0, t_ipopt)) << what;
      worst = std::max(worst, rel(t_lp, t_ipopt));
    }
    std::cout << name << ": worst |t_lp - t_ipopt| / max(1, t) = " << format_number(worst) << " over " << kStates
              << " random states (Ipopt tol = 1e-12)\n";
    RecordProperty(std::string(name) + "_worst_lp_ipopt", format_number(worst));
  }
}

TEST(LpInfLocal, SameOptimumAsVertexEnumeration) {
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    MadeMethod lp = make("lp-inf-local", p);
    RandomStates states(p, 11);
    double worst = 0;
    const int kStates = p.robot.dof() > 4 ? 10 : 40;  // C(16, 7) = 11440 subsets a state for n = 8
    for (int trial = 0; trial < kStates; ++trial) {
      const StageData& s = states.next();
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      const double t_lp = checked_peak(p, s, evaluate(*lp.method, s), what);
      int vertices = 0;
      const double ref = vertex_enumeration_reference(p, s, &vertices);
      ASSERT_GT(vertices, 0) << what;
      EXPECT_LT(rel(t_lp, ref), 1e-9) << what << ": lp " << t_lp << ", vertices " << ref;
      worst = std::max(worst, rel(t_lp, ref));
    }
    std::cout << name << ": worst |t_lp - t_enumeration| / max(1, t) = " << format_number(worst) << " over " << kStates
              << " random states\n";
  }
}

// A long chain (the scaling suite runs up to n = 32): chain-8-gravity's path and gravity, n equal
// links of 0.1 m, limits falling from base to tip.
Problem long_chain(int n) {
  Problem p = load_catalogue_problem("chain-8-gravity");
  p.robot.planar()->links.assign(static_cast<std::size_t>(n), Link{0.5, 0.1, 0.05, 0.5 * 0.1 * 0.1 / 12});
  p.robot.planar()->tau_max.resize(n);
  for (int i = 0; i < n; ++i) p.robot.planar()->tau_max[i] = 0.5 + 0.25 * (n - i);
  p.robot.planar()->tau_min = -0.8 * p.robot.planar()->tau_max;  // asymmetric
  p.q0 = VectorXd::Constant(n, 0.1);
  p.qd0 = VectorXd::Zero(n);
  return p;
}

TEST(LpInfLocal, DualityCertifiesTheOptimumUpToLongChains) {
  std::vector<Problem> problems;
  for (const char* name : kProblems) problems.push_back(load_catalogue_problem(name));
  for (int n : {16, 32}) problems.push_back(long_chain(n));
  // The arms: m = 3 and 6 task rows, n + 1 - m active torque rows at a generic vertex.
  for (const char* name : {"panda-line", "iiwa-line", "panda-pose-line"}) problems.push_back(load_catalogue_problem(name));
  for (const Problem& p : problems) {
    const int n = p.robot.dof();
    MadeMethod lp = make("lp-inf-local", p);
    RandomStates states(p, 41);
    double worst = 0, worst_mu = INFINITY;
    int certified = 0;
    constexpr int kStates = 20;
    for (int trial = 0; trial < kStates; ++trial) {
      const StageData& s = states.next();
      const std::string what = "n = " + std::to_string(n) + " trial " + std::to_string(trial);
      const Evaluated e = evaluate(*lp.method, s);
      const double t = checked_peak(p, s, e, what);
      const LpCertificate cert = lp_duality_certificate(p.robot, s, e.qdd);
      if (!cert.generic) continue;
      ++certified;
      // The multipliers sum to 1; at n = 32 (M's condition ~1e6) rounding leaves them ~1e-10 off.
      EXPECT_GE(cert.min_mu, -1e-9) << what;
      worst_mu = std::min(worst_mu, cert.min_mu);
      EXPECT_LT(rel(t, cert.dual), 1e-10) << what << ": peak " << t << ", dual " << cert.dual;
      worst = std::max(worst, rel(t, cert.dual));
    }
    EXPECT_GE(certified, kStates * 3 / 4) << "n = " << n << ", m = " << p.task_dim();
    const double pivots = static_cast<double>(counter(*lp.method, "iterations")) / kStates;
    std::cout << "n = " << n << ", m = " << p.task_dim() << ": " << certified << " of " << kStates
              << " states certified, worst |peak - dual| / max(1, t) = " << format_number(worst)
              << ", least multiplier " << format_number(worst_mu) << ", " << pivots << " pivots a solve\n";
  }
}

TEST(LpInfLocal, NoOtherExactMethodHasALowerPeak) {
  // The optimum is a lower bound on the peak |tau'| of every exactly tracking method at the state.
  // The other inf-local methods solve the same LP, to their solvers' tolerances: compared above.
  std::vector<std::string> others;
  for (const MethodInfo& m : method_registry().list())
    if (m.kind == MethodKind::local && m.exact_tracking && m.name.find("-inf-local") == std::string::npos)
      others.push_back(m.name);
  ASSERT_NE(std::find(others.begin(), others.end(), "hs-pinv"), others.end());
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    MadeMethod lp = make("lp-inf-local", p);
    RandomStates states(p, 21);
    int comparisons = 0;
    double least_margin = INFINITY;
    for (int trial = 0; trial < 20; ++trial) {
      const StageData& s = states.next();
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      const double t = checked_peak(p, s, evaluate(*lp.method, s), what);
      for (const std::string& other : others) {
        MadeMethod m = make(other, p);  // fresh per state: a stateful method plans at its first step
        EventLog events;
        if (!m.method->begin_step(s, events).ok()) continue;
        const Evaluated e = evaluate(*m.method, s);
        if (!e.result.ok() || (s.J * e.qdd - s.b).norm() > 1e-8 * (1 + s.b.norm())) continue;
        const double pk = peak(p.robot, e.tau);
        EXPECT_LE(t, pk + 1e-12 * std::max(1.0, pk)) << what << " " << other;
        least_margin = std::min(least_margin, pk - t);
        ++comparisons;
      }
    }
    EXPECT_GE(comparisons, 20) << name;
    std::cout << name << ": " << comparisons << " comparisons with " << others.size()
              << " methods, least peak_other - t = " << format_number(least_margin) << "\n";
  }
}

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

// A state made so that every joint is at the optimal peak t*: a vertex with n active rows where
// n - 1 make a basis (primal degenerate), and every joint ties at the cold start.
struct Degenerate {
  StageData s;
  VectorXd qdd;  // the unique optimum
  double t = 0;
};
Degenerate all_joints_at_the_peak(const Problem& p, const StageData& base, std::mt19937& rng) {
  const int n = p.robot.dof();
  std::uniform_real_distribution<double> u(-1, 1);
  Degenerate d{base, VectorXd(n), 0.5};
  // Signs and equal multipliers mu_i = 1/n; optimality needs sum_i mu_i s_i M_i / limit_i in the row
  // space of J, so J's first row is made that vector (scaled as the state's first row).
  VectorXd sign(n), limit(n);
  for (int i = 0; i < n; ++i) {
    sign[i] = u(rng) >= 0 ? 1.0 : -1.0;
    limit[i] = sign[i] > 0 ? p.robot.planar()->tau_max[i] : std::abs(p.robot.planar()->tau_min[i]);
  }
  const VectorXd v = d.s.M.transpose() * sign.cwiseQuotient(limit) / n;
  d.s.J.row(0) = v.transpose() * (base.J.row(0).norm() / v.norm());
  const Eigen::Vector2d w(u(rng), u(rng));
  d.qdd = d.s.J.transpose() * w;  // the minimum-norm solution of J q_ddot = b: the cold start
  d.s.b = d.s.J * d.qdd;
  const VectorXd tau = d.t * sign.cwiseProduct(limit);
  d.s.h = tau - d.s.M * d.qdd;
  return d;
}

TEST(LpInfLocal, DegenerateVertexWithEveryJointAtThePeak) {
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    RandomStates states(p, 17);
    double worst_t = 0, worst_qdd = 0;
    long degenerate_pivots = 0;
    for (int trial = 0; trial < 10; ++trial) {
      const Degenerate d = all_joints_at_the_peak(p, states.next(), states.rng());
      if (sigma_ratio(d.s.J) < 1e-2) continue;
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      for (const char* warm : {"true", "false", "feasible"}) {
        // "feasible": warm, from the feasible cold start, which meets every joint tied at the peak.
        const bool feasible = warm[0] == 'f';
        MadeMethod m = make("lp-inf-local", p,
                            {{"warm_start", feasible ? "true" : warm}, {"dual_vertex_start", feasible ? "false" : "true"}});
        const Evaluated first = evaluate(*m.method, d.s);  // cold
        const Evaluated again = evaluate(*m.method, d.s);  // warm from that answer, when on
        for (const Evaluated* e : {&first, &again}) {
          const double t = checked_peak(p, d.s, *e, what);
          EXPECT_LT(rel(t, d.t), 1e-12) << what << ": " << t << " vs " << d.t;
          EXPECT_LT((e->qdd - d.qdd).norm(), 1e-9 * (1 + d.qdd.norm())) << what;
          worst_t = std::max(worst_t, rel(t, d.t));
          worst_qdd = std::max(worst_qdd, (e->qdd - d.qdd).norm() / (1 + d.qdd.norm()));
        }
        degenerate_pivots += counter(*m.method, "degenerate_pivots");
        if (std::string(warm) != "false") {
          EXPECT_EQ(counter(*m.method, "warm_starts"), 1) << what;
        }
      }
      if (p.robot.dof() <= 4) {
        EXPECT_LT(rel(vertex_enumeration_reference(p, d.s), d.t), 1e-9) << what;
      }
    }
    EXPECT_GT(degenerate_pivots, 0) << name << ": the construction should force degenerate pivots";
    std::cout << name << ": every joint at the peak: worst |t - t*| " << format_number(worst_t)
              << ", |q_ddot - q_ddot*| " << format_number(worst_qdd) << ", " << degenerate_pivots
              << " degenerate pivots\n";
  }
}

TEST(LpInfLocal, UnloadedStateWhereEveryRowTies) {
  // h = 0 and b = 0: the optimum is q_ddot = 0, t = 0, with all 2n torque rows active (both
  // limits of every joint tie at zero).
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    RandomStates states(p, 23);
    StageData s = states.next();
    s.h.setZero();
    s.b.setZero();
    for (const char* warm : {"true", "false"}) {
      MadeMethod m = make("lp-inf-local", p, {{"warm_start", warm}});
      for (int k = 0; k < 2; ++k) {
        const Evaluated e = evaluate(*m.method, s);
        ASSERT_TRUE(e.result.ok()) << name << ": " << e.result.message;
        EXPECT_LT(e.qdd.norm(), 1e-12) << name;
        EXPECT_LT(peak(p.robot, e.tau), 1e-12) << name;
      }
    }
  }
}

TEST(LpInfLocal, TwoJointsTieAtTheColdStart) {
  // h shifted so that, at the minimum-norm start, joints i and j have equal |tau'| = the peak.
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    const int n = p.robot.dof();
    RandomStates states(p, 29);
    for (int trial = 0; trial < 10; ++trial) {
      StageData s = states.next();
      const MatrixXd Jd = s.J;
      const VectorXd q0 = Jd.completeOrthogonalDecomposition().pseudoInverse() * s.b;
      const VectorXd tau0 = s.M * q0 + s.h;
      VectorXd tn(n);
      for (int i = 0; i < n; ++i)
        tn[i] = tau0[i] >= 0 ? tau0[i] / p.robot.planar()->tau_max[i] : tau0[i] / -p.robot.planar()->tau_min[i];
      Eigen::Index top = 0;
      tn.cwiseAbs().maxCoeff(&top);
      const int other = static_cast<int>((top + 1 + trial % (n - 1)) % n);
      // Put joint `other` at -|tau'_top| (the opposite side: both of its rows are candidates).
      const double target = -std::abs(tn[top]) * std::abs(p.robot.planar()->tau_min[other]);
      s.h[other] += target - tau0[other];
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      MadeMethod m = make("lp-inf-local", p);
      const double t = checked_peak(p, s, evaluate(*m.method, s), what);
      if (n <= 4) {
        const double ref = vertex_enumeration_reference(p, s);
        EXPECT_LT(rel(t, ref), 1e-9) << what << ": lp " << t << ", vertices " << ref;
      }
      MadeMethod ipopt = make_tight_ipopt(p);
      const Evaluated ei = evaluate(*ipopt.method, s);
      ASSERT_TRUE(ei.result.ok()) << ei.result.message;
      EXPECT_LT(rel(t, peak(p.robot, ei.tau)), 1e-9) << what;
    }
  }
}

TEST(LpInfLocal, SingularJacobianIsAStatus) {
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    const int n = p.robot.dof();
    RobotWorkspace ws(p.robot);
    StageData s(p);
    evaluate_stage(p, 0.3, 0, VectorXd::Zero(n), VectorXd::Constant(n, 0.2), ws, s);  // the straight arm
    MadeMethod m = make("lp-inf-local", p);
    Evaluated e;
    EXPECT_NO_THROW(e = evaluate(*m.method, s));
    EXPECT_EQ(e.result.status, Status::singular) << name << ": " << e.result.message;
    EXPECT_NE(e.result.message.find("singular"), std::string::npos) << e.result.message;
  }
}

TEST(LpInfLocal, MinRcondIsTheThresholdOnSigmaMinOverSigmaMax) {
  // Nearly straight: sigma_min / sigma_max of J between 1e-3 and 1e-1.
  const Problem p = load_catalogue_problem("paper-3r");
  RobotWorkspace ws(p.robot);
  StageData s(p);
  evaluate_stage(p, 0.3, 0, Eigen::Vector3d(0.3, 0.05, 0.05), Eigen::Vector3d(0.1, 0.1, 0.1), ws, s);
  const double r = sigma_ratio(s.J);
  ASSERT_GT(r, 1e-3);
  ASSERT_LT(r, 1e-1);
  MadeMethod below = make("lp-inf-local", p, {{"min_rcond", format_number(r * 0.9)}});
  MadeMethod above = make("lp-inf-local", p, {{"min_rcond", format_number(r * 1.1)}});
  const Evaluated ok = evaluate(*below.method, s), bad = evaluate(*above.method, s);
  EXPECT_TRUE(ok.result.ok()) << ok.result.message;
  EXPECT_EQ(bad.result.status, Status::singular) << bad.result.message;
  // The same threshold as ipopt-inf-local's.
  MadeMethod ipopt = make("ipopt-inf-local", p, {{"min_rcond", format_number(r * 1.1)}});
  EXPECT_EQ(evaluate(*ipopt.method, s).result.status, Status::singular);
}

TEST(LpInfLocal, IterationCapIsNotConverged) {
  const Problem p = load_catalogue_problem("chain-8-gravity");
  RandomStates states(p, 3);
  const StageData& s = states.next();
  // The feasible cold start needs n - 2 = 6 pivots at least (the dual vertex is usually optimal).
  MadeMethod m = make("lp-inf-local", p, {{"max_iterations", "1"}, {"dual_vertex_start", "false"}});
  Evaluated e;
  EXPECT_NO_THROW(e = evaluate(*m.method, s));
  EXPECT_EQ(e.result.status, Status::not_converged) << e.result.message;
  EXPECT_NE(e.result.message.find("max_iterations"), std::string::npos) << e.result.message;
  MadeMethod ok = make("lp-inf-local", p);
  EXPECT_TRUE(evaluate(*ok.method, s).result.ok());
}

TEST(LpInfLocal, OptionsAreValidated) {
  for (const OptionText& bad : std::vector<OptionText>{{{"tol", "0"}},
                                                       {{"tol", "-1"}},
                                                       {{"max_iterations", "0"}},
                                                       {{"min_rcond", "1"}},
                                                       {{"warm_start", "maybe"}},
                                                       {{"dual_simplex", "maybe"}},
                                                       {{"dual_vertex_start", "maybe"}},
                                                       {{"refactor_every", "0"}},
                                                       {{"refactor_every", "65"}},
                                                       {{"no_such", "1"}}})
    EXPECT_THROW(method_registry().make("lp-inf-local", bad), OptionError) << bad.begin()->first;
  const MadeMethod m = method_registry().make("lp-inf-local", {});
  EXPECT_EQ(m.options["tol"].get<double>(), 1e-10);
  EXPECT_EQ(m.options["max_iterations"].get<int>(), 100);
  EXPECT_EQ(m.options["warm_start"].get<bool>(), true);
  EXPECT_EQ(m.options["min_rcond"].get<double>(), 1e-3);
  EXPECT_EQ(m.options["dual_simplex"].get<bool>(), true);
  EXPECT_EQ(m.options["dual_vertex_start"].get<bool>(), true);
  EXPECT_EQ(m.options["refactor_every"].get<int>(), 32);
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

TEST(LpInfLocal, EvaluateDoesNotAllocate) {
#if !RRB_COUNT_MALLOC
  GTEST_SKIP() << "allocation counting needs glibc without a sanitizer";
#else
  std::vector<std::pair<std::string, Problem>> problems;
  for (const char* name : kProblems) problems.emplace_back(name, load_catalogue_problem(name));
  for (int n : {32, 64}) problems.emplace_back("chain-" + std::to_string(n), generate_chain(n));  // blocked LLT, LU
  for (const auto& [name, p] : problems) {
    const int n = p.robot.dof();
    for (const char* warm : {"true", "false"}) {
      MadeMethod m = make("lp-inf-local", p, {{"warm_start", warm}, {"max_iterations", "1000"}});
      // States along a short path-like sequence and unrelated ones (cold fallbacks), made first.
      std::vector<StageData> seq;
      RandomStates states(p, 31);
      RobotWorkspace ws(p.robot);
      StageData s(p);
      VectorXd q = states.next().q, qd = VectorXd::Constant(n, 0.1);
      for (int k = 0; k < 20; ++k) {
        q += VectorXd::Constant(n, 1e-3);
        evaluate_stage(p, 0.3, 0, q, qd, ws, s);
        seq.push_back(s);
      }
      for (int k = 0; k < 10; ++k) seq.push_back(states.next());
      VectorXd qdd(n), tau(n);
      ASSERT_TRUE(m.method->evaluate(seq[0], qdd, tau).ok());  // warm
      const long before = g_allocations.load();
      int ok = 0;
      for (const StageData& st : seq) ok += m.method->evaluate(st, qdd, tau).ok() ? 1 : 0;
      const long allocations = g_allocations.load() - before;
      EXPECT_EQ(ok, static_cast<int>(seq.size())) << name;
      EXPECT_EQ(allocations, 0) << name << " warm_start=" << warm;
    }
  }
#endif
}

}  // namespace
}  // namespace rrb
