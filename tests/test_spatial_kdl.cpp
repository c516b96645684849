// The spatial model against KDL (Orocos), on a chain built from the same URDF (tests/kdl_chain.hpp):
// ChainDynParam (M, Coriolis, gravity), ChainIdSolver_RNE (inverse dynamics), ChainJntToJacSolver
// (the tip Jacobian) and ChainJntToJacDotSolver (J_dot q_dot), at 100 random states, to 1e-9
// relative. KDL's Jacobian is of the chain's end frame (here the tip point), in base axes, linear
// rows first; J_dot q_dot in its hybrid representation (base axes, the tip point) is the tip
// point's classical acceleration at q_ddot = 0, as ours. Besides the two arms, a Panda with a
// hand welded to its flange (two fixed joints, masses off the joint axes) checks the merging of
// fixed joints against KDL's own handling of fixed segments.
#include <gtest/gtest.h>

#include <fstream>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <sstream>

#include "kdl_chain.hpp"
#include "spatial_arms.hpp"

namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using rrb::testing::max_abs;
using rrb::testing::random_vector;

std::string read_text(const std::string& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The Panda with a hand: a fixed joint to a massive link, and another fixed joint to a second one.
std::string panda_with_hand() {
  std::string xml = read_text(rrb::testing::kPanda.file);
  const std::string hand = R"(
  <joint name="hand_joint" type="fixed"><parent link="panda_link8"/><child link="hand"/>
    <origin xyz="0.01 0.005 0.02" rpy="0.1 -0.2 -0.785398163397"/></joint>
  <link name="hand"><inertial><origin xyz="-0.01 0.002 0.03" rpy="0.3 0.2 0.1"/><mass value="0.73"/>
    <inertia ixx="0.0021" ixy="0.0001" ixz="-0.0002" iyy="0.0025" iyz="0.00015" izz="0.0017"/></inertial></link>
  <joint name="camera_joint" type="fixed"><parent link="hand"/><child link="camera"/>
    <origin xyz="0.05 0 0.04" rpy="0 0.5 0"/></joint>
  <link name="camera"><inertial><origin xyz="0 0.01 0" rpy="0 0 0"/><mass value="0.2"/>
    <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0004"/></inertial></link>
</robot>)";
  xml.replace(xml.rfind("</robot>"), 8, hand);
  return xml;
}

// The Panda with joint frames that are not signed permutations (general rpy, two tilted axes),
// for the dense path of every product with E; its other joints keep the permutation path.
std::string panda_tilted() {
  std::string xml = read_text(rrb::testing::kPanda.file);
  const auto replace_first = [&](const std::string& from, const std::string& to, std::size_t after) {
    const std::size_t at = xml.find(from, after);
    xml.replace(at, from.size(), to);
    return at;
  };
  std::size_t at = replace_first("rpy=\"-1.5707963267948966 0 0\"", "rpy=\"-1.4 0.2 -0.1\"", 0);
  at = replace_first("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0.3 -0.2 0.9\"/>", at);
  at = replace_first("rpy=\"1.5707963267948966 0 0\"", "rpy=\"1.6 -0.3 0.25\"", at);
  replace_first("<axis xyz=\"0 0 1\"/>", "<axis xyz=\"0 1 0\"/>", at);
  return xml;
}

struct Case {
  std::string name, xml, base, tip;
};

class SpatialVsKdl : public ::testing::TestWithParam<Case> {};

TEST_P(SpatialVsKdl, DynamicsAndJacobiansAgree) {
  const Case& k = GetParam();
  const Vector3d offset(0.02, -0.03, 0.12);
  const rrb::SpatialChain c = rrb::parse_urdf_chain(k.xml, k.name, k.base, k.tip, offset, rrb::testing::kGravity);
  const int n = c.dof();
  const KDL::Chain chain = rrb::testing::kdl_chain(k.xml, k.base, k.tip, offset);
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), n);
  const KDL::Vector g(rrb::testing::kGravity.x(), rrb::testing::kGravity.y(), rrb::testing::kGravity.z());
  KDL::ChainDynParam dyn(chain, g);
  KDL::ChainIdSolver_RNE rne(chain, g);
  KDL::ChainJntToJacSolver jac(chain);
  KDL::ChainJntToJacDotSolver jacdot(chain);
  jacdot.setHybridRepresentation();

  rrb::SpatialWorkspace ws(c);
  rrb::SpatialStage st(n);
  VectorXd tau(n);
  MatrixXd Mb(n, n);
  const auto un = static_cast<unsigned>(n);
  KDL::JntArray q(un), qd(un), qdd(un), cor(un), grav(un), tk(un);
  KDL::JntSpaceInertiaMatrix Mk(un);
  KDL::Jacobian Jk(un);
  KDL::Twist jdqd;
  KDL::Wrenches fext(chain.getNrOfSegments(), KDL::Wrench::Zero());
  std::mt19937 rng(401);
  for (int s = 0; s < 100; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    q.data = random_vector(rng, n, -2.8, 2.8);
    qd.data = random_vector(rng, n, -2.0, 2.0);
    qdd.data = random_vector(rng, n, -5.0, 5.0);
    rrb::evaluate_stage(c, q.data, qd.data, ws, st);
    ASSERT_EQ(dyn.JntToMass(q, Mk), 0);
    ASSERT_EQ(dyn.JntToCoriolis(q, qd, cor), 0);
    ASSERT_EQ(dyn.JntToGravity(q, grav), 0);
    ASSERT_EQ(jac.JntToJac(q, Jk), 0);
    ASSERT_EQ(jacdot.JntToJacDot(KDL::JntArrayVel(q, qd), jdqd), 0);
    ASSERT_EQ(rne.CartToJnt(q, qd, qdd, fext, tk), 0);
    rrb::inverse_dynamics(c, q.data, qd.data, qdd.data, ws, tau);

    const MatrixXd M = Mk.data;
    const VectorXd h = cor.data + grav.data;
    EXPECT_LE(max_abs(st.M - M), 1e-9 * max_abs(M)) << "ours\n" << st.M << "\nKDL\n" << M;
    rrb::mass_matrix(c, q.data, ws, Mb);
    EXPECT_LE(max_abs(Mb - M), 1e-9 * max_abs(M)) << "ours\n" << Mb << "\nKDL\n" << M;
    EXPECT_LE(max_abs(st.h - h), 1e-9 * max_abs(h)) << "ours " << st.h.transpose() << "\nKDL  " << h.transpose();
    EXPECT_LE(max_abs(tau - tk.data), 1e-9 * max_abs(tk.data));
    EXPECT_LE(max_abs(st.J - Jk.data), 1e-9 * max_abs(Jk.data)) << "ours\n" << st.J << "\nKDL\n" << Jk.data;
    rrb::Vector6d a;
    a << jdqd.vel.x(), jdqd.vel.y(), jdqd.vel.z(), jdqd.rot.x(), jdqd.rot.y(), jdqd.rot.z();
    EXPECT_LE(max_abs(st.Jdqd - a), 1e-9 * max_abs(a)) << "ours " << st.Jdqd.transpose() << "\nKDL  " << a.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, SpatialVsKdl,
                         ::testing::Values(Case{"panda", read_text(rrb::testing::kPanda.file), "panda_link0",
                                                "panda_link8"},
                                           Case{"iiwa14", read_text(rrb::testing::kIiwa.file), "base", "iiwa_link_ee"},
                                           Case{"panda_with_hand", panda_with_hand(), "panda_link0", "camera"},
                                           Case{"panda_tilted", panda_tilted(), "panda_link0", "panda_link8"}),
                         [](const auto& arm) { return arm.param.name; });

}  // namespace
