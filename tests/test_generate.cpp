// Generated chains (problems/generate.hpp): the file loads (the loader checks the start on the
// path), the arm is as described, checked against formulas written out here rather than the model,
// the path stays inside the reach, and hs-pinv tracks it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "bench/run/rollout.hpp"
#include "problems/io/generate.hpp"
#include "problems/io/problem_file.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

// Tip position by the plain sum of link vectors, phi_i = q_0 + ... + q_i.
Vector2d tip(const PlanarChain& c, const VectorXd& q) {
  Vector2d x = Vector2d::Zero();
  double phi = 0.0;
  for (int i = 0; i < c.dof(); ++i) {
    phi += q[i];
    x += c.links[i].length * Vector2d(std::cos(phi), std::sin(phi));
  }
  return x;
}

// Static torque joint i must supply against gravity g = (0, -g0): sum over links k >= i of
// m_k g0 (x of k's centre of mass - x of joint i).
VectorXd static_torque(const PlanarChain& c, const VectorXd& q) {
  const int n = c.dof();
  std::vector<double> xj(static_cast<std::size_t>(n + 1), 0.0), xc(static_cast<std::size_t>(n), 0.0);
  double phi = 0.0;
  for (int i = 0; i < n; ++i) {
    phi += q[i];
    const auto k = static_cast<std::size_t>(i);
    xc[k] = xj[k] + c.links[i].com * std::cos(phi);
    xj[k + 1] = xj[k] + c.links[i].length * std::cos(phi);
  }
  const double g0 = -c.gravity.y();
  VectorXd tau = VectorXd::Zero(n);
  for (int i = 0; i < n; ++i)
    for (int k = i; k < n; ++k)
      tau[i] += c.links[k].mass * g0 * (xc[static_cast<std::size_t>(k)] - xj[static_cast<std::size_t>(i)]);
  return tau;
}

class Generated : public ::testing::TestWithParam<int> {};

TEST_P(Generated, LoadsWithTheDescribedArmAndStartOnThePath) {
  const int n = GetParam();
  const Problem p = generate_chain(n);  // throws an InputError if the loader refuses it
  EXPECT_EQ(p.name, "chain-" + std::to_string(n) + "-gen");
  ASSERT_EQ(p.robot.dof(), n);
  EXPECT_EQ(p.robot.planar()->gravity, Vector2d(0.0, -9.81));
  double reach = 0.0, mass = 0.0;
  for (int i = 0; i < n; ++i) {
    const Link& l = p.robot.planar()->links[i];
    reach += l.length;
    mass += l.mass;
    EXPECT_DOUBLE_EQ(l.com, 0.5 * l.length);
    EXPECT_NEAR(l.inertia, l.mass * l.length * l.length / 12.0, 1e-15);
    if (i > 0) {  // tapering towards the tip
      const Link& prev = p.robot.planar()->links[i - 1];
      EXPECT_LT(l.length, prev.length);
      EXPECT_LT(l.mass, prev.mass);
      EXPECT_LT(l.inertia, prev.inertia);
    }
  }
  EXPECT_NEAR(reach, 2.0, 1e-12);
  EXPECT_NEAR(mass, 10.0, 1e-12);
  EXPECT_NEAR(p.robot.planar()->links[n - 1].length / p.robot.planar()->links[0].length, 0.5, 1e-12);

  // Start exactly on the path and at rest, as is the path.
  const PathPoint start = p.path->eval(0.0);
  EXPECT_LT((tip(*p.robot.planar(), p.q0) - start.x).norm(), 1e-12);
  EXPECT_EQ(p.qd0, VectorXd::Zero(n));
  EXPECT_LT(start.xd.norm(), 1e-15);

  // Limits 1.5 times the static torque at the start (rounded to 3 digits), and the end of the path
  // is its start (one revolution).
  const VectorXd g = static_torque(*p.robot.planar(), p.q0);
  for (int i = 0; i < n; ++i) {
    EXPECT_GT(g[i], 0.0) << "joint " << i;  // the curl holds every joint on the same side
    EXPECT_NEAR(p.robot.planar()->tau_max[i] / (1.5 * g[i]), 1.0, 5e-3) << "joint " << i;
    EXPECT_EQ(p.robot.planar()->tau_min[i], -p.robot.planar()->tau_max[i]);
  }
  EXPECT_LT((p.path->eval(p.duration).x - start.x).norm(), 1e-12);

  // The file survives a round trip through text unchanged (rrbench writes it out).
  const nlohmann::json j = generate_chain_json(n);
  const Problem again = parse_problem(nlohmann::json::parse(j.dump()), "again.json");
  EXPECT_EQ(again.sha256, p.sha256);
  EXPECT_EQ(again.q0, p.q0);
}

TEST_P(Generated, EveryNodeOfThePathIsWellInsideTheReach) {
  const Problem p = generate_chain(GetParam());
  double reach = 0.0, longest = 0.0;
  for (const Link& l : p.robot.planar()->links) {
    reach += l.length;
    longest = std::max(longest, l.length);
  }
  const double margin = 0.1 * reach, r_min = std::max(0.0, 2.0 * longest - reach);
  const std::vector<double> nodes = rollout_nodes(p);
  ASSERT_EQ(nodes.size(), 3001u);
  for (double t : nodes) {
    const double r = p.path->eval(t).x.norm();
    ASSERT_LT(r, reach - margin) << "t = " << t;
    ASSERT_GT(r, r_min + margin) << "t = " << t;
  }
}

TEST_P(Generated, HsPinvTracksThePath) {
  const Problem p = generate_chain(GetParam());
  MadeMethod m = method_registry().make("hs-pinv", {});
  m.method->reset(p);
  RolloutOptions o;
  o.record_series = true;
  const RunRecord r = rollout(p, *m.method, o);
  ASSERT_EQ(r.status, Status::ok) << r.message;
  EXPECT_EQ(r.summary.steps, 3000);
  EXPECT_LT(r.summary.path_error_max, 1e-8);
  // The same error measured here: the tip by the plain sum against the path.
  double worst = 0.0;
  for (std::size_t k = 0; k < r.series.t.size(); ++k) {
    const VectorXd q = r.series.q.col(static_cast<Eigen::Index>(k));
    worst = std::max(worst, (tip(*p.robot.planar(), q) - p.path->eval(r.series.t[k]).x).norm());
  }
  EXPECT_LT(worst, 1e-8);
  EXPECT_NEAR(worst, r.summary.path_error_max, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Sizes, Generated, ::testing::Values(3, 4, 8, 16, 32),
                         [](const ::testing::TestParamInfo<int>& i) {
                           std::string name = "n";
                           name += std::to_string(i.param);
                           return name;
                         });

TEST(Generate, RefusesSizesOutsideItsRange) {
  EXPECT_THROW(generate_chain_json(2), std::invalid_argument);
  EXPECT_THROW(generate_chain_json(65), std::invalid_argument);
  EXPECT_NO_THROW(generate_chain(64));
}

}  // namespace
}  // namespace rrb
