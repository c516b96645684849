// The whole-path transcription on the spatial arms (position task, m = 3): its constraint Jacobian
// and gradient against central finite differences on the Panda (a two-piece path, so that the
// breakpoint's continuity rows and their 3 multipliers are in), the 3-D projection onto the path
// that the initialisation uses, the exact Hessian against differences of the Lagrangian's gradient
// on both arms and against L-BFGS's optimum, and ipopt-inf-global /
// ipopt-l2-global on a short Panda path: each optimum tracks the path, and its minimised measure is
// no higher than that of hs-pinv's positions on the same grid.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <string>

#include "bench/record/results_io.hpp"
#include "bench/run/rollout.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/model/inverse_kinematics.hpp"
#include "solvers/kernels/transcription.hpp"
#include "solvers/method.hpp"
#include "transcription_checks.hpp"

namespace rrb {
namespace {

nlohmann::json run(const Problem& p, const std::string& method, const OptionText& options = {}) {
  return run_to_json(execute_run(p, MethodSpec{method, method, options}, RolloutOptions{}));
}

// A catalogue arm's line over `duration` with the given time law (bang-bang: two pieces, a
// breakpoint in the middle).
Problem short_arm(const std::string& name, double duration, TimeLaw law) {
  Problem p = load_catalogue_problem(name);
  const PathPoint a = p.path->eval(0.0), b = p.path->eval(p.duration);
  // A shorter line (a quarter of the catalogue's), so that the short duration stays gentle.
  const PointVector end = a.x + 0.25 * (b.x - a.x);
  p.path = std::make_shared<StraightLinePath>(a.x, end, law, 0.0, duration);
  p.duration = duration;
  return p;
}
Problem short_panda(double duration, TimeLaw law) { return short_arm("panda-line", duration, law); }

using testing::hs_pinv_positions;

TEST(InfGlobalSpatial, ConstraintJacobianAndGradientMatchCentralDifferences) {
  const Problem p = short_panda(0.6, TimeLaw::bang_bang);
  ASSERT_TRUE(p.robot.spatial());
  ASSERT_EQ(p.task_dim(), 3);
  const int n = p.robot.dof();
  for (PathObjective obj : {PathObjective::peak, PathObjective::sum_squares}) {
    const Transcription tr(p, 8, obj);
    ASSERT_EQ(tr.breakpoints(), 1);
    const int N = tr.intervals();
    const int tracking = 3 * N, continuity = n;
    const int torque_rows = (obj == PathObjective::peak ? 2 : 1) * n * tr.torque_points();
    EXPECT_EQ(tr.num_constraints(), tracking + continuity + torque_rows);
    const VectorXd x = testing::moving_off_path_start(p, tr);
    const NlpProblem nlp = tr.nlp();
    EXPECT_TRUE(nlp.hessian_structure.empty());
    const testing::FdCheck c = testing::check_derivatives(tr, x);
    EXPECT_LT(c.max_rel_error, 1e-6);
    EXPECT_EQ(c.max_outside, 0.0);
    EXPECT_LT(c.max_grad_error, 1e-6);
  }
}

// The initial projection onto the path: 3-D Gauss-Newton on both arms lands on the point from a
// perturbed start, and moves little.
TEST(InfGlobalSpatial, ProjectionPutsTheArmTipOnA3dPoint) {
  for (const char* name : {"panda-line", "iiwa-line"}) {
    const Problem p = load_catalogue_problem(name);
    RobotWorkspace ws(p.robot);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.05, 0.05);
    for (double t : {0.3, 1.0, 1.7}) {
      const PointVector target = p.path->eval(t).x;
      VectorXd q = p.q0;
      for (int j = 0; j < q.size(); ++j) q[j] += u(rng);
      const VectorXd start = q;
      ASSERT_TRUE(project_to_point(p.robot, target, q, ws)) << name << " t = " << t;
      PointVector x;
      tip_point(p.robot, q, ws, x);
      EXPECT_LT((x - target).norm(), 1e-10) << name;
      EXPECT_LT((q - start).norm(), 1.0) << name;
    }
  }
}

// The exact Hessian (nested duals through the spatial templates) against central differences of
// the Lagrangian's gradient, on both arms, both objectives, at a moving off-path start with random
// multipliers; the two-piece path puts a breakpoint's continuity rows in.
TEST(InfGlobalSpatial, ExactHessianMatchesCentralDifferencesOfTheLagrangianGradient) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const char* arm : {"panda-line", "iiwa-line"}) {
    const Problem p = short_arm(arm, 0.6, TimeLaw::bang_bang);
    for (PathObjective obj : {PathObjective::peak, PathObjective::sum_squares}) {
      const std::string what = std::string(arm) + (obj == PathObjective::peak ? " peak" : " sum-squares");
      const Transcription tr(p, 6, obj, true);
      ASSERT_EQ(tr.breakpoints(), 1) << what;
      const VectorXd x = testing::moving_off_path_start(p, tr);
      VectorXd lambda(tr.num_constraints());
      for (Eigen::Index i = 0; i < lambda.size(); ++i) lambda[i] = noise(rng);
      const testing::HessianCheck h = testing::check_hessian(tr, x, lambda, 0.7);
      EXPECT_GT(h.entries, 0u) << what;
      EXPECT_LT(h.max_rel_error, 1e-5) << what;
      EXPECT_LT(h.max_outside, 1e-6) << what << ": a non-zero outside the declared structure";
      std::cout << what << ": exact Hessian, " << h.entries << " entries, max relative error " << h.max_rel_error
                << ", largest outside " << h.max_outside << "\n";
    }
  }
}

// hessian=exact changes the path Ipopt takes, not the programme. On a short Panda path the peak
// optimum is the one L-BFGS reaches (both to tol). On the sum of squares L-BFGS stops at Ipopt's
// acceptable level; hessian=auto then turns to the exact Hessian from that iterate (event
// hessian_fallback), which converges to tol at the same objective: a stationary point, polished.
// The exact Hessian from the start ends ok too, at another local optimum (the programme is not
// convex), which is only printed.
TEST(InfGlobalSpatial, ExactHessianAgreesWithLbfgsAndPolishesItsAcceptableAnswer) {
  const Problem p = short_arm("panda-line", 0.6, TimeLaw::bang_bang);
  const OptionText common{{"nodes", "16"}, {"mesh_check", "false"}, {"init", "hs-pinv"}};
  const auto with = [&](const char* method, const char* hessian) {
    OptionText o = common;
    o["hessian"] = hessian;
    const nlohmann::json r = run(p, method, o);
    EXPECT_EQ(r.at("status"), "ok") << method << " " << hessian << ": " << r.at("message");
    std::cout << method << " hessian=" << hessian << ": " << r.at("counters").at("objective") << " in "
              << r.at("counters").at("ipopt_iterations") << " iterations (" << r.at("message").get<std::string>()
              << ")\n";
    return r;
  };
  const auto objective = [](const nlohmann::json& r) { return r.at("counters").at("objective").get<double>(); };
  const nlohmann::json pl = with("ipopt-inf-global", "lbfgs"), pe = with("ipopt-inf-global", "exact");
  EXPECT_EQ(pe.at("counters").at("hessian"), "exact");
  EXPECT_EQ(pl.at("message"), "Ipopt: Solve_Succeeded");
  EXPECT_EQ(pe.at("message"), "Ipopt: Solve_Succeeded");
  EXPECT_NEAR(objective(pe), objective(pl), 1e-5 * objective(pl));

  const nlohmann::json sl = with("ipopt-l2-global", "lbfgs"), se = with("ipopt-l2-global", "exact"),
                       sa = with("ipopt-l2-global", "auto");
  EXPECT_EQ(sl.at("message"), "Ipopt: Solved_To_Acceptable_Level");
  EXPECT_EQ(sa.at("message"), "Ipopt: Solve_Succeeded");
  EXPECT_EQ(sa.at("counters").at("hessian"), "exact");
  EXPECT_NEAR(objective(sa), objective(sl), 1e-8 * objective(sl));
  bool fell_back = false;
  for (const nlohmann::json& e : sa.at("events"))
    if (e.at("type") == "hessian_fallback") {
      fell_back = true;
      EXPECT_EQ(e.at("data").at("lbfgs_message"), "Solved_To_Acceptable_Level");
    }
  EXPECT_TRUE(fell_back);
  for (const nlohmann::json* r : {&pe, &se, &sa})
    EXPECT_LT(r->at("counters").at("node_path_error_max").get<double>(), 1e-7);
}

// Both optima on a short two-piece Panda path: ok, on the path at the nodes, within the joint
// ranges, and the minimised measure (the peak; the sum of |tau'|^2 over the torque points) no
// higher than hs-pinv's positions give on the same grid.
TEST(InfGlobalSpatial, OptimaTrackThePathAndBeatHsPinv) {
  const Problem p = short_panda(0.6, TimeLaw::bang_bang);
  const int N = 24;
  const Transcription tr(p, N, PathObjective::peak), tr2(p, N, PathObjective::sum_squares);
  const MatrixXd hs = hs_pinv_positions(p, tr);
  const double hs_peak = tr.peak(tr.pack(hs));
  const double hs_sum = tr2.objective_value(tr2.pack(hs));  // sum over the points of |tau'|^2
  for (const char* method : {"ipopt-inf-global", "ipopt-l2-global"}) {
    const nlohmann::json r = run(p, method, {{"nodes", std::to_string(N)}, {"mesh_check", "false"}});
    ASSERT_EQ(r.at("status"), "ok") << method << ": " << r.at("message");
    const nlohmann::json& c = r.at("counters");
    std::cout << method << ": Hessian " << c.at("hessian").get<std::string>() << "\n";
    EXPECT_LT(c.at("node_path_error_max").get<double>(), 1e-7) << method;
    EXPECT_EQ(r.at("summary").at("joint_limit_nodes").get<int>(), 0) << method;
    const double pk = c.at("peak_all_points").get<double>();
    const double obj = c.at("objective").get<double>();
    std::cout << method << ": peak " << pk << ", objective " << obj << " (hs-pinv on the grid: peak " << hs_peak
              << ", sum of squares " << hs_sum << "), " << c.at("ipopt_iterations") << " iterations\n";
    if (std::string(method) == "ipopt-inf-global")
      EXPECT_LE(pk, hs_peak + 1e-6);
    else
      EXPECT_LE(obj, hs_sum * (1 + 1e-6));
  }
}

}  // namespace
}  // namespace rrb
