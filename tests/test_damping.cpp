// Null-space damping (option `damping`, solvers/kernels/null_space_damping.hpp) in every method that
// has it, against references that share no code with the methods: the task rows from a Jacobian and
// J_dot q_dot written out here for the planar chain, the projectors from dense formulas (Eigen's
// complete orthogonal decomposition for J^+, LU inverses for the weighted ones), and a rollout on
// which an undamped local method diverges.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "bench/run/rollout.hpp"
#include "problems/io/problem_file.hpp"
#include "random_states.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb {
namespace {

using rrb::testing::RandomStates;

// The metric whose projector N = I - W^-1 J^T (J W^-1 J^T)^-1 J each method damps with (docs/methods.md).
enum class Metric { euclidean, inertia };

struct Damped {
  std::string method;
  Metric metric;
};

const std::vector<Damped> kDamped = {
    {"hs-pinv", Metric::euclidean},         {"hs-inertia-pinv", Metric::inertia},
    {"nk-inv-inertia", Metric::inertia},    {"hs-min-torque", Metric::inertia},
    {"hs-min-torque-range", Metric::inertia}, {"lp-inf-local", Metric::inertia},
    {"ipopt-inf-local", Metric::inertia},   {"nlopt-inf-local", Metric::inertia},
    {"tma", Metric::inertia}};

void PrintTo(const Damped& d, std::ostream* os) { *os << d.method; }

bool has_damping_option(const MethodInfo& info) {
  return std::any_of(info.options.begin(), info.options.end(), [](const OptionDoc& o) { return o.name == "damping"; });
}

// The planar task written out: phi_i = q_0 + ... + q_i, x = sum_i l_i (cos phi_i, sin phi_i), so
// column j of J is sum_(i >= j) l_i (-sin phi_i, cos phi_i) and J_dot q_dot = -sum_i l_i (cos phi_i,
// sin phi_i) phi_dot_i^2.
struct PlanarTask {
  MatrixXd J;
  VectorXd b;
};
PlanarTask planar_task(const Problem& p, const StageData& s) {
  const PlanarChain& c = *p.robot.planar();
  const int n = c.dof();
  PlanarTask t{MatrixXd::Zero(2, n), VectorXd::Zero(2)};
  double phi = 0, phid = 0;
  Eigen::Vector2d jdqd = Eigen::Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    phi += s.q[i];
    phid += s.qd[i];
    const double l = c.links[static_cast<std::size_t>(i)].length;
    for (int j = 0; j <= i; ++j) t.J.col(j) += l * Eigen::Vector2d(-std::sin(phi), std::cos(phi));
    jdqd -= l * phid * phid * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  }
  t.b = p.path->eval(s.t, s.piece).xdd - jdqd;
  return t;
}

// N = I - W^-1 J^T (J W^-1 J^T)^-1 J for the method's metric, by dense formulas.
// Euclidean: I - J^+ J with Eigen's J^+; inertia: I - M^-1 J^T (J M^-1 J^T)^-1 J by LU inverses.
MatrixXd reference_projector(const StageData& s, const MatrixXd& J, Metric metric) {
  const int n = static_cast<int>(J.cols());
  const MatrixXd I = MatrixXd::Identity(n, n);
  if (metric == Metric::euclidean) return I - J.completeOrthogonalDecomposition().pseudoInverse() * J;
  const MatrixXd Mi = s.M.fullPivLu().inverse();
  return I - Mi * J.transpose() * (J * Mi * J.transpose()).fullPivLu().inverse() * J;
}

struct Out {
  StepResult result;
  VectorXd qdd, tau;
};
// begin_step, then evaluate, as the rollout's first stage of a step.
Out step(LocalMethod& m, const StageData& s) {
  const auto n = s.M.rows();
  Out o{{}, VectorXd::Zero(n), VectorXd::Zero(n)};
  EventLog events;
  o.result = m.begin_step(s, events);
  if (o.result.ok()) o.result = m.evaluate(s, o.qdd, o.tau);
  return o;
}

class Damping : public ::testing::TestWithParam<Damped> {};

// At random states of three planar problems, three instances fed the same states: the default, with
// damping=0 written out, and with damping=k. The first two agree to the bit; the damped one tracks
// to rounding on the task written out here, and differs from the undamped one by exactly -k N q_dot
// with the dense N of the method's metric.
TEST_P(Damping, IsTheProjectedTermAndKeepsTheTaskExact) {
  const Damped d = GetParam();
  const double k = 1.7;
  for (const char* problem : {"paper-3r", "chain-4-gravity", "chain-8-gravity"}) {
    const Problem p = load_catalogue_problem(problem);
    MadeMethod plain = method_registry().make(d.method, {});
    MadeMethod zero = method_registry().make(d.method, {{"damping", "0"}});
    MadeMethod damped = method_registry().make(d.method, {{"damping", "1.7"}});
    ASSERT_EQ(zero.options.at("damping"), 0.0);
    ASSERT_EQ(damped.options.at("damping"), k);
    for (MadeMethod* m : {&plain, &zero, &damped}) m->method->reset(p);
    RandomStates states(p, 23);
    int checked = 0;
    double worst_task = 0, worst_term = 0;
    for (int trial = 0; trial < 12; ++trial) {
      const StageData& s = states.next();
      const Out a = step(*plain.method, s), z = step(*zero.method, s), b = step(*damped.method, s);
      ASSERT_EQ(a.result.ok(), z.result.ok()) << problem;
      ASSERT_EQ(a.result.ok(), b.result.ok()) << problem << ": " << a.result.message << " / " << b.result.message;
      if (!a.result.ok()) continue;  // e.g. TMA's modification loop at a random state: reported alike
      ++checked;
      // damping=0 is the published method, bit for bit.
      EXPECT_TRUE(z.qdd == a.qdd) << problem << " trial " << trial;
      EXPECT_TRUE(z.tau == a.tau) << problem << " trial " << trial;

      const PlanarTask t = planar_task(p, s);
      const double task = (t.J * b.qdd - t.b).norm() / (1 + t.b.norm() + t.J.norm() * b.qdd.norm());
      EXPECT_LT(task, 1e-12) << problem << " trial " << trial;
      worst_task = std::max(worst_task, task);
      EXPECT_LT((b.tau - (s.M * b.qdd + s.h)).norm(), 1e-12 * (1 + b.tau.norm()));

      const VectorXd term = b.qdd - a.qdd;
      EXPECT_LT((t.J * term).norm(), 1e-12 * (1 + t.J.norm() * (a.qdd.norm() + term.norm())))
          << problem << ": the damping term leaves the null space";
      const VectorXd ref = -k * reference_projector(s, t.J, d.metric) * s.qd;
      ASSERT_GT(ref.norm(), 1e-3) << "a state with a self-motion to damp";
      const double err = (term - ref).norm() / (1 + a.qdd.norm() + ref.norm());
      EXPECT_LT(err, 1e-10) << problem << " trial " << trial << ": term " << term.transpose() << ", reference "
                            << ref.transpose();
      worst_term = std::max(worst_term, err);
    }
    EXPECT_GE(checked, 6) << problem;
    std::cout << d.method << " on " << problem << ": " << checked << " states, worst task residual "
              << format_number(worst_task) << ", worst |term - reference| (relative) " << format_number(worst_term)
              << "\n";
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, Damping, ::testing::ValuesIn(kDamped),
                         [](const ::testing::TestParamInfo<Damped>& i) {
                           std::string s = i.param.method;
                           for (char& ch : s)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return s;
                         });

// Whiplash and its remedy: on these two problems the undamped method's self-motion diverges (the
// rollout stops it once the peak |tau'| passes 1e6), and the damped one finishes with a lower peak.
struct Whiplash {
  std::string method, problem, k;
};
TEST(DampingBehaviour, StopsTheWhiplashOfAnUndampedMethod) {
  for (const Whiplash& w : {Whiplash{"hs-min-torque", "long-3r-circles", "2"},
                            Whiplash{"hs-inertia-pinv", "chain-8-gravity", "2"}}) {
    const Problem p = load_catalogue_problem(w.problem);
    RunRecord runs[2];
    for (int damped = 0; damped < 2; ++damped) {
      MadeMethod m = method_registry().make(w.method, damped ? OptionText{{"damping", w.k}} : OptionText{});
      m.method->reset(p);
      runs[damped] = rollout(p, *m.method, {});
      std::cout << w.method << " damping=" << (damped ? w.k : "0") << " on " << w.problem << ": "
                << to_string(runs[damped].status) << " after " << runs[damped].summary.steps << " steps, peak |tau'| "
                << format_number(runs[damped].summary.tau_norm_peak) << ", mean beta "
                << format_number(runs[damped].summary.beta_mean) << "\n";
    }
    EXPECT_EQ(runs[0].status, Status::diverged) << w.method << " on " << w.problem << ": no whiplash to damp";
    EXPECT_EQ(runs[1].status, Status::ok) << w.method << " damped on " << w.problem << ": " << runs[1].message;
    EXPECT_LT(runs[1].summary.tau_norm_peak, runs[0].summary.tau_norm_peak);
  }
}

// The option is where the documentation says, and only there: every local method with a self-motion
// has it, weighted-pinv (not exactly tracking) and the whole-path methods do not. A method added later
// makes this fail until it is placed on one side.
TEST(DampingOption, DeclaredByTheMethodsWithASelfMotion) {
  for (const MethodInfo& info : method_registry().list()) {
    const bool listed =
        std::any_of(kDamped.begin(), kDamped.end(), [&](const Damped& d) { return d.method == info.name; });
    EXPECT_EQ(has_damping_option(info), listed) << info.name;
    if (!listed) {
      EXPECT_TRUE(info.name == "weighted-pinv" || info.name == "ipopt-inf-global" || info.name == "ipopt-l2-global")
          << info.name;
    }
  }
  EXPECT_THROW(method_registry().make("hs-pinv", {{"damping", "-1"}}), OptionError);
  EXPECT_THROW(method_registry().make("tma", {{"damping", "inf"}}), OptionError);
}

}  // namespace
}  // namespace rrb
