// ipopt-inf-global's and ipopt-l2-global's choices after a first solve: hessian=auto's turn to the
// exact Hessian (from L-BFGS's iterate, again from the start when that goes astray, and which of
// two answers it keeps), and the mesh check's cause when it fails, against an independent
// evaluation of the coarse answer between its nodes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "bench/run/rollout.hpp"
#include "bench/run/runner.hpp"
#include "inf_global_runs.hpp"
#include "transcription_checks.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/model/planar_chain.hpp"
#include "problems/model/robot.hpp"
#include "solvers/backends/ipopt_adapter.hpp"
#include "solvers/kernels/transcription.hpp"
#include "solvers/kernels/whole_path_init.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

using testing::events_of;
using testing::paper_default;
using testing::peak_of;
using testing::run;

IpoptOutcome outcome(Status status, double objective) {
  IpoptOutcome o;
  o.status = status;
  o.objective = objective;
  return o;
}

// The rule auto keeps answers by: an ok answer replaces one not ok; between two ok answers the one
// in hand stays unless the other is lower by more than the tolerance, relative.
TEST(InfGlobalAuto, AnAnswerIsReplacedOnlyByAnOkOneLowerBeyondTheTolerance) {
  const double same = 1e-8;
  EXPECT_TRUE(improves_on(outcome(Status::ok, 5.0), outcome(Status::not_converged, 1.0), same));
  EXPECT_FALSE(improves_on(outcome(Status::not_converged, 1.0), outcome(Status::ok, 5.0), same));
  EXPECT_FALSE(improves_on(outcome(Status::solver_error, 1.0), outcome(Status::not_converged, 5.0), same));
  EXPECT_TRUE(improves_on(outcome(Status::ok, 0.99), outcome(Status::ok, 1.0), same));
  EXPECT_FALSE(improves_on(outcome(Status::ok, 1.0 - 1e-10), outcome(Status::ok, 1.0), same)) << "the same answer";
  EXPECT_FALSE(improves_on(outcome(Status::ok, 1.0 + 1e-10), outcome(Status::ok, 1.0), same));
  EXPECT_TRUE(improves_on(outcome(Status::ok, -2.0), outcome(Status::ok, -1.0), same)) << "a negative objective";
  EXPECT_FALSE(improves_on(outcome(Status::ok, -1.0 - 1e-10), outcome(Status::ok, -1.0), same));
}

// paper-3r's mesh check: at 2N, L-BFGS ends at Ipopt's acceptable level; auto polishes that with
// the exact Hessian from its iterate, which ends at the same point (to 1e-8 relative), so the
// polished answer is kept (no hessian_fallback_discarded) and is the check's 2N value.
TEST(InfGlobalAuto, AutoKeepsThePolishedAnswerWhereTheAcceptableOneIsNoLower) {
  const nlohmann::json& check = paper_default().at("counters").at("mesh_check");
  const nlohmann::json* fallback = nullptr;
  for (const nlohmann::json& e : check.at("events")) {
    if (e.at("type") == "hessian_fallback") fallback = &e.at("data");
    EXPECT_NE(e.at("type"), "hessian_fallback_discarded") << e;
  }
  ASSERT_TRUE(fallback) << check.at("events");
  EXPECT_EQ(fallback->at("lbfgs_message"), "Solved_To_Acceptable_Level");
  const double lbfgs = fallback->at("lbfgs_objective").get<double>();
  // The check's value is the peak measured on the trajectory, which may exceed the objective s by the
  // constraint tolerance (1e-8).
  EXPECT_NEAR(check.at("value_2N").get<double>(), lbfgs, 2e-8);
}

// The mesh check on chain-4-gravity: at 2N, from the N optimum, L-BFGS does not converge within
// its 500 iterations, and the exact Hessian from L-BFGS's last iterate ends at a stationary point
// far above it (a peak in the thousands); auto then solves again from the original start and
// keeps that answer, and the check passes. The 2N solve's events are in the check.
TEST(InfGlobalAuto, AutoRestartsTheExactHessianFromTheStartWhenTheIterateLeadsAstray) {
  const nlohmann::json r = run(load_catalogue_problem("chain-4-gravity"), "ipopt-inf-global");
  ASSERT_EQ(r.at("status"), "ok") << r.at("message");
  const nlohmann::json& check = r.at("counters").at("mesh_check");
  EXPECT_EQ(check.at("passed"), true) << check;
  const double value = check.at("value").get<double>();
  EXPECT_NEAR(check.at("value_2N").get<double>(), value, 1e-3);
  int restarts = 0;
  for (const nlohmann::json& e : check.at("events"))
    if (e.at("type") == "hessian_fallback_restart") {
      ++restarts;
      const nlohmann::json& d = e.at("data");
      EXPECT_EQ(d.at("kept"), "from_start");
      EXPECT_EQ(d.at("from_start_status"), "ok");
      EXPECT_GT(d.at("from_iterate_objective").get<double>(), 10 * value) << d;
      EXPECT_NEAR(d.at("from_start_objective").get<double>(), check.at("value_2N").get<double>(), 1e-6) << d;
    }
  EXPECT_EQ(restarts, 1) << check.at("events");
}

TEST(InfGlobalAuto, AutoTurnsToTheExactHessianWhenLbfgsHasNotConverged) {
  // hessian=auto with too few L-BFGS iterations to converge: the exact Hessian from the same start
  // finishes, and reaches the same optimum; the event says what L-BFGS had reached.
  const Problem p = load_catalogue_problem("paper-3r");
  const nlohmann::json& a = paper_default();
  const nlohmann::json b = run(p, "ipopt-inf-global", {{"lbfgs_iterations", "3"}});
  ASSERT_EQ(b.at("status"), "ok") << b.at("message");
  EXPECT_EQ(b.at("counters").at("hessian"), "exact");
  ASSERT_EQ(events_of(b, "hessian_fallback").size(), 1u);
  const nlohmann::json e = events_of(b, "hessian_fallback")[0];
  EXPECT_EQ(e.at("data").at("lbfgs_status"), "not_converged");
  EXPECT_EQ(e.at("data").at("lbfgs_iterations"), 3);
  EXPECT_GT(b.at("counters").at("ipopt_iterations").get<int>(), 3);
  EXPECT_NEAR(peak_of(b), peak_of(a), 1e-6);
  // hessian=lbfgs with the same cap stops there, not converged: auto is what made the difference.
  const nlohmann::json c = run(p, "ipopt-inf-global", {{"hessian", "lbfgs"}, {"max_iter", "3"}});
  EXPECT_EQ(c.at("status"), "not_converged") << c.at("message");
  EXPECT_EQ(c.at("counters").at("hessian"), "lbfgs");
  // Its events are init=auto's choice of start and its one retry from the next candidate: no
  // Hessian fallback.
  EXPECT_TRUE(events_of(c, "hessian_fallback").empty());
  EXPECT_EQ(events_of(c, "init_auto").size(), 1u);
  EXPECT_EQ(events_of(c, "init_retry").size(), 1u);
  EXPECT_EQ(c.at("events").size(), 2u);
}


// The answer's peak over its nodes and the midpoints between them, evaluated independently of the
// transcription: the cubic Hermite interpolant of the recorded (q, q_dot) at each midpoint, its
// velocity and acceleration differentiated in closed form, and the torque by Newton-Euler.
double peak_with_midpoints(const Problem& p, const Series& s) {
  const PlanarChain& chain = *p.robot.planar();
  ChainWorkspace ws(chain);
  const int n = p.robot.dof();
  VectorXd tau(n), tn(n);
  double peak = s.tau_norm.cwiseAbs().maxCoeff();
  for (std::size_t k = 0; k + 1 < s.t.size(); ++k) {
    const double h = s.t[k + 1] - s.t[k];
    const auto c0 = static_cast<Eigen::Index>(k), c1 = c0 + 1;
    const VectorXd q = 0.5 * (s.q.col(c0) + s.q.col(c1)) + h / 8.0 * (s.qd.col(c0) - s.qd.col(c1));
    const VectorXd qd = 1.5 / h * (s.q.col(c1) - s.q.col(c0)) - 0.25 * (s.qd.col(c0) + s.qd.col(c1));
    const VectorXd qdd = (s.qd.col(c1) - s.qd.col(c0)) / h;
    inverse_dynamics(chain, q, qd, qdd, ws, tau);
    normalised_torque(p.robot, tau, tn);
    peak = std::max(peak, tn.cwiseAbs().maxCoeff());
  }
  return peak;
}

// A coarse grid on paper-3r (16 intervals): the mesh check fails, and its cause is the grid's. The
// peak optimum rises under refinement, and the answer's own motion, sampled on the 2N grid, peaks
// higher still than at its nodes; the Hermite midpoints of its recorded trajectory, a second
// evaluation, peak higher than the nodes too (0.4954 against 0.4716 when written).
TEST(InfGlobalMesh, AFailedCheckOnACoarseGridNamesTheGridAsItsCause) {
  const Problem p = load_catalogue_problem("paper-3r");
  RolloutOptions o;
  o.record_series = true;
  const RunRecord r = execute_run(p, MethodSpec{"ipopt-inf-global", "ipopt-inf-global", {{"nodes", "16"}}}, o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  const nlohmann::json& check = r.counters.at("mesh_check");
  const double value = check.at("value").get<double>(), resampled = check.at("value_N_on_2N").get<double>(),
               fine = check.at("value_2N").get<double>();
  const double midpoints = peak_with_midpoints(p, r.series);
  std::cout << "peak at the nodes " << value << ", on the 2N grid " << resampled << ", 2N optimum " << fine
            << ", with the Hermite midpoints " << midpoints << "\n";
  EXPECT_EQ(check.at("passed"), false);
  EXPECT_EQ(check.at("cause"), "coarse_grid");
  // The motion already rises on the finer grid, by more than the optimum does.
  EXPECT_GT(fine, value + 1e-3);
  EXPECT_GT(resampled, fine);
  EXPECT_NEAR(value, r.summary.tau_norm_peak, 1e-12);
  EXPECT_GT(midpoints, value + 1e-3) << "the torques peak between the nodes";
}

// refine_nodes against the motion it interpolates: hs-pinv's rollout on paper-3r, whose path has a
// breakpoint at half time where the joint accelerations jump, sampled at N intervals and
// interpolated at the 2N grid's nodes, against the rollout sampled there directly. The error falls
// as h^4 (by 16 per halving; at least 10 asked); with cubics straddling the breakpoint it falls by
// about 8 (h^3), which fails.
TEST(InfGlobalMesh, RefinedNodesConvergeAtFourthOrderAcrossTheBreakpoint) {
  const Problem p = load_catalogue_problem("paper-3r");
  const RunRecord r = testing::rollout_with_series(p, "hs-pinv");
  ASSERT_EQ(r.status, Status::ok) << r.message;
  Trajectory motion;
  motion.t = r.series.t;
  motion.q = r.series.q;
  motion.qd = r.series.qd;
  std::vector<double> errors;
  for (const int N : {16, 32, 64}) {
    const Transcription coarse(p, N, PathObjective::peak), fine(p, 2 * N, PathObjective::peak);
    const MatrixXd q = refine_nodes(p, coarse.times(), sample_rollout(p, motion, coarse.times()), fine.times());
    const MatrixXd truth = sample_rollout(p, motion, fine.times());
    errors.push_back((q - truth).cwiseAbs().maxCoeff());
    std::cout << "N = " << N << ": largest error " << errors.back() << " rad\n";
  }
  EXPECT_GT(errors[0] / errors[1], 10.0);
  EXPECT_GT(errors[1] / errors[2], 10.0);
}

}  // namespace
}  // namespace rrb
