// The Hollerbach-Suh local methods against computations that share no code with them: a dense scan
// of the one-dimensional null space for n = 3, KKT systems solved by Eigen's LU for n = 4 and 8,
// asymmetric torque limits, and singular reports at a stretched arm.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <cmath>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "problems/io/problem_file.hpp"
#include "random_states.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb {
namespace {

using rrb::testing::RandomStates;
using rrb::testing::sigma_ratio;

using Eigen::Vector3d;

// A method made from the registry and reset on p.
MadeMethod make(const std::string& name, const Problem& p, const OptionText& opts = {}) {
  MadeMethod m = method_registry().make(name, opts);
  m.method->reset(p);
  return m;
}

// Torque weights and offset of a torque objective |W (tau - c)|^2, computed here from the limits.
struct TorqueObjective {
  VectorXd w, c;
};
TorqueObjective min_torque_objective(const Problem& p) {
  const int n = p.robot.dof();
  return {VectorXd::Ones(n), VectorXd::Zero(n)};
}
TorqueObjective range_objective(const Problem& p) {
  const VectorXd& hi = p.robot.planar()->tau_max;
  const VectorXd& lo = p.robot.planar()->tau_min;
  TorqueObjective o;
  o.c = (hi + lo) / 2;
  o.w = VectorXd::Ones(hi.size()).cwiseQuotient((hi - lo) / 2);
  return o;
}

double cost(const StageData& s, const TorqueObjective& o, const VectorXd& qdd) {
  return (o.w.asDiagonal() * (s.M * qdd + s.h - o.c)).squaredNorm();
}

// KKT system of min |W (M x + h - c)|^2 s.t. J x = b:
// [[M^T W^2 M, J^T], [J, 0]] [x; lambda] = [-M^T W^2 (h - c); b], by full-pivot LU.
VectorXd kkt_min_weighted_torque(const StageData& s, const TorqueObjective& o) {
  const int n = static_cast<int>(s.M.rows());
  const MatrixXd W2 = o.w.cwiseProduct(o.w).asDiagonal();
  MatrixXd K = MatrixXd::Zero(n + 2, n + 2);
  K.topLeftCorner(n, n) = s.M.transpose() * W2 * s.M;
  K.topRightCorner(n, 2) = s.J.transpose();
  K.bottomLeftCorner(2, n) = s.J;
  VectorXd rhs(n + 2);
  rhs.head(n) = -s.M.transpose() * W2 * (s.h - o.c);
  rhs.tail(2) = s.b;
  return K.fullPivLu().solve(rhs).head(n);
}

// KKT system of min x^T M x s.t. J x = b: [[M, J^T], [J, 0]] [x; lambda] = [0; b].
VectorXd kkt_min_inertia_norm(const StageData& s) {
  const int n = static_cast<int>(s.M.rows());
  MatrixXd K = MatrixXd::Zero(n + 2, n + 2);
  K.topLeftCorner(n, n) = s.M;
  K.topRightCorner(n, 2) = s.J.transpose();
  K.bottomLeftCorner(2, n) = s.J;
  VectorXd rhs = VectorXd::Zero(n + 2);
  rhs.tail(2) = s.b;
  return K.fullPivLu().solve(rhs).head(n);
}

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

// Every output of a successful evaluation: exact tracking and tau = M q_ddot + h.
void expect_consistent(const StageData& s, const Evaluated& e, const std::string& what) {
  ASSERT_TRUE(e.result.ok()) << what << ": " << e.result.message;
  EXPECT_LT((s.J * e.qdd - s.b).norm(), 1e-10 * (1 + s.b.norm() + s.J.norm() * e.qdd.norm())) << what;
  const VectorXd tau = s.M * e.qdd + s.h;
  EXPECT_LT((e.tau - tau).norm(), 1e-10 * (1 + tau.norm())) << what;
}

// One torque objective on one problem: the method's name and how the test computes its cost.
struct Case {
  std::string label, method;
  Problem problem;
  TorqueObjective objective;
};

// Asymmetric limits tau_min_i = -f_i tau_max_i, f from 0.3 at the base to 1.2 at the tip: tau_mid
// is not zero, and tau_half is not proportional to tau_max (so W changes shape, not just scale).
Problem with_asymmetric_limits(Problem p) {
  const int n = p.robot.dof();
  for (int i = 0; i < n; ++i) p.robot.planar()->tau_min[i] = -(0.3 + 0.9 * i / (n - 1)) * p.robot.planar()->tau_max[i];
  return p;
}

std::vector<Case> cases_for(const std::string& problem) {
  const Problem p = load_catalogue_problem(problem);
  const Problem pa = with_asymmetric_limits(p);
  return {{problem + " hs-min-torque", "hs-min-torque", p, min_torque_objective(p)},
          {problem + " hs-min-torque-range", "hs-min-torque-range", p, range_objective(p)},
          {problem + " hs-min-torque-range asymmetric", "hs-min-torque-range", pa, range_objective(pa)}};
}

TEST(HsMinTorque, IsOptimalOnADenseScanOfTheNullSpaceFor3R) {
  for (const Case& c : cases_for("paper-3r")) {
    MadeMethod m = make(c.method, c.problem);
    RandomStates states(c.problem, 11);
    double worst_distance = 0, worst_tol = 0, least_gain = INFINITY;
    for (int trial = 0; trial < 25; ++trial) {
      const StageData& s = states.next();
      const Evaluated e = evaluate(*m.method, s);
      expect_consistent(s, e, c.label);
      if (!e.result.ok()) continue;

      // The null space independently: particular solution by Eigen's pseudo-inverse, unit null
      // vector by the cross product of J's rows.
      const MatrixXd Jd = s.J;
      const VectorXd qp = Jd.completeOrthogonalDecomposition().pseudoInverse() * s.b;
      const Vector3d z = Vector3d(s.J.row(0).transpose()).cross(Vector3d(s.J.row(1).transpose())).normalized();
      ASSERT_LT((s.J * z).norm(), 1e-12 * s.J.norm());
      // The optimum s* = -(a.r)/(a.a), a = W M z, r = W (M qp + h - c), has |s*| <= |r| / |a|
      // <= |r| / sigma_min(W M): twice that bound holds it with room.
      const MatrixXd WM = c.objective.w.asDiagonal() * s.M;
      const Eigen::JacobiSVD<MatrixXd> svd(WM);
      const double r0 = (c.objective.w.asDiagonal() * (s.M * qp + s.h - c.objective.c)).norm();
      const double S = 2 * r0 / svd.singularValues()[2] + 1e-3;
      double best_s = 0, best_cost = INFINITY;
      // Points centre - half ... centre + half; keeps the lowest cost seen in best_s, best_cost.
      auto scan = [&](double centre, double half, int points) {
        for (int k = 0; k < points; ++k) {
          const double sk = centre - half + 2 * half * k / (points - 1);
          const double ck = cost(s, c.objective, qp + sk * z);
          if (ck < best_cost) {
            best_cost = ck;
            best_s = sk;
          }
        }
      };
      const int coarse = 20001;
      const double h0 = 2 * S / (coarse - 1);
      scan(0.0, S, coarse);
      EXPECT_LT(std::abs(best_s), S - h0) << c.label << ": the scan's best is at its edge";
      const double coarse_best_cost = best_cost;
      // Refine three times around the best point: 2001 points over +-2 steps, each step 1/500 of
      // the last, down to ~1e-8 of the coarse step.
      double h = h0;
      for (int level = 0; level < 3; ++level) {
        scan(best_s, 2 * h, 2001);
        h = 4 * h / 2000;
      }

      const double cm = cost(s, c.objective, e.qdd);
      EXPECT_LE(cm, coarse_best_cost) << c.label << " trial " << trial;
      EXPECT_LE(cm, best_cost * (1 + 1e-12)) << c.label << " trial " << trial;
      // Rounding of the cost (~1e-16 cost) hides |s - s*| below ~1e-8 sqrt(cost) / |W M z|.
      const double a = (c.objective.w.asDiagonal() * (s.M * z)).norm();
      const double noise = 1e-7 * std::sqrt(best_cost) / a;
      const VectorXd scan_qdd = qp + best_s * z;
      EXPECT_LT((e.qdd - scan_qdd).norm(), 2 * h + noise)
          << c.label << " trial " << trial << ": s = " << z.dot(e.qdd - qp) << ", scan " << best_s;
      worst_tol = std::max(worst_tol, 2 * h + noise);
      worst_distance = std::max(worst_distance, (e.qdd - scan_qdd).norm());
      least_gain = std::min(least_gain, (coarse_best_cost - cm) / cm);
    }
    std::cout << c.label << ": worst |qdd - scan best| = " << format_number(worst_distance) << " (allowed up to "
              << format_number(worst_tol)
              << "), least (coarse-grid best - method) / method cost = " << format_number(least_gain) << "\n";
  }
}

TEST(HsMinTorque, MatchesAKktSolveFor4And8Joints) {
  for (const char* problem : {"chain-4-gravity", "chain-8-gravity"})
    for (const Case& c : cases_for(problem)) {
      MadeMethod m = make(c.method, c.problem);
      RandomStates states(c.problem, 5);
      double worst = 0;
      for (int trial = 0; trial < 25; ++trial) {
        const StageData& s = states.next();
        const Evaluated e = evaluate(*m.method, s);
        expect_consistent(s, e, c.label);
        if (!e.result.ok()) continue;
        const VectorXd ref = kkt_min_weighted_torque(s, c.objective);
        const double rel = (e.qdd - ref).norm() / ref.norm();
        worst = std::max(worst, rel);
        EXPECT_LT(rel, 1e-8) << c.label << " trial " << trial;
        // Optimality from the other side: no null-space direction lowers the cost.
        EXPECT_LE(cost(s, c.objective, e.qdd), cost(s, c.objective, ref) * (1 + 1e-10)) << c.label;
      }
      RecordProperty(c.label + " worst relative difference", format_number(worst));
      std::cout << c.label << ": worst |qdd - kkt| / |kkt| = " << format_number(worst) << "\n";
    }
}

TEST(HsMinTorqueRange, AsymmetricLimitsMoveTheOptimumAndMatchTheirKkt) {
  for (const char* problem : {"paper-3r", "chain-4-gravity", "chain-8-gravity"}) {
    const Problem p = load_catalogue_problem(problem);
    const Problem pa = with_asymmetric_limits(p);
    ASSERT_GT((pa.robot.planar()->tau_min - p.robot.planar()->tau_min).norm(), 0.0);
    MadeMethod sym = make("hs-min-torque-range", p);
    MadeMethod asym = make("hs-min-torque-range", pa);
    RandomStates states(p, 23);  // the model is the same; only the limits differ
    for (int trial = 0; trial < 20; ++trial) {
      const StageData& s = states.next();
      const Evaluated es = evaluate(*sym.method, s);
      const Evaluated ea = evaluate(*asym.method, s);
      expect_consistent(s, es, problem);
      expect_consistent(s, ea, problem);
      if (!es.result.ok() || !ea.result.ok()) continue;
      const VectorXd ref_s = kkt_min_weighted_torque(s, range_objective(p));
      const VectorXd ref_a = kkt_min_weighted_torque(s, range_objective(pa));
      EXPECT_LT((es.qdd - ref_s).norm(), 1e-8 * ref_s.norm()) << problem;
      EXPECT_LT((ea.qdd - ref_a).norm(), 1e-8 * ref_a.norm()) << problem;
      // The two references differ, and so must the method's answers.
      EXPECT_GT((ea.qdd - es.qdd).norm(), 1e-4 * es.qdd.norm()) << problem << " trial " << trial;
      EXPECT_GT((ea.tau - es.tau).norm(), 1e-4 * es.tau.norm()) << problem << " trial " << trial;
    }
  }
}

TEST(HsMinTorqueRange, EqualSymmetricLimitsGiveTheMinimumTorque) {
  // W = I / tau_half with one tau_half and c = 0: the same minimiser as |tau|^2.
  Problem p = load_catalogue_problem("chain-8-gravity");
  p.robot.planar()->tau_max.setConstant(7.0);
  p.robot.planar()->tau_min = -p.robot.planar()->tau_max;
  MadeMethod range = make("hs-min-torque-range", p);
  MadeMethod plain = make("hs-min-torque", p);
  RandomStates states(p, 3);
  for (int trial = 0; trial < 10; ++trial) {
    const StageData& s = states.next();
    const Evaluated a = evaluate(*range.method, s), b = evaluate(*plain.method, s);
    ASSERT_TRUE(a.result.ok() && b.result.ok());
    EXPECT_LT((a.qdd - b.qdd).norm(), 1e-10 * (1 + b.qdd.norm()));
  }
}

TEST(HsInertiaPinv, IsTheMinimumInertiaNormSolution) {
  for (const char* problem : {"paper-3r", "chain-4-gravity", "chain-8-gravity"}) {
    const Problem p = load_catalogue_problem(problem);
    MadeMethod m = make("hs-inertia-pinv", p);
    MadeMethod pinv = make("hs-pinv", p);
    RandomStates states(p, 17);
    double worst = 0;
    for (int trial = 0; trial < 25; ++trial) {
      const StageData& s = states.next();
      const Evaluated e = evaluate(*m.method, s);
      expect_consistent(s, e, problem);
      if (!e.result.ok()) continue;
      const VectorXd ref = kkt_min_inertia_norm(s);
      const double rel = (e.qdd - ref).norm() / ref.norm();
      worst = std::max(worst, rel);
      EXPECT_LT(rel, 1e-9) << problem << " trial " << trial;
      // The textbook formula, by explicit inverses (a third computation).
      const MatrixXd Minv = s.M.inverse();
      const MatrixXd Jd = s.J;
      const VectorXd formula = Minv * Jd.transpose() * (Jd * Minv * Jd.transpose()).inverse() * s.b;
      EXPECT_LT((e.qdd - formula).norm(), 1e-8 * formula.norm()) << problem;
      // Its M-norm is not above that of any other exact-tracking solution, e.g. J^+ b.
      const Evaluated ep = evaluate(*pinv.method, s);
      ASSERT_TRUE(ep.result.ok());
      EXPECT_LE(e.qdd.dot(s.M * e.qdd), ep.qdd.dot(s.M * ep.qdd) * (1 + 1e-12)) << problem;
    }
    std::cout << problem << " hs-inertia-pinv: worst |qdd - kkt| / |kkt| = " << format_number(worst) << "\n";
  }
}

TEST(HsMethods, DegenerateInertiaIsSingular) {
  // Not a physical model: a StageData whose M is rank one (positive semidefinite, not definite).
  // W M Z then loses rank and the Cholesky of M fails; both are reports, not NaN.
  const Problem p = load_catalogue_problem("chain-4-gravity");
  RandomStates states(p, 31);
  StageData s = states.next();
  const VectorXd u = VectorXd::LinSpaced(4, 1.0, 2.0);
  s.M = u * u.transpose();
  for (const char* name : {"hs-inertia-pinv", "hs-min-torque", "hs-min-torque-range"}) {
    MadeMethod m = make(name, p);
    const Evaluated e = evaluate(*m.method, s);
    EXPECT_EQ(e.result.status, Status::singular) << name;
    EXPECT_NE(e.result.message.find("positive definite"), std::string::npos) << name << ": " << e.result.message;
    EXPECT_TRUE(e.qdd.allFinite() && e.tau.allFinite()) << name;
  }
}

const char* const kMethods[] = {"hs-pinv", "hs-inertia-pinv", "hs-min-torque", "hs-min-torque-range"};

TEST(HsMethods, StretchedArmIsSingular) {
  // q = 0: the arm lies straight along x, so J's first row vanishes and J has rank 1.
  for (const char* problem : {"paper-3r", "chain-4-gravity", "chain-8-gravity"}) {
    const Problem p = load_catalogue_problem(problem);
    const int n = p.robot.dof();
    RobotWorkspace ws(p.robot);
    StageData s(p);
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const VectorXd qd = VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
    evaluate_stage(p, 0.3, 0, VectorXd::Zero(n), qd, ws, s);
    ASSERT_LT(sigma_ratio(s.J), 1e-12);
    for (const char* name : kMethods) {
      MadeMethod m = make(name, p);
      const Evaluated e = evaluate(*m.method, s);
      EXPECT_EQ(e.result.status, Status::singular) << problem << " " << name;
      EXPECT_FALSE(e.result.message.empty()) << problem << " " << name;
      EXPECT_TRUE(e.qdd.allFinite() && e.tau.allFinite()) << problem << " " << name;
    }
  }
}

TEST(HsMethods, NearlyStretchedArmFollowsTheThresholdOption) {
  // q ~ 1e-6: the condition measures are ~1e-6, below the default 1e-3 and above 1e-9.
  for (const char* problem : {"paper-3r", "chain-4-gravity", "chain-8-gravity"}) {
    const Problem p = load_catalogue_problem(problem);
    const int n = p.robot.dof();
    RobotWorkspace ws(p.robot);
    StageData s(p);
    VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = (i % 2 ? -1e-6 : 2e-6);
    evaluate_stage(p, 0.3, 0, q, VectorXd::Zero(n), ws, s);
    const MatrixXd Jd = s.J;
    const Eigen::Matrix2d A = Jd * s.M.inverse() * Jd.transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(A);
    const double inertia_rcond = std::sqrt(eig.eigenvalues()[0] / eig.eigenvalues()[1]);
    for (double measure : {sigma_ratio(Jd), inertia_rcond}) {
      ASSERT_LT(measure, 1e-4) << problem;
      ASSERT_GT(measure, 1e-8) << problem;
    }
    for (const char* name : kMethods) {
      MadeMethod strict = make(name, p);
      const Evaluated e = evaluate(*strict.method, s);
      EXPECT_EQ(e.result.status, Status::singular) << problem << " " << name;
      MadeMethod loose = make(name, p, {{"min_rcond", "1e-9"}});
      EXPECT_EQ(loose.options["min_rcond"], 1e-9);
      const Evaluated f = evaluate(*loose.method, s);
      EXPECT_TRUE(f.result.ok()) << problem << " " << name << ": " << f.result.message;
      EXPECT_TRUE(f.qdd.allFinite() && f.tau.allFinite()) << problem << " " << name;
    }
  }
}

TEST(HsMethods, RegisteredWithTheirThreshold) {
  for (const char* name : kMethods) {
    ASSERT_TRUE(method_registry().contains(name)) << name;
    const MadeMethod m = method_registry().make(name, {});
    EXPECT_EQ(m.options["min_rcond"], 1e-3) << name;
    EXPECT_THROW(method_registry().make(name, {{"min_rcond", "0"}}), OptionError) << name;
    EXPECT_THROW(method_registry().make(name, {{"min_rcond", "1"}}), OptionError) << name;
  }
}

}  // namespace
}  // namespace rrb
