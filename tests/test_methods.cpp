// Behaviour every method promises, parameterised over the registry and the catalogue: a method is
// tested here by registering it. Plus the weighted pseudo-inverse against an independent solve.
#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "bench/run/rollout.hpp"
#include "problems/io/problem_file.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

// Wraps a method and checks every stage: the task rows J q_ddot = b and tau = M q_ddot + h.
class Checked final : public LocalMethod {
 public:
  explicit Checked(LocalMethod& inner) : inner_(inner) {}
  double worst_task = 0.0, worst_dynamics = 0.0;
  int evaluations = 0;
  void reset(const Problem& p) override { inner_.reset(p); }
  StepResult begin_step(const StageData& s, EventLog& e) override { return inner_.begin_step(s, e); }
  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    const StepResult r = inner_.evaluate(s, qdd, tau);
    if (r.ok()) {
      ++evaluations;
      worst_task = std::max(worst_task, (s.J * qdd - s.b).norm() / (1.0 + s.b.norm()));
      worst_dynamics = std::max(worst_dynamics, (s.M * qdd + s.h - tau).norm() / (1.0 + tau.norm()));
    }
    return r;
  }
  nlohmann::json counters() const override { return inner_.counters(); }

 private:
  LocalMethod& inner_;
};

struct Case {
  std::string method, problem;
  bool exact;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.method << " on " << c.problem; }

std::vector<Case> all_cases() {
  std::vector<Case> v;
  for (const auto& m : method_registry().list())
    if (m.kind == MethodKind::local)
      for (const auto& p : catalogue_names()) v.push_back({m.name, p, m.exact_tracking});
  return v;
}

class EveryMethod : public ::testing::TestWithParam<Case> {};

TEST_P(EveryMethod, TracksAsPromisedWithConsistentTorquesAndFiniteResults) {
  const Case c = GetParam();
  Problem p = load_catalogue_problem(c.problem);
  // Ipopt takes milliseconds a stage for the LP that lp-inf-local and nlopt-inf-local solve in
  // microseconds along the whole path (tests/test_inf_local.cpp compares the three): its promises
  // are checked over the first quarter second, which keeps the suite's run short.
  if (c.method == "ipopt-inf-local") p.duration = std::min(p.duration, 0.25);
  MadeMethod m = method_registry().make(c.method, {});
  Checked checked(*m.method);
  checked.reset(p);
  const RunRecord r = rollout(p, checked, {});
  // A run may end early (a singularity, a diverging self-motion): then it says so.
  if (r.status != Status::ok) {
    EXPECT_FALSE(r.message.empty());
  }
  EXPECT_GT(checked.evaluations, 0) << r.message;
  EXPECT_LT(checked.worst_dynamics, 1e-12);
  if (c.exact) {
    EXPECT_LT(checked.worst_task, 1e-9) << r.message;
  }
  for (double v : {r.summary.eps_mean, r.summary.beta_mean, r.summary.tau_norm_peak, r.summary.path_error_max})
    EXPECT_TRUE(std::isfinite(v));
  RecordProperty("run_status", std::string(to_string(r.status)));
  RecordProperty("steps", r.summary.steps);
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryMethod, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           std::string s = i.param.method + "_on_" + i.param.problem;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

TEST(WeightedPinv, SolvesTheStackedSystemOfEquation11) {
  // Independent reference: the same rows built here, solved by SVD.
  const Problem p = load_catalogue_problem("chain-4-gravity");
  const int n = p.robot.dof();
  RobotWorkspace ws(p.robot);
  StageData s(p);
  for (double w : {0.5, 2.0, 10.0}) {
    MadeMethod m = method_registry().make("weighted-pinv", {{"w", std::to_string(w)}});
    m.method->reset(p);
    evaluate_stage(p, 0.4, 0, p.q0 + VectorXd::Constant(n, 0.1), VectorXd::Constant(n, 0.3), ws, s);
    EventLog events;
    ASSERT_TRUE(m.method->begin_step(s, events).ok());  // first step: signs of the minimum-norm torques
    VectorXd qdd(n), tau(n);
    ASSERT_TRUE(m.method->evaluate(s, qdd, tau).ok());
    const MatrixXd Jd = s.J;
    const VectorXd qmn = Jd.completeOrthogonalDecomposition().pseudoInverse() * s.b;
    const VectorXd tmn = s.M * qmn + s.h;
    MatrixXd A(n + 1, n);
    VectorXd rhs(n + 1);
    A.topRows(2) = w * s.J;
    rhs.head(2) = w * s.b;
    for (int i = 0; i + 1 < n; ++i) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
      const double si = tmn[i] < 0 ? -1 : 1, sj = tmn[i + 1] < 0 ? -1 : 1;
      row[i] = si / (si > 0 ? p.robot.planar()->tau_max[i] : -p.robot.planar()->tau_min[i]);
      row[i + 1] = -sj / (sj > 0 ? p.robot.planar()->tau_max[i + 1] : -p.robot.planar()->tau_min[i + 1]);
      A.row(2 + i) = row * s.M;
      rhs[2 + i] = -row.dot(s.h);
    }
    const VectorXd ref = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(rhs);
    EXPECT_LT((qdd - ref).norm(), 1e-10 * (1 + ref.norm())) << "w = " << w;
  }
}

TEST(WeightedPinv, PathErrorFallsAsTheWeightGrows) {
  // Paper Fig. 11. Beta's trend (Fig. 12 says it rises) is reported as found.
  const Problem p = load_catalogue_problem("paper-3r");
  std::vector<double> err, beta;
  for (const char* w : {"0.5", "2", "10"}) {
    MadeMethod m = method_registry().make("weighted-pinv", {{"w", w}});
    m.method->reset(p);
    const RunRecord r = rollout(p, *m.method, {});
    ASSERT_EQ(r.status, Status::ok) << r.message;
    err.push_back(r.summary.path_error_max);
    beta.push_back(r.summary.beta_mean);
    RecordProperty(std::string("beta_mean_w") + w, std::to_string(r.summary.beta_mean));
    RecordProperty(std::string("path_error_max_w") + w, std::to_string(r.summary.path_error_max));
  }
  EXPECT_GT(err[0], err[1]);
  EXPECT_GT(err[1], err[2]);
  std::cout << "weighted-pinv on paper-3r, w = 0.5, 2, 10: path error max " << err[0] << ", " << err[1] << ", "
            << err[2] << " m; beta mean " << beta[0] << ", " << beta[1] << ", " << beta[2] << "\n";
}

}  // namespace
}  // namespace rrb

namespace rrb {
namespace {

double peak_between(const Series& s, double a, double b) {
  double peak = 0;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= a && s.t[k] < b)
      peak = std::max(peak, s.tau_norm.col(static_cast<Eigen::Index>(k)).cwiseAbs().maxCoeff());
  return peak;
}

TEST(HollerbachSuh, MinimumTorqueWhiplashOnTheLongProblem) {
  // Hollerbach and Suh (1987): on long trajectories minimising |tau|^2 develops torques that grow
  // without bound. The others are reported as found (README).
  const Problem p = load_catalogue_problem("long-3r-circles");
  ASSERT_GE(p.duration, 5.0);
  for (const char* name : {"hs-min-torque", "hs-pinv", "hs-inertia-pinv", "hs-min-torque-range"}) {
    MadeMethod m = method_registry().make(name, {});
    m.method->reset(p);
    RolloutOptions o;
    o.record_series = true;
    const RunRecord r = rollout(p, *m.method, o);
    const double early = peak_between(r.series, 0.0, 0.2), all = r.summary.tau_norm_peak;
    ASSERT_GT(early, 0.1) << "the path loads the arm from the start";
    std::cout << name << ": peak |tau'| " << all << " over the run (" << to_string(r.status)
              << " at t = " << r.series.t.back() << " s), " << early << " over the first 0.2 s, ratio " << all / early
              << "\n";
    RecordProperty(std::string(name) + "_peak_ratio", std::to_string(all / early));
    if (std::string(name) == "hs-min-torque") {
      EXPECT_GE(all, 10.0 * early);
    }
  }
}

}  // namespace
}  // namespace rrb
