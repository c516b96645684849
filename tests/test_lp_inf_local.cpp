// lp-inf-local (the local infinity-norm LP by a warm-started dense simplex) against references that
// share no code with it: ipopt-inf-local at a tight tolerance, and the LP solved by enumerating its
// vertices; the optimum certified by LP duality up to long chains and on the arms; degenerate
// vertices and ties; failures as statuses; options; no heap allocation in evaluate(). Its warm start
// and its simplex's internals are in test_lp_warm_start.cpp, its cold start in test_lp_cold_start.cpp.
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
#include "lp_tests.hpp"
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

// ipopt-inf-local made tight enough for a 1e-9 comparison: tol 1e-12 (it keeps the LP's bounds
// exact, bound_relax_factor = 0, without which Ipopt's peak sits up to ~1.5e-8 above the optimum at
// any tol).
MadeMethod make_tight_ipopt(const Problem& p) { return make("ipopt-inf-local", p, {{"tol", "1e-12"}}); }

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
