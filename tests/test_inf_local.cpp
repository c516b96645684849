// The local infinity-norm methods (ipopt-inf-local, nlopt-inf-local) against each other and against
// computations that share no code with them: a scan of the one-dimensional null space for n = 3,
// the LP solved by enumerating its vertices for n = 4 and 8; the lower-bound property against every
// other exact method in the registry; failures as statuses; and the NLopt adapter on its own.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "problems/io/problem_file.hpp"
#include "local_method_tests.hpp"
#include "random_states.hpp"
#include "solvers/backends/nlopt_adapter.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb {
namespace {

using rrb::testing::evaluate;
using rrb::testing::Evaluated;
using rrb::testing::make;
using rrb::testing::peak;
using rrb::testing::RandomStates;
using rrb::testing::sigma_ratio;

using Eigen::Vector3d;

const char* const kInf[] = {"ipopt-inf-local", "nlopt-inf-local"};

// Reference for n = 3: q_ddot = J^+ b + s z with z the unit null vector (cross product of J's rows);
// the peak |tau'| is convex and piecewise linear in s. A dense scan brackets the minimum, a golden
// section search inside the bracket refines it.
double null_space_reference(const Problem& p, const StageData& s) {
  const MatrixXd Jd = s.J;
  const VectorXd qp = Jd.completeOrthogonalDecomposition().pseudoInverse() * s.b;
  const Vector3d z = Vector3d(s.J.row(0).transpose()).cross(Vector3d(s.J.row(1).transpose())).normalized();
  EXPECT_LT((s.J * z).norm(), 1e-12 * s.J.norm());
  const VectorXd a = s.M * qp + s.h, c = s.M * z;  // tau(s) = a + s c
  const auto f = [&](double sk) { return peak(p.robot, a + sk * c); };
  // Any s at least as good as s = 0 has |a_i + s c_i| <= f(0) |limit_i| for every i.
  const double f0 = f(0.0);
  double S = INFINITY;
  for (int i = 0; i < 3; ++i)
    if (std::abs(c[i]) > 0)
      S = std::min(
          S, (f0 * std::max(p.robot.planar()->tau_max[i], std::abs(p.robot.planar()->tau_min[i])) + std::abs(a[i])) /
                 std::abs(c[i]));
  EXPECT_TRUE(std::isfinite(S));
  const int points = 20001;
  const double h = 2 * S / (points - 1);
  int best = 0;
  double best_f = INFINITY;
  for (int k = 0; k < points; ++k) {
    const double fk = f(-S + h * k);
    if (fk < best_f) {
      best_f = fk;
      best = k;
    }
  }
  double lo = -S + h * std::max(best - 1, 0), hi = -S + h * std::min(best + 1, points - 1);
  const double g = (std::sqrt(5.0) - 1) / 2;
  double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo), f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 200 && hi - lo > 1e-15 * (1 + std::abs(lo)); ++it) {
    if (f1 <= f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - g * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + g * (hi - lo);
      f2 = f(x2);
    }
  }
  return std::min({best_f, f1, f2});
}

// Reference for any n: the LP min t s.t. J x = b, tau'_i(x) <= t and -tau'_i(x) <= t (rows built
// here in normalised form) by enumeration of its vertices. With n + 1 unknowns and 2 equalities a
// vertex has n - 1 active inequalities among the 2n; the feasible set has no line (t >= |tau'_i| and
// M is invertible), so the bounded optimum is at a vertex.
double vertex_enumeration_reference(const Problem& p, const StageData& s, int* vertices = nullptr) {
  const int n = p.robot.dof();
  MatrixXd G(2 * n, n + 1);  // G x <= g
  VectorXd g(2 * n);
  for (int i = 0; i < n; ++i) {
    const double up = p.robot.planar()->tau_max[i], down = std::abs(p.robot.planar()->tau_min[i]);
    G.row(i) << s.M.row(i) / up, -1.0;  // (M_i x + h_i) / tau_max_i <= t
    g[i] = -s.h[i] / up;
    G.row(n + i) << -s.M.row(i) / down, -1.0;  // -(M_i x + h_i) / |tau_min_i| <= t
    g[n + i] = s.h[i] / down;
  }
  double best = INFINITY;
  int feasible = 0;
  std::vector<int> pick(2 * n, 0);
  std::fill(pick.begin(), pick.begin() + (n - 1), 1);  // the first subset in lexicographic order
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
    if ((G * x - g).maxCoeff() > 1e-10) continue;  // normalised torque units
    ++feasible;
    best = std::min(best, x[n]);
  } while (std::prev_permutation(pick.begin(), pick.end()));
  if (vertices) *vertices = feasible;
  return best;
}

// One row of the agreement study: both methods' peaks at a state.
struct Pair {
  Evaluated ipopt, nlopt;
  double t_ipopt = 0, t_nlopt = 0;
};

Pair solve_both(const Problem& p, LocalMethod& ipopt, LocalMethod& nlopt, const StageData& s, const std::string& what) {
  Pair r{evaluate(ipopt, s), evaluate(nlopt, s)};
  EXPECT_TRUE(r.ipopt.result.ok()) << what << " ipopt-inf-local: " << r.ipopt.result.message;
  EXPECT_TRUE(r.nlopt.result.ok()) << what << " nlopt-inf-local: " << r.nlopt.result.message;
  for (const Evaluated* e : {&r.ipopt, &r.nlopt}) {
    EXPECT_LT((s.J * e->qdd - s.b).norm(), 1e-8) << what;
    EXPECT_LT((e->tau - (s.M * e->qdd + s.h)).norm(), 1e-10 * (1 + e->tau.norm())) << what;
  }
  r.t_ipopt = peak(p.robot, r.ipopt.tau);
  r.t_nlopt = peak(p.robot, r.nlopt.tau);
  return r;
}

const char* const kProblems[] = {"paper-3r", "chain-4-gravity", "chain-8-gravity"};
constexpr int kStates = 20;

TEST(InfLocal, IpoptAndNloptAgreeOnTheOptimalPeak) {
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    MadeMethod ipopt = make("ipopt-inf-local", p), nlopt = make("nlopt-inf-local", p);
    RandomStates states(p, 21);
    double worst = 0;
    for (int trial = 0; trial < kStates; ++trial) {
      const StageData& s = states.next();
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      const Pair r = solve_both(p, *ipopt.method, *nlopt.method, s, what);
      EXPECT_LT(std::abs(r.t_ipopt - r.t_nlopt), 1e-6) << what << ": ipopt " << r.t_ipopt << ", nlopt " << r.t_nlopt;
      worst = std::max(worst, std::abs(r.t_ipopt - r.t_nlopt));
    }
    std::cout << name << ": worst |t_ipopt - t_nlopt| = " << format_number(worst) << " over " << kStates << " states\n";
    RecordProperty(std::string(name) + "_worst_ipopt_nlopt", format_number(worst));
  }
}

TEST(InfLocal, BothMatchAnIndependentReference) {
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    const int n = p.robot.dof();
    MadeMethod ipopt = make("ipopt-inf-local", p), nlopt = make("nlopt-inf-local", p);
    RandomStates states(p, 21);
    double worst_ipopt = 0, worst_nlopt = 0, worst_cross = 0;
    for (int trial = 0; trial < kStates; ++trial) {
      const StageData& s = states.next();
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      const Pair r = solve_both(p, *ipopt.method, *nlopt.method, s, what);
      int vertices = 0;
      const double ref = n == 3 ? null_space_reference(p, s) : vertex_enumeration_reference(p, s, &vertices);
      if (n != 3) {
        ASSERT_GT(vertices, 0) << what;
      } else {
        // The two references agree where both apply: a check on the test itself.
        const double enumerated = vertex_enumeration_reference(p, s);
        EXPECT_LT(std::abs(enumerated - ref), 1e-9) << what << ": scan " << ref << ", vertices " << enumerated;
        worst_cross = std::max(worst_cross, std::abs(enumerated - ref));
      }
      EXPECT_LT(std::abs(r.t_ipopt - ref), 1e-6) << what << ": ipopt " << r.t_ipopt << ", reference " << ref;
      EXPECT_LT(std::abs(r.t_nlopt - ref), 1e-6) << what << ": nlopt " << r.t_nlopt << ", reference " << ref;
      worst_ipopt = std::max(worst_ipopt, std::abs(r.t_ipopt - ref));
      worst_nlopt = std::max(worst_nlopt, std::abs(r.t_nlopt - ref));
    }
    std::cout << name << " (" << (n == 3 ? "null-space scan" : "vertex enumeration")
              << "): worst |t - reference| ipopt " << format_number(worst_ipopt) << ", nlopt "
              << format_number(worst_nlopt);
    if (n == 3) std::cout << "; scan vs vertex enumeration " << format_number(worst_cross);
    std::cout << "\n";
  }
}

TEST(InfLocal, NoOtherExactMethodHasALowerPeak) {
  std::vector<std::string> others;
  for (const MethodInfo& m : method_registry().list())
    if (m.kind == MethodKind::local && m.exact_tracking && m.name != kInf[0] && m.name != kInf[1])
      others.push_back(m.name);
  ASSERT_NE(std::find(others.begin(), others.end(), "hs-pinv"), others.end());
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    MadeMethod ipopt = make("ipopt-inf-local", p), nlopt = make("nlopt-inf-local", p);
    RandomStates states(p, 21);
    int comparisons = 0;
    std::map<std::string, int> skipped;  // by method: not ok at the state, or not tracking
    double least_margin = INFINITY;
    for (int trial = 0; trial < kStates; ++trial) {
      const StageData& s = states.next();
      const std::string what = std::string(name) + " trial " + std::to_string(trial);
      const Pair r = solve_both(p, *ipopt.method, *nlopt.method, s, what);
      for (const std::string& other : others) {
        MadeMethod m = make(other, p);  // fresh per state: a stateful method plans at its first step
        EventLog events;
        if (!m.method->begin_step(s, events).ok()) {
          ++skipped[other + " (begin_step: not ok)"];
          continue;
        }
        const Evaluated e = evaluate(*m.method, s);
        if (!e.result.ok()) {
          ++skipped[other + " (" + std::string(to_string(e.result.status)) + ")"];
          continue;
        }
        // The bound holds for torques that track exactly: a method that claims to but does not is
        // another test's failure, not this one's.
        if ((s.J * e.qdd - s.b).norm() > 1e-8 * (1 + s.b.norm())) {
          ++skipped[other + " (off the task)"];
          continue;
        }
        const double pk = peak(p.robot, e.tau);
        EXPECT_LE(r.t_ipopt, pk + 1e-9) << what << " " << other;
        EXPECT_LE(r.t_nlopt, pk + 1e-9) << what << " " << other;
        least_margin = std::min(least_margin, pk - std::max(r.t_ipopt, r.t_nlopt));
        ++comparisons;
      }
    }
    EXPECT_GE(comparisons, kStates) << name;
    std::cout << name << ": " << comparisons << " comparisons with " << others.size()
              << " methods, least peak_other - t = " << format_number(least_margin) << "; skipped:";
    for (const auto& [why, count] : skipped) std::cout << " " << why << " x" << count;
    std::cout << "\n";
  }
}

TEST(InfLocal, NloptFailuresAreStatuses) {
  const Problem p = load_catalogue_problem("chain-4-gravity");
  RandomStates states(p, 3);
  const StageData& s = states.next();
  MadeMethod m = make("nlopt-inf-local", p, {{"maxeval", "1"}});
  Evaluated e;
  EXPECT_NO_THROW(e = evaluate(*m.method, s));
  EXPECT_FALSE(e.result.ok());
  EXPECT_EQ(e.result.status, Status::not_converged) << e.result.message;
  EXPECT_NE(e.result.message.find("MAXEVAL_REACHED"), std::string::npos) << e.result.message;
  EXPECT_TRUE(e.qdd.allFinite() && e.tau.allFinite());
  // The same method with its default budget solves the same stage.
  MadeMethod ok = make("nlopt-inf-local", p);
  EXPECT_TRUE(evaluate(*ok.method, s).result.ok());
}

TEST(InfLocal, StraightArmIsSingularForBoth) {
  for (const char* name : kProblems) {
    const Problem p = load_catalogue_problem(name);
    const int n = p.robot.dof();
    RobotWorkspace ws(p.robot);
    StageData s(p);
    evaluate_stage(p, 0.3, 0, VectorXd::Zero(n), VectorXd::Constant(n, 0.2), ws, s);
    for (const char* method : kInf) {
      MadeMethod m = make(method, p);
      Evaluated e;
      EXPECT_NO_THROW(e = evaluate(*m.method, s));
      EXPECT_EQ(e.result.status, Status::singular) << name << " " << method << ": " << e.result.message;
      EXPECT_FALSE(e.result.message.empty());
    }
  }
}

TEST(InfLocal, NloptWarmStartsAlongARolloutLikeSequence) {
  // Neighbouring stages (a small change of state): the warm start is taken and the answer is
  // still the cold solve's.
  const Problem p = load_catalogue_problem("chain-8-gravity");
  const int n = p.robot.dof();
  MadeMethod warm = make("nlopt-inf-local", p), cold = make("nlopt-inf-local", p, {{"warm_start", "false"}});
  RobotWorkspace ws(p.robot);
  StageData s(p);
  VectorXd q = p.q0, qd = VectorXd::Constant(n, 0.1);
  for (int k = 0; k < 20; ++k) {
    q += VectorXd::Constant(n, 1e-3);
    evaluate_stage(p, 0.01 * k, 0, q, qd, ws, s);
    const Evaluated a = evaluate(*warm.method, s), b = evaluate(*cold.method, s);
    ASSERT_TRUE(a.result.ok()) << a.result.message;
    ASSERT_TRUE(b.result.ok()) << b.result.message;
    EXPECT_LT(std::abs(peak(p.robot, a.tau) - peak(p.robot, b.tau)), 1e-8) << k;
  }
  EXPECT_GT(warm.method->counters()["warm_starts"].get<long>(), 10);
  EXPECT_EQ(cold.method->counters()["warm_starts"].get<long>(), 0);
}

// The adapter on its own: a derivative-free bound-constrained global search, and failures.

TEST(NloptAdapter, DirectFindsTheGlobalMinimumOfABoxedMultimodalFunction) {
  // f = (x0^2 - 1)^2 + (x1 - 0.5)^2 + 0.3 x0: two valleys near x0 = +-1, the lower at x0 ~ -1.04.
  NloptProblem prob;
  prob.n = 2;
  prob.x_lo = Eigen::Vector2d(-2, -2);
  prob.x_hi = Eigen::Vector2d(2, 2);
  prob.x0 = Eigen::Vector2d(1, 0);  // in the wrong valley
  prob.f = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> grad) {
    EXPECT_EQ(grad.size(), 0);  // a derivative-free algorithm never asks
    return std::pow(x[0] * x[0] - 1, 2) + std::pow(x[1] - 0.5, 2) + 0.3 * x[0];
  };
  for (const char* algorithm : {"GN_DIRECT_L", "GN_CRS2_LM"}) {
    NloptSettings st;
    st.algorithm = algorithm;
    st.maxeval = 4000;
    st.xtol_rel = 0;
    st.ftol_rel = 0;
    st.seed = 1;
    st.budget_is_success = true;
    NloptSolver solver(st);
    const NloptOutcome out = solver.solve(prob);
    ASSERT_EQ(out.status, Status::ok) << out.message;
    EXPECT_NE(out.message.find(algorithm), std::string::npos) << out.message;
    EXPECT_LT(out.x[0], -0.9) << algorithm;
    EXPECT_NEAR(out.x[1], 0.5, 1e-2) << algorithm;
    EXPECT_LE(out.evaluations, 4000 + 100);
    // Without budget_is_success the same run is a not_converged status naming the result.
    st.budget_is_success = false;
    NloptSolver strict(st);
    const NloptOutcome o2 = strict.solve(prob);
    EXPECT_EQ(o2.status, Status::not_converged) << o2.message;
    EXPECT_NE(o2.message.find("MAXEVAL_REACHED"), std::string::npos) << o2.message;
  }
}

// A stop flag set from outside (as by a signal handler) forces NLopt to stop at the next evaluation,
// where the same search otherwise runs to its budget.
TEST(NloptAdapter, StopFlagForcesAStopAtTheNextEvaluation) {
  std::atomic<bool> stop{false};
  int evaluations = 0, stop_at = -1;
  NloptProblem prob;
  prob.n = 2;
  prob.x_lo = Eigen::Vector2d(-2, -2);
  prob.x_hi = Eigen::Vector2d(2, 2);
  prob.x0 = Eigen::Vector2d(1, 0);
  prob.f = [&](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd>) {
    if (++evaluations == stop_at) stop = true;
    return std::pow(x[0] * x[0] - 1, 2) + std::pow(x[1] - 0.5, 2) + 0.3 * x[0];
  };
  NloptSettings st;
  st.algorithm = "GN_DIRECT_L";
  st.maxeval = 500;
  st.xtol_rel = 0;
  st.ftol_rel = 0;
  st.stop = &stop;
  const NloptOutcome free = NloptSolver(st).solve(prob);
  EXPECT_EQ(free.result, "MAXEVAL_REACHED") << free.message;
  EXPECT_FALSE(free.interrupted);
  ASSERT_GT(free.evaluations, 50);
  evaluations = 0;
  stop_at = 50;
  const NloptOutcome out = NloptSolver(st).solve(prob);
  EXPECT_TRUE(out.interrupted);
  EXPECT_EQ(out.status, Status::solver_error);
  EXPECT_EQ(out.result, "FORCED_STOP") << out.message;
  EXPECT_NE(out.message.find("interrupted"), std::string::npos) << out.message;
  EXPECT_EQ(out.evaluations, stop_at);  // the evaluation after the flag was refused
}

TEST(NloptAdapter, SlsqpSolvesASmallConstrainedProblemAndReusesItself) {
  // min x0^2 + x1^2 + x2^2 s.t. x0 + x1 + x2 = 1, x0 >= 0.5 (as 0.5 - x0 <= 0): x = (0.5, 0.25, 0.25).
  NloptProblem prob;
  prob.n = 3;
  prob.x0 = Eigen::Vector3d(1, 0, 0);
  prob.f = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> grad) {
    if (grad.size() > 0) grad = 2 * x;
    return x.squaredNorm();
  };
  prob.equality.tol = VectorXd::Constant(1, 1e-12);
  prob.equality.c = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> c, Eigen::Ref<RowMajorMatrixXd> jac) {
    c[0] = x.sum() - 1;
    if (jac.size() > 0) jac.setOnes();
  };
  prob.inequality.tol = VectorXd::Constant(1, 1e-12);
  prob.inequality.c = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> c,
                         Eigen::Ref<RowMajorMatrixXd> jac) {
    c[0] = 0.5 - x[0];
    if (jac.size() > 0) jac << -1, 0, 0;
  };
  NloptSettings st;
  st.xtol_rel = 1e-12;
  NloptSolver solver(st);
  for (int k = 0; k < 3; ++k) {
    const NloptOutcome out = solver.solve(prob);
    ASSERT_EQ(out.status, Status::ok) << out.message;
    EXPECT_LT((out.x - Eigen::Vector3d(0.5, 0.25, 0.25)).norm(), 1e-8) << out.message;
    EXPECT_LT(out.equality_violation, 1e-12);
    EXPECT_LT(out.inequality_violation, 1e-12);
    prob.x0 = Eigen::Vector3d(0, 1, 2);
  }
}

TEST(NloptAdapter, EveryFailureIsAStatusWithNloptsWords) {
  NloptProblem prob;
  prob.n = 2;
  prob.x0 = Eigen::Vector2d(1, 1);
  prob.f = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> grad) {
    if (grad.size() > 0) grad = 2 * x;
    return x.squaredNorm();
  };
  const auto run = [](const NloptSettings& st, const NloptProblem& pr) {
    NloptSolver solver(st);
    NloptOutcome out;
    EXPECT_NO_THROW(out = solver.solve(pr));
    return out;
  };
  {  // an unknown algorithm
    NloptSettings st;
    st.algorithm = "LD_NO_SUCH";
    const NloptOutcome out = run(st, prob);
    EXPECT_EQ(out.status, Status::solver_error);
    EXPECT_EQ(out.result, "INVALID_ARGS") << out.message;
  }
  {  // equality constraints on an algorithm that cannot take them
    NloptProblem pr = prob;
    pr.equality.tol = VectorXd::Constant(1, 1e-10);
    pr.equality.c = [](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> c, Eigen::Ref<RowMajorMatrixXd>) {
      c[0] = x[0] - 1;
    };
    NloptSettings st;
    st.algorithm = "LD_LBFGS";
    const NloptOutcome out = run(st, pr);
    EXPECT_EQ(out.status, Status::solver_error);
    EXPECT_EQ(out.result, "INVALID_ARGS") << out.message;
    EXPECT_NE(out.message.find("LD_LBFGS"), std::string::npos) << out.message;
  }
  {  // an objective that throws, and one that returns NaN
    NloptProblem pr = prob;
    pr.f = [](const Eigen::Ref<const VectorXd>&, Eigen::Ref<VectorXd>) -> double { throw std::runtime_error("boom"); };
    const NloptOutcome out = run(NloptSettings{}, pr);
    EXPECT_EQ(out.status, Status::solver_error);
    EXPECT_NE(out.message.find("boom"), std::string::npos) << out.message;
    pr.f = [](const Eigen::Ref<const VectorXd>&, Eigen::Ref<VectorXd>) { return std::nan(""); };
    const NloptOutcome nan = run(NloptSettings{}, pr);
    EXPECT_EQ(nan.status, Status::solver_error);
    EXPECT_EQ(nan.result, "FORCED_STOP") << nan.message;
    EXPECT_NE(nan.message.find("NaN"), std::string::npos) << nan.message;
    pr.f = [](const Eigen::Ref<const VectorXd>&, Eigen::Ref<VectorXd>) -> double { throw std::bad_alloc(); };
    const NloptOutcome oom = run(NloptSettings{}, pr);
    EXPECT_EQ(oom.status, Status::solver_error);
    EXPECT_EQ(oom.result, "OUT_OF_MEMORY") << oom.message;
  }
  {  // a global algorithm without finite bounds, and a malformed problem
    NloptSettings st;
    st.algorithm = "GN_DIRECT_L";
    const NloptOutcome out = run(st, prob);
    EXPECT_EQ(out.status, Status::solver_error);
    EXPECT_EQ(out.result, "INVALID_ARGS") << out.message;
    NloptProblem pr = prob;
    pr.x0 = VectorXd::Zero(3);
    const NloptOutcome bad = run(NloptSettings{}, pr);
    EXPECT_EQ(bad.status, Status::solver_error);
    EXPECT_NE(bad.message.find("x0"), std::string::npos) << bad.message;
  }
  {  // the evaluation budget
    NloptSettings st;
    st.maxeval = 1;
    const NloptOutcome out = run(st, prob);
    EXPECT_EQ(out.status, Status::not_converged) << out.message;
    EXPECT_EQ(out.result, "MAXEVAL_REACHED");
    EXPECT_TRUE(out.x.allFinite());
  }
}

}  // namespace
}  // namespace rrb
