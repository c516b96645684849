// ipopt-inf-global, the whole-path infinity-norm transcription: its derivatives against central
// finite differences, its difference formulas on polynomials, its optimum on paper-3r against every
// local exact method, its convergence in N, and three cases with answers known in closed form.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <atomic>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <random>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bench/record/results_io.hpp"
#include "bench/run/rollout.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"
#include "solvers/backends/ipopt_adapter.hpp"
#include "solvers/kernels/transcription.hpp"
#include "solvers/method.hpp"
#include "inf_global_runs.hpp"
#include "transcription_checks.hpp"

namespace rrb {
namespace {

using Eigen::Vector3d;

using testing::events_of;
using testing::paper_default;
using testing::peak_of;
using testing::run;
using testing::check_derivatives;
using testing::FdCheck;
using testing::hs_pinv_positions;

// Asymmetric limits tau_min_i = -f_i tau_max_i, f from 0.3 to 1.2: the sign-dependent rows matter.
Problem with_asymmetric_limits(Problem p) {
  const int n = p.robot.dof();
  for (int i = 0; i < n; ++i) p.robot.planar()->tau_min[i] = -(0.3 + 0.9 * i / (n - 1)) * p.robot.planar()->tau_max[i];
  return p;
}

TEST(InfGlobalTranscription, ConstraintJacobianAndGradientMatchCentralDifferences) {
  // paper-3r has a breakpoint (continuity rows, two one-sided torque points); chain-4-gravity has
  // gravity and, here, asymmetric limits. N = 12 keeps the dense difference Jacobian small.
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  double worst = 0.0;
  for (const std::string name : {"paper-3r", "chain-4-gravity"}) {
    const Problem p =
        name == "paper-3r" ? load_catalogue_problem(name) : with_asymmetric_limits(load_catalogue_problem(name));
    for (PathObjective obj : {PathObjective::peak, PathObjective::sum_squares}) {
      const Transcription tr(p, 12, obj);
      // A random point near the initial guess: every variable (q, lambda, s or u) moved by ~1e-3.
      VectorXd x = tr.pack(hs_pinv_positions(p, tr));
      for (Eigen::Index j = 0; j < x.size(); ++j) x[j] += 1e-3 * noise(rng);
      const FdCheck c = check_derivatives(tr, x);
      const std::string what = name + (obj == PathObjective::peak ? " peak" : " sum-squares");
      EXPECT_LT(c.max_rel_error, 1e-6) << what;
      EXPECT_LT(c.max_outside, 1e-6) << what << ": a non-zero outside the declared structure";
      EXPECT_LT(c.max_grad_error, 1e-6) << what;
      worst = std::max({worst, c.max_rel_error, c.max_grad_error});
      std::cout << what << ": " << tr.num_variables() << " variables, " << tr.num_constraints()
                << " constraints, max relative error " << c.max_rel_error << ", gradient " << c.max_grad_error << "\n";
    }
  }
  RecordProperty("fd_max_relative_error", std::to_string(worst));
}

TEST(InfGlobalTranscription, ExactHessianMatchesCentralDifferencesOfTheLagrangianGradient) {
  // The Hessian of obj_factor f + lambda^T g against central differences of its gradient
  // obj_factor grad f + J^T lambda (the Jacobian itself is checked above), at random multipliers.
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  double worst = 0.0;
  for (const std::string name : {"paper-3r", "chain-4-gravity"}) {
    const Problem p =
        name == "paper-3r" ? load_catalogue_problem(name) : with_asymmetric_limits(load_catalogue_problem(name));
    for (PathObjective obj : {PathObjective::peak, PathObjective::sum_squares}) {
      const std::string what = name + (obj == PathObjective::peak ? " peak" : " sum-squares");
      const Transcription tr(p, 12, obj, true);
      const NlpProblem nlp = tr.nlp();
      ASSERT_FALSE(nlp.hessian_structure.empty()) << what;
      ASSERT_TRUE(nlp.hessian) << what;
      EXPECT_TRUE(Transcription(p, 12, obj).nlp().hessian_structure.empty()) << what << ": L-BFGS by default";
      VectorXd x = tr.pack(hs_pinv_positions(p, tr));
      for (Eigen::Index j = 0; j < x.size(); ++j) x[j] += 1e-3 * noise(rng);
      VectorXd lambda(nlp.m);
      for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda[i] = noise(rng);
      const testing::HessianCheck h = testing::check_hessian(tr, x, lambda, 0.7);
      const double rel = h.max_rel_error;
      EXPECT_GT(h.entries, 0u) << what;
      EXPECT_LT(h.max_outside, 1e-6) << what << ": a non-zero outside the declared structure";
      EXPECT_LT(rel, 1e-5) << what;
      worst = std::max(worst, rel);
      std::cout << what << ": exact Hessian, " << h.entries << " entries, max relative error " << rel << "\n";
    }
  }
  RecordProperty("hessian_fd_max_relative_error", std::to_string(worst));
}

// intervals = 0 (the methods' default): N from the duration, max(100, ceil(T / 20 ms)), spread over
// the path's pieces (each rounded to whole intervals), on every catalogue problem.
TEST(InfGlobalTranscription, IntervalsFromTheDurationAreAtMost20msAndAtLeast100) {
  EXPECT_EQ(intervals_for(0.9), 100);
  EXPECT_EQ(intervals_for(2.0), 100);
  EXPECT_EQ(intervals_for(3.0), 150);
  EXPECT_EQ(intervals_for(10.0), 500);
  for (const std::string& name : catalogue_names()) {
    const Problem p = load_catalogue_problem(name);
    const Transcription tr(p, 0, PathObjective::peak);
    const std::vector<double>& t = tr.times();
    double longest = 0.0;
    for (std::size_t k = 1; k < t.size(); ++k) longest = std::max(longest, t[k] - t[k - 1]);
    const int want = std::max(100, static_cast<int>(std::ceil(p.duration / 0.02 - 1e-9)));
    // Each of the path's pieces rounds its share to whole intervals: at most half an interval each.
    const int pieces = static_cast<int>(p.path->breaks().size()) + 1;
    EXPECT_LE(std::abs(tr.intervals() - want), pieces) << name;
    EXPECT_LE(longest, 0.02 * (1.0 + 0.5 * pieces / want) + 1e-12) << name << ": " << tr.intervals() << " intervals";
    std::cout << name << ": T = " << p.duration << " s, " << tr.intervals() << " intervals, longest " << longest
              << " s\n";
  }
}

TEST(InfGlobalTranscription, GridHoldsTheBreakpointAndFormulasAreExactOnPolynomials) {
  Problem p = load_catalogue_problem("paper-3r");
  const Transcription tr(p, 20, PathObjective::peak);
  const auto& t = tr.times();
  ASSERT_EQ(t.size(), 21u);
  EXPECT_EQ(t.front(), 0.0);
  EXPECT_EQ(t.back(), p.duration);
  EXPECT_EQ(t[10], p.path->breaks()[1]);  // T = duration / 2 is node 10
  EXPECT_EQ(tr.breakpoints(), 1);
  EXPECT_EQ(tr.torque_points(), 22);  // one per node, two at the breakpoint

  // Every formula is exact for quadratics in velocity and for cubics in acceleration (the scheme's
  // second order). q_i(t) = a_i + b_i t + c_i t^2 + d_i t^3, with q0 and qd0 set to match.
  const Vector3d a(0.3, -1.0, 2.0), b(0.7, -0.2, 0.4), c(-1.1, 0.5, 0.9), d(0.6, -0.8, 0.3);
  for (bool cubic : {false, true}) {
    const Vector3d dd = cubic ? d : Vector3d::Zero();
    p.q0 = a;
    p.qd0 = b;
    const Transcription tp(p, 20, PathObjective::peak);
    MatrixXd q(3, 21);
    for (int k = 0; k <= 20; ++k) {
      const double s = tp.times()[static_cast<std::size_t>(k)];
      q.col(k) = a + b * s + c * s * s + dd * s * s * s;
    }
    const Trajectory traj = tp.trajectory(tp.pack(q));
    for (int k = 0; k <= 20; ++k) {
      const double s = traj.t[static_cast<std::size_t>(k)];
      const Vector3d qd = b + 2 * c * s + 3 * dd * s * s, qdd = 2 * c + 6 * dd * s;
      EXPECT_LT((traj.qdd.col(k) - qdd).norm(), 1e-8) << "node " << k << (cubic ? " cubic" : " quadratic");
      if (!cubic) {
        EXPECT_LT((traj.qd.col(k) - qd).norm(), 1e-10) << "node " << k;
      }
    }
  }
}

// Tolerance for comparing the transcription's peak with rollouts, and for N against 2N. Measured on
// paper-3r (peak at N = 25, 50, 100, 200, 400, 894: 0.47380, 0.47555, 0.47666, 0.47716, 0.47730,
// 0.47734): the peak rises towards its limit as the grid refines (torques are constrained at the
// nodes only, and the difference formulas err by O(h^2)); N -> 2N changed it by 1.1e-3 at N = 50,
// 5.0e-4 at N = 100, 1.4e-4 at N = 200. The limit lies about 7e-4 above the N = 100 value. Local
// rollouts are sampled at 1 ms and never at the left-hand side of the breakpoint, which under-reads
// their peak by O(1 ms). 2e-3 (0.4 % of the peak) covers both with room.
constexpr double kDiscretisationTolerance = 2e-3;

TEST(InfGlobalPaper, PeakIsNotAboveAnyLocalExactMethod) {
  const Problem p = load_catalogue_problem("paper-3r");
  const nlohmann::json& g = paper_default();
  ASSERT_EQ(g.at("status"), "ok") << g.at("message");
  const double global = peak_of(g);
  // Exact tracking at the nodes: the runner measures f(q) against X_des.
  EXPECT_LT(g.at("summary").at("path_error_max").get<double>(), 1e-8);
  EXPECT_EQ(g.at("summary").at("nodes").get<int>(), 101);
  for (const char* k : {"ipopt_iterations", "constraint_violation", "objective", "nodes"})
    EXPECT_TRUE(g.at("counters").contains(k)) << k;
  // The objective s is the peak the runner measures (and bounds the breakpoint's left side too).
  EXPECT_NEAR(g.at("counters").at("objective").get<double>(), global, 1e-6);
  std::cout << "ipopt-inf-global (N = 100): peak " << global << ", " << g.at("counters").at("ipopt_iterations")
            << " iterations\n";
  RecordProperty("peak_global_N100", std::to_string(global));

  std::vector<std::string> locals = {"hs-pinv", "hs-inertia-pinv", "hs-min-torque", "hs-min-torque-range", "tma"};
  if (method_registry().contains("ipopt-inf-local")) locals.push_back("ipopt-inf-local");
  for (const std::string& m : locals) {
    const nlohmann::json r = run(p, m);
    if (r.at("status") != "ok") {
      std::cout << m << ": " << r.at("status") << ", not compared\n";
      continue;
    }
    const double local = peak_of(r);
    std::cout << m << ": peak " << local << " (global lower by " << local - global << ")\n";
    RecordProperty("peak_" + m, std::to_string(local));
    EXPECT_LE(global, local + kDiscretisationTolerance) << m;
  }
}

TEST(InfGlobalPaper, DoublingTheNodesChangesThePeakLittle) {
  const Problem p = load_catalogue_problem("paper-3r");
  const nlohmann::json& a = paper_default();
  const nlohmann::json b = run(p, "ipopt-inf-global", {{"nodes", "200"}});
  ASSERT_EQ(a.at("status"), "ok") << a.at("message");
  ASSERT_EQ(b.at("status"), "ok") << b.at("message");
  const double change = peak_of(b) - peak_of(a);
  std::cout << "peak N = 100: " << peak_of(a) << ", N = 200: " << peak_of(b) << ", change " << change << "\n";
  RecordProperty("peak_change_100_to_200", std::to_string(change));
  EXPECT_LT(std::abs(change), kDiscretisationTolerance);
  // The default run's mesh check is this comparison: its solve at 2N from the N answer reaches the
  // optimum the separate N = 200 run reaches from the init rollout.
  const nlohmann::json& check = a.at("counters").at("mesh_check");
  EXPECT_EQ(check.at("intervals"), 200);
  EXPECT_EQ(check.at("status"), "ok");
  EXPECT_NEAR(check.at("value").get<double>(), peak_of(a), 1e-12);
  EXPECT_NEAR(check.at("value_2N").get<double>(), peak_of(b), 1e-6);
  EXPECT_NEAR(check.at("change").get<double>(), std::abs(change), 1e-6);
  EXPECT_EQ(check.at("passed"), std::abs(change) <= 1e-3);
  ASSERT_EQ(events_of(a, "mesh_check").size(), 1u) << "the check is an event of the run too";
  EXPECT_EQ(events_of(a, "mesh_check")[0].at("data"), check);
}

TEST(InfGlobalPaper, ExactHessianReachesTheSameOptimum) {
  // hessian=exact changes the path Ipopt takes, not the programme: the same optimum as the default
  // (auto, which converges with L-BFGS here) to the solver's tolerance, as tightly tracked.
  const Problem p = load_catalogue_problem("paper-3r");
  const nlohmann::json& a = paper_default();
  const nlohmann::json b = run(p, "ipopt-inf-global", {{"hessian", "exact"}});
  ASSERT_EQ(a.at("status"), "ok") << a.at("message");
  ASSERT_EQ(b.at("status"), "ok") << b.at("message");
  EXPECT_EQ(a.at("counters").at("hessian"), "lbfgs");
  EXPECT_EQ(b.at("counters").at("hessian"), "exact");
  std::cout << "N = 100: default (L-BFGS) peak " << peak_of(a) << " in " << a.at("counters").at("ipopt_iterations")
            << " iterations, exact Hessian " << peak_of(b) << " in " << b.at("counters").at("ipopt_iterations") << "\n";
  EXPECT_NEAR(peak_of(b), peak_of(a), 1e-6);
  EXPECT_LT(b.at("summary").at("path_error_max").get<double>(), 1e-8);
}

TEST(InfGlobalPaper, InitialisationDoesNotChangeTheOptimum) {
  // From hs-pinv's rollout (peak 0.96) and from q0 carried along the path, the same optimum.
  const Problem p = load_catalogue_problem("paper-3r");
  const double ref = peak_of(paper_default());
  for (const char* init : {"hs-pinv", "none"}) {
    const nlohmann::json r = run(p, "ipopt-inf-global", {{"init", init}, {"nodes", "100"}});
    ASSERT_EQ(r.at("status"), "ok") << init << ": " << r.at("message");
    EXPECT_NEAR(peak_of(r), ref, 1e-6) << init;
  }
}

TEST(InfGlobalPaper, SlowingThePathByCDividesThePeakByCSquared) {
  // In a horizontal plane, q(t) -> q(t / c) maps every trajectory on the path X(t) to one on X(t / c)
  // with tau scaled by 1/c^2 (tau = M qdd + C(q, qd) qd, quadratic in the time derivatives), and the
  // grids correspond node for node: the discrete optimum scales exactly by 1/c^2.
  const Problem p = load_catalogue_problem("paper-3r");
  const double c = 1.5;
  Problem slow = p;
  const auto& path = dynamic_cast<const PiecewisePolynomialPath&>(*p.path);
  std::vector<PiecewisePolynomialPath::Segment> segs = path.segments();
  for (auto& s : segs) {
    s.t0 *= c;
    s.t1 *= c;
    for (std::size_t k = 0; k < s.x.size(); ++k) s.x[k] /= std::pow(c, static_cast<double>(k));
    for (std::size_t k = 0; k < s.y.size(); ++k) s.y[k] /= std::pow(c, static_cast<double>(k));
  }
  slow.path = std::make_shared<PiecewisePolynomialPath>(segs);
  slow.duration = c * p.duration;
  const nlohmann::json r = run(slow, "ipopt-inf-global");
  ASSERT_EQ(r.at("status"), "ok") << r.at("message");
  EXPECT_NEAR(peak_of(r) * c * c, peak_of(paper_default()), 1e-6);
}

// A two-link arm (no redundancy) turning on a circle about its base at a constant rate:
// |X| = r fixes the elbow, q2 = acos((r^2 - l1^2 - l2^2) / (2 l1 l2)), and q1 = theta(t) - const, so
// qd = (omega, 0), qdd = 0. The 2R dynamics then give tau1 = M11 * 0 + h1 = -m2 l1 c2 sin q2
// (2 qd1 qd2 + qd2^2) = 0 and tau2 = M21 * 0 + m2 l1 c2 sin q2 qd1^2: the peak is
// m2 l1 c2 |sin q2| omega^2 / tau_max2. q is linear in t, for which every difference formula is
// exact, so the transcription must reproduce it at any N to the solver's tolerance.
TEST(InfGlobalAnalytic, TwoLinkArmOnACircleAtConstantRate) {
  Problem p;
  p.name = "2r-circle";
  p.robot.planar()->links = {{2.0, 1.0, 0.5, 2.0 / 12.0}, {1.5, 0.8, 0.4, 1.5 * 0.64 / 12.0}};
  p.robot.planar()->tau_max = Eigen::Vector2d(5.0, 2.0);
  p.robot.planar()->tau_min = -p.robot.planar()->tau_max;
  const double r = 1.2, theta0 = 0.3, duration = 1.0, revolutions = 0.25;
  const double omega = 2 * std::numbers::pi * revolutions / duration;
  p.path =
      std::make_shared<CirclePath>(Eigen::Vector2d::Zero(), r, theta0, revolutions, 0.0, duration, TimeLaw::constant);
  const double l1 = 1.0, l2 = 0.8;
  const double q2 = std::acos((r * r - l1 * l1 - l2 * l2) / (2 * l1 * l2));
  p.q0 = Eigen::Vector2d(theta0 - std::atan2(l2 * std::sin(q2), l1 + l2 * std::cos(q2)), q2);
  p.qd0 = Eigen::Vector2d(omega, 0.0);
  p.duration = duration;
  p.dt = 0.01;
  const double tau2 = 1.5 * l1 * 0.4 * std::sin(q2) * omega * omega;
  const double expected = std::abs(tau2) / 2.0;

  RobotWorkspace ws(p.robot);
  ASSERT_LT((end_effector(*p.robot.planar(), p.q0, *ws.planar) - p.path->eval(0.0).x).norm(), 1e-12);
  // Through the runner, N = 20, initialised from hs-min-torque-range's rollout (J is square here,
  // so every exact local method gives the same trajectory).
  const nlohmann::json res =
      run_to_json(execute_run(p, MethodSpec{"ipopt-inf-global", "ipopt-inf-global", {{"nodes", "20"}}},
                              RolloutOptions{.record_series = true}));  // the series inline
  ASSERT_EQ(res.at("status"), "ok") << res.at("message");
  std::cout << std::setprecision(12) << "2R circle: peak " << peak_of(res) << ", analytic " << expected << "\n"
            << std::setprecision(6);
  EXPECT_NEAR(peak_of(res), expected, 1e-8);
  EXPECT_NEAR(res.at("counters").at("objective").get<double>(), expected, 1e-8);
  const auto& ser = res.at("series");
  ASSERT_EQ(ser.at("t").size(), 21u);
  for (std::size_t k = 0; k < 21; ++k) {
    EXPECT_NEAR(ser.at("tau").at(k).at(0).get<double>(), 0.0, 1e-7) << k;
    EXPECT_NEAR(ser.at("tau").at(k).at(1).get<double>(), tau2, 1e-7) << k;
    EXPECT_NEAR(ser.at("q").at(k).at(1).get<double>(), q2, 1e-9) << k;
    EXPECT_NEAR(ser.at("qd").at(k).at(0).get<double>(), omega, 1e-9) << k;
  }
}

// A redundant arm holding still in a vertical plane. The path is the constant point f(q0) and the arm
// starts at rest, so at t = 0 J qdd = X_ddot - J_dot qd = 0: qdd(0) = alpha z (z spanning the null
// space of J(q0)) and tau(0) = g + alpha w, g the gravity torques at q0, w = M(q0) z. The limits are
// chosen so that |tau'_a| = |tau'_b| = 1 at rest for two joints whose loads move in opposite
// directions with alpha (sign(g_a) w_a > 0 > sign(g_b) w_b), and |tau'_c| = 1/2: every alpha != 0
// lifts one of them above 1, so every feasible trajectory has max |tau'| >= 1 at t = 0, and staying
// at rest (tau = g throughout) reaches exactly 1. The optimum is 1, reached by not moving. (Not
// robustly only by that: a kick of size eps at peak 1 + eps can grow along the self-motion, which
// gravity makes unstable here, so near-optimal trajectories may move far. Only the value is asserted.)
TEST(InfGlobalAnalytic, RedundantArmHoldingStillUnderGravity) {
  Problem p;
  p.name = "3r-hold";
  p.robot.planar()->links = {{4.0, 0.6, 0.3, 0.12}, {3.0, 0.5, 0.25, 0.0625}, {2.0, 0.4, 0.2, 2.0 * 0.16 / 12}};
  p.robot.planar()->gravity = Eigen::Vector2d(0.0, -9.81);
  p.q0 = Vector3d(60.0, -30.0, -40.0) * std::numbers::pi / 180.0;
  p.qd0 = Vector3d::Zero();
  p.duration = 1.0;
  p.dt = 0.01;
  RobotWorkspace ws(p.robot);
  const Vector2d x0 = end_effector(*p.robot.planar(), p.q0, *ws.planar);
  p.path = std::make_shared<PiecewisePolynomialPath>(
      std::vector<PiecewisePolynomialPath::Segment>{{0.0, p.duration, {x0.x()}, {x0.y()}, {}}});

  VectorXd g(3);
  bias_forces(*p.robot.planar(), p.q0, p.qd0, *ws.planar, g);
  Matrix2Xd J(2, 3);
  jacobian(*p.robot.planar(), p.q0, *ws.planar, J);
  const Vector3d z = Vector3d(J.row(0).transpose()).cross(Vector3d(J.row(1).transpose())).normalized();
  MatrixXd M(3, 3);
  mass_matrix(*p.robot.planar(), p.q0, *ws.planar, M);
  const Vector3d w = M * z;
  int a = -1, b = -1;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (g[i] * w[i] > 0 && g[j] * w[j] < 0) a = i, b = j;
  ASSERT_GE(a, 0) << "the configuration needs two joints whose loads move oppositely with alpha";
  const int c = 3 - a - b;
  ASSERT_GT(std::abs(g[c]), 1e-3);
  p.robot.planar()->tau_max = Vector3d::Zero();
  p.robot.planar()->tau_max[a] = std::abs(g[a]);
  p.robot.planar()->tau_max[b] = std::abs(g[b]);
  p.robot.planar()->tau_max[c] = 2 * std::abs(g[c]);
  p.robot.planar()->tau_min = -p.robot.planar()->tau_max;

  // Through the runner with the default init, auto: the best of the candidates that finish.
  // (Measured: hs-min-torque-range's self-motion falls under gravity and diverges, whiplash.)
  const nlohmann::json r =
      run_to_json(execute_run(p, MethodSpec{"ipopt-inf-global", "ipopt-inf-global", {{"nodes", "40"}}},
                              RolloutOptions{.record_series = true}));  // the series inline
  ASSERT_EQ(r.at("status"), "ok") << r.at("message");
  ASSERT_EQ(events_of(r, "init_auto").size(), 1u);
  EXPECT_EQ(events_of(r, "init_auto")[0].at("data").at("used"), r.at("counters").at("init"));
  std::cout << std::setprecision(12) << "3R holding still (runner, init " << r.at("counters").at("init") << "): peak "
            << peak_of(r) << "\n"
            << std::setprecision(6);
  EXPECT_NEAR(peak_of(r), 1.0, 1e-6);

  // From a start that moves: q0 swung along the self-motion by 0.4 sin^2(pi t / T) rad (starting at
  // rest, on the path after projection), whose peak is above 1. This optimum is degenerate: at rest
  // both limits a and b are active at every node, four active rows (two torque, two tracking) on
  // three variables per node, so the interior-point iterates with L-BFGS approach it only
  // sublinearly (measured: peak 1.0022 after 10 iterations, 1.00022 after 100, 1.00019 after 400,
  // 1.00014 after 3000, with the arm 0.68 rad away from q0 at 400: the near-optimal falling motion).
  // Asserted: never below the analytic bound, and within 1e-3 of it after 400 iterations.
  const Transcription tr(p, 40, PathObjective::peak);
  MatrixXd q(3, 41);
  for (int k = 0; k <= 40; ++k) {
    const double t = tr.times()[static_cast<std::size_t>(k)];
    VectorXd qk = p.q0 + 0.4 * std::pow(std::sin(std::numbers::pi * t / p.duration), 2) * z;
    for (int it = 0; it < 20; ++it) {  // onto the path by minimum-norm Gauss-Newton steps
      Vector2d xk;
      jacobian(*p.robot.planar(), qk, *ws.planar, J, &xk);
      qk += J.transpose() * (J * J.transpose()).lu().solve(x0 - xk);
    }
    q.col(k) = qk;
  }
  NlpProblem nlp = tr.nlp();
  nlp.x0 = tr.pack(q);
  const double start_peak = tr.peak(nlp.x0);
  ASSERT_GT(start_peak, 1.05);
  IpoptSettings st;
  st.tol = 1e-8;
  st.constr_viol_tol = 1e-8;
  st.max_iter = 400;
  IpoptSolver solver(st);
  const IpoptOutcome out = solver.solve(nlp);
  ASSERT_TRUE(out.status == Status::ok || out.status == Status::not_converged) << out.message;
  ASSERT_EQ(out.x.size(), nlp.n);
  const double peak = tr.peak(out.x);
  double drift = 0.0;
  const MatrixXd qs = tr.positions(out.x);
  for (Eigen::Index k = 0; k < qs.cols(); ++k) drift = std::max(drift, (qs.col(k) - p.q0).cwiseAbs().maxCoeff());
  std::cout << "3R holding still: peak " << peak << " (analytic 1) from a start at " << start_peak << " after "
            << out.iterations << " iterations (" << out.message << "), largest |q - q0| " << drift << " rad\n";
  RecordProperty("hold_peak", std::to_string(peak));
  EXPECT_GE(peak, 1.0 - 1e-6);
  EXPECT_LT(peak, 1.0 + 1e-3);
  EXPECT_LT(tr.max_path_error(out.x), 1e-8);
}

TEST(InfGlobalMethod, RegisteredWithItsOptionsAndReportsAFailedStartAsAStatus) {
  ASSERT_TRUE(method_registry().contains("ipopt-inf-global"));
  bool found = false;
  for (const auto& m : method_registry().list())
    if (m.name == "ipopt-inf-global") {
      found = true;
      EXPECT_EQ(m.kind, MethodKind::whole_path);
      std::set<std::string> names;
      for (const auto& o : m.options) names.insert(o.name);
      for (const char* k :
           {"nodes", "objective", "init", "tol", "max_iter", "max_cpu_time", "linear_solver", "hessian",
            "lbfgs_iterations"})
        EXPECT_TRUE(names.count(k)) << k;
    }
  EXPECT_TRUE(found);
  // One iteration cannot converge: a status with a message and a finite trajectory, never a throw.
  const nlohmann::json r =
      run(load_catalogue_problem("paper-3r"), "ipopt-inf-global", {{"max_iter", "1"}, {"nodes", "20"}});
  EXPECT_EQ(r.at("status"), "not_converged");
  EXPECT_FALSE(r.at("message").get<std::string>().empty());
  EXPECT_TRUE(std::isfinite(peak_of(r)));
}

// A stop flag and a wall-clock limit reach Ipopt through its intermediate callback: either ends the
// solve at the next iteration, with its own status, where the same solve otherwise goes on.
TEST(IpoptAdapter, StopFlagAndWallClockLimitEndTheSolveAtTheNextIteration) {
  NlpProblem nlp;  // Rosenbrock's valley from (-1.2, 1): many L-BFGS iterations
  nlp.n = 2;
  nlp.x_lo = VectorXd::Constant(2, -1e20);
  nlp.x_hi = VectorXd::Constant(2, 1e20);
  nlp.g_lo = nlp.g_hi = VectorXd(0);
  nlp.x0 = Eigen::Vector2d(-1.2, 1.0);
  std::atomic<bool> stop{false};
  int evaluations = 0, stop_at = -1;
  double sleep_s = 0.0;
  nlp.f = [&](const VectorXd& x) {
    if (++evaluations == stop_at) stop = true;  // as a signal handler would, from outside the solver
    if (sleep_s > 0.0) std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s));
    return 100.0 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1.0 - x[0], 2);
  };
  nlp.grad_f = [](const VectorXd& x, Eigen::Ref<VectorXd> g) {
    g[0] = -400.0 * x[0] * (x[1] - x[0] * x[0]) - 2.0 * (1.0 - x[0]);
    g[1] = 200.0 * (x[1] - x[0] * x[0]);
  };
  nlp.g = [](const VectorXd&, Eigen::Ref<VectorXd>) {};
  nlp.jacobian = [](const VectorXd&, Eigen::Ref<VectorXd>) {};
  IpoptSettings st;
  st.max_iter = 1000;
  const IpoptOutcome free = IpoptSolver(st).solve(nlp);
  ASSERT_EQ(free.status, Status::ok) << free.message;
  ASSERT_GT(free.iterations, 6);
  EXPECT_FALSE(free.interrupted);
  const int free_evaluations = evaluations;

  // The flag, set at the fifth evaluation: at most five iterations, then interrupted.
  st.stop = &stop;
  stop_at = 5;
  evaluations = 0;
  const IpoptOutcome stopped = IpoptSolver(st).solve(nlp);
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.status, Status::solver_error);
  EXPECT_NE(stopped.message.find("interrupted"), std::string::npos) << stopped.message;
  EXPECT_LE(stopped.iterations, 5);

  // At a fixed cost per evaluation, a limit of a fifth of what the free solve's evaluations cost:
  // time_limit, before the free solve's iteration count.
  st.stop = nullptr;
  stop = false;
  sleep_s = 0.005;
  st.max_wall_time = 0.2 * sleep_s * free_evaluations;
  evaluations = 0;
  const IpoptOutcome timed = IpoptSolver(st).solve(nlp);
  EXPECT_EQ(timed.status, Status::time_limit) << timed.message;
  EXPECT_FALSE(timed.interrupted);
  EXPECT_LT(timed.iterations, free.iterations);
  EXPECT_NE(timed.message.find("wall-clock limit"), std::string::npos) << timed.message;
}

}  // namespace
}  // namespace rrb
