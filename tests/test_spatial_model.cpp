// Invariants of the spatial model (problems/model/spatial_chain.hpp) on the Panda and the iiwa:
// the Jacobian against central differences of forward kinematics, J_dot q_dot against central
// differences of J along q_dot, M symmetric positive definite and consistent with Newton-Euler,
// the power balance dE/dt = q_dot^T tau with gravity; a planar 3R chain written as URDF against the
// planar model (problems/planar_chain.hpp); both Newton-Euler templates (world and body
// coordinates) on dual numbers against central differences.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "problems/model/dual.hpp"
#include "problems/model/planar_chain.hpp"
#include "problems/model/spatial_templates.hpp"
#include "spatial_arms.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using rrb::Matrix6Xd;
using rrb::SpatialChain;
using rrb::SpatialWorkspace;
using rrb::Vector6d;
using rrb::testing::max_abs;
using rrb::testing::random_vector;

const Vector3d kTipOffset(0.03, -0.02, 0.11);

class SpatialInvariants : public ::testing::TestWithParam<rrb::testing::Arm> {
 protected:
  SpatialChain c = rrb::testing::load_arm(GetParam(), kTipOffset);
};

// Angular velocity from a rotation's central difference: [w]x = R_dot R^T.
Vector3d angular_from(const Matrix3d& Rp, const Matrix3d& Rm, const Matrix3d& R, double step) {
  const Matrix3d W = (Rp - Rm) / (2.0 * step) * R.transpose();
  return 0.5 * Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}

TEST_P(SpatialInvariants, JacobianMatchesFiniteDifferencesOfKinematics) {
  const int n = c.dof();
  SpatialWorkspace ws(c);
  std::mt19937 rng(101);
  Matrix6Xd J(6, n), Jfd(6, n);
  for (int s = 0; s < 20; ++s) {
    const VectorXd q = random_vector(rng, n, -2.5, 2.5);
    Vector3d x;
    Matrix3d R;
    rrb::spatial_jacobian(c, q, ws, J, &x, &R);
    const double step = 1e-6;
    for (int j = 0; j < n; ++j) {
      VectorXd qp = q, qm = q;
      qp[j] += step;
      qm[j] -= step;
      Vector3d xp, xm;
      Matrix3d Rp, Rm;
      rrb::tip_pose(c, qp, ws, xp, Rp);
      rrb::tip_pose(c, qm, ws, xm, Rm);
      Jfd.col(j).head<3>() = (xp - xm) / (2.0 * step);
      Jfd.col(j).tail<3>() = angular_from(Rp, Rm, R, step);
    }
    EXPECT_LE(max_abs(J - Jfd), 1e-8 * max_abs(J)) << "state " << s << "\n" << J << "\n" << Jfd;
    // The rotation is orthonormal.
    EXPECT_LE(max_abs(R * R.transpose() - Matrix3d::Identity()), 1e-14);
  }
}

TEST_P(SpatialInvariants, JdotQdotMatchesFiniteDifferencesOfJAlongQdot) {
  const int n = c.dof();
  SpatialWorkspace ws(c);
  std::mt19937 rng(102);
  Matrix6Xd Jp(6, n), Jm(6, n);
  for (int s = 0; s < 20; ++s) {
    const VectorXd q = random_vector(rng, n, -2.5, 2.5);
    const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
    const Vector6d a = rrb::jacobian_dot_times_qd(c, q, qd, ws);
    const double step = 1e-6;
    rrb::spatial_jacobian(c, q + step * qd, ws, Jp);
    rrb::spatial_jacobian(c, q - step * qd, ws, Jm);
    const Vector6d fd = (Jp - Jm) * qd / (2.0 * step);
    EXPECT_LE(max_abs(a - fd), 1e-7 * std::max(1.0, max_abs(a))) << "state " << s << "\n"
                                                                 << a.transpose() << "\n"
                                                                 << fd.transpose();
  }
}

TEST_P(SpatialInvariants, MassMatrixIsSymmetricPositiveDefiniteAndMatchesNewtonEuler) {
  const int n = c.dof();
  SpatialWorkspace ws(c);
  std::mt19937 rng(103);
  MatrixXd M(n, n);
  VectorXd h(n), tau(n);
  for (int s = 0; s < 20; ++s) {
    const VectorXd q = random_vector(rng, n, -2.5, 2.5);
    const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
    const VectorXd qdd = random_vector(rng, n, -5.0, 5.0);
    rrb::mass_matrix(c, q, ws, M);
    EXPECT_LE(max_abs(M - M.transpose()), 0.0);
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // CRBA and Newton-Euler are separate algorithms: tau(qdd) - h = M qdd.
    rrb::bias_forces(c, q, qd, ws, h);
    rrb::inverse_dynamics(c, q, qd, qdd, ws, tau);
    EXPECT_LE(max_abs(tau - h - M * qdd), 1e-12 * max_abs(tau)) << "state " << s;
    // Kinetic energy from body velocities equals 1/2 qd^T M qd.
    const double T = rrb::kinetic_energy(c, q, qd, ws);
    EXPECT_NEAR(T, 0.5 * qd.dot(M * qd), 1e-12 * T);
  }
}

TEST_P(SpatialInvariants, PowerBalanceWithGravity) {
  // Along q(t) = q + t qd + t^2/2 qdd, with tau the inverse dynamics at t = 0:
  // d/dt (T + V) = qd . tau (no other force works on the chain).
  const int n = c.dof();
  SpatialWorkspace ws(c);
  std::mt19937 rng(104);
  VectorXd tau(n);
  const auto energy = [&](const VectorXd& q, const VectorXd& qd) {
    return rrb::kinetic_energy(c, q, qd, ws) + rrb::potential_energy(c, q, ws);
  };
  for (int s = 0; s < 20; ++s) {
    const VectorXd q = random_vector(rng, n, -2.5, 2.5);
    const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
    const VectorXd qdd = random_vector(rng, n, -5.0, 5.0);
    rrb::inverse_dynamics(c, q, qd, qdd, ws, tau);
    const double dt = 1e-5;
    const double ep = energy(q + dt * qd + 0.5 * dt * dt * qdd, qd + dt * qdd);
    const double em = energy(q - dt * qd + 0.5 * dt * dt * qdd, qd - dt * qdd);
    const double power = qd.dot(tau);
    EXPECT_NEAR((ep - em) / (2.0 * dt), power, 1e-6 * std::max(1.0, std::abs(power))) << "state " << s;
  }
}

TEST_P(SpatialInvariants, NewtonEulerTemplateOnDualsMatchesFiniteDifferences) {
  using rrb::Dual;
  using VectorXdual = Eigen::Matrix<Dual, Eigen::Dynamic, 1>;
  const int n = c.dof();
  SpatialWorkspace ws(c);
  rrb::SpatialWorkspaceT<Dual> wd(c);
  std::mt19937 rng(105);
  VectorXd tp(n), tm(n);
  for (int s = 0; s < 5; ++s) {
    const VectorXd q = random_vector(rng, n, -2.5, 2.5);
    const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
    const VectorXd qdd = random_vector(rng, n, -5.0, 5.0);
    for (int wrt = 0; wrt < 2; ++wrt) {  // 0: d/dq, 1: d/dqd
      for (int j = 0; j < n; ++j) {
        VectorXdual Q = q.cast<Dual>(), QD = qd.cast<Dual>(), QDD = qdd.cast<Dual>(), T(n), Tb(n);
        (wrt == 0 ? Q : QD)[j].d = 1.0;
        rrb::spatial_rnea(c, Q, QD, QDD, wd, T);         // world coordinates
        rrb::spatial_rnea_body(c, Q, QD, &QDD, wd, Tb);  // body coordinates (the fast path)
        const double step = 1e-6;
        VectorXd qp = q, qm = q, qdp = qd, qdm = qd;
        if (wrt == 0) {
          qp[j] += step;
          qm[j] -= step;
        } else {
          qdp[j] += step;
          qdm[j] -= step;
        }
        rrb::inverse_dynamics(c, qp, qdp, qdd, ws, tp);
        rrb::inverse_dynamics(c, qm, qdm, qdd, ws, tm);
        const VectorXd fd = (tp - tm) / (2.0 * step);
        VectorXd ad(n), adb(n), value(n);
        for (int i = 0; i < n; ++i) {
          ad[i] = T[i].d;
          adb[i] = Tb[i].d;
          value[i] = T[i].v;
        }
        EXPECT_LE(max_abs(ad - fd), 1e-6 * std::max(1.0, max_abs(fd)))
            << (wrt == 0 ? "d tau/d q_" : "d tau/d qd_") << j << "\n"
            << ad.transpose() << "\n"
            << fd.transpose();
        EXPECT_LE(max_abs(adb - fd), 1e-6 * std::max(1.0, max_abs(fd)))
            << (wrt == 0 ? "body d tau/d q_" : "body d tau/d qd_") << j << "\n"
            << adb.transpose() << "\n"
            << fd.transpose();
        // The dual's value part is the double result.
        rrb::inverse_dynamics(c, q, qd, qdd, ws, tp);
        EXPECT_LE(max_abs(value - tp), 1e-12 * max_abs(tp));
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, SpatialInvariants, ::testing::Values(rrb::testing::kPanda, rrb::testing::kIiwa),
                         [](const auto& arm) { return arm.param.name; });

TEST(SpatialArms, LimitsAndNamesAreRead) {
  const SpatialChain p = rrb::testing::load_arm(rrb::testing::kPanda);
  ASSERT_EQ(p.dof(), 7);
  EXPECT_EQ(p.joint_names.front(), "panda_joint1");
  EXPECT_EQ(p.joint_names.back(), "panda_joint7");
  EXPECT_DOUBLE_EQ(p.tau_max[0], 87.0);
  EXPECT_DOUBLE_EQ(p.tau_max[6], 12.0);
  EXPECT_DOUBLE_EQ(p.tau_min[4], -12.0);
  EXPECT_DOUBLE_EQ(p.q_min[3], -3.0718);
  EXPECT_DOUBLE_EQ(p.q_max[5], 3.7525);
  const SpatialChain k = rrb::testing::load_arm(rrb::testing::kIiwa);
  ASSERT_EQ(k.dof(), 7);
  EXPECT_EQ(k.joint_names[2], "iiwa_joint_3");
  EXPECT_DOUBLE_EQ(k.tau_max[2], 176.0);
  EXPECT_DOUBLE_EQ(k.q_max[6], 3.05432619099);
}

// ---- a planar 3R chain as URDF against the planar model ----------------------------------------

// Joint i+1 at the distal end of link i (x axis along the link), every joint about z; the URDF's
// inertia about x and y only has to make a valid body, it does not enter planar motion about z.
std::string planar_urdf(const rrb::PlanarChain& p) {
  std::ostringstream x;
  x << std::setprecision(17) << "<robot name=\"planar\">\n<link name=\"base\"/>\n";
  for (int i = 0; i < p.dof(); ++i) {
    const rrb::Link& L = p.links[static_cast<std::size_t>(i)];
    const double at = i == 0 ? 0.0 : p.links[static_cast<std::size_t>(i - 1)].length;
    x << "<joint name=\"q" << i << "\" type=\"continuous\"><parent link=\"";
    if (i == 0)
      x << "base";
    else
      x << 'l' << i - 1;
    x << "\"/><child link=\"l" << i << "\"/><origin xyz=\"" << at
      << " 0 0\"/><axis xyz=\"0 0 1\"/><limit effort=\"50\" velocity=\"1\"/></joint>\n"
      << "<link name=\"l" << i << "\"><inertial><origin xyz=\"" << L.com << " 0 0\"/><mass value=\"" << L.mass
      << "\"/><inertia ixx=\"" << 0.6 * L.inertia << "\" iyy=\"" << 0.7 * L.inertia << "\" izz=\"" << L.inertia
      << "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n";
  }
  x << "</robot>\n";
  return x.str();
}

TEST(SpatialPlanar, ThreeLinkChainMatchesThePlanarModel) {
  rrb::PlanarChain p;
  p.links = {{1.3, 0.9, 0.4, 0.11}, {0.8, 0.7, 0.3, 0.05}, {0.6, 0.5, 0.2, 0.02}};
  p.gravity = Eigen::Vector2d(1.2, -9.3);
  p.tau_max = VectorXd::Constant(3, 50.0);
  p.tau_min = -p.tau_max;
  const SpatialChain c =
      rrb::parse_urdf_chain(planar_urdf(p), "planar.urdf", "base", "l2", Vector3d(p.links[2].length, 0.0, 0.0),
                            Vector3d(p.gravity.x(), p.gravity.y(), 0.0));
  ASSERT_EQ(c.dof(), 3);
  EXPECT_TRUE(std::isinf(c.q_max[0]));
  rrb::ChainWorkspace pw(p);
  SpatialWorkspace ws(c);
  std::mt19937 rng(106);
  MatrixXd M(3, 3), Mp(3, 3);
  VectorXd h(3), hp(3);
  Matrix6Xd J(6, 3);
  rrb::Matrix2Xd Jp(2, 3);
  for (int s = 0; s < 20; ++s) {
    const VectorXd q = random_vector(rng, 3, -3.0, 3.0);
    const VectorXd qd = random_vector(rng, 3, -2.0, 2.0);
    rrb::mass_matrix(c, q, ws, M);
    rrb::mass_matrix(p, q, pw, Mp);
    EXPECT_LE(max_abs(M - Mp), 1e-12 * max_abs(Mp)) << M << "\n" << Mp;
    rrb::bias_forces(c, q, qd, ws, h);
    rrb::bias_forces(p, q, qd, pw, hp);
    EXPECT_LE(max_abs(h - hp), 1e-12 * max_abs(hp)) << h.transpose() << "\n" << hp.transpose();
    rrb::spatial_jacobian(c, q, ws, J);
    rrb::jacobian(p, q, pw, Jp);
    EXPECT_LE(max_abs(J.topRows(2) - Jp), 1e-12 * max_abs(Jp));
    EXPECT_LE(max_abs(J.row(2)), 1e-15);
    const Vector6d a = rrb::jacobian_dot_times_qd(c, q, qd, ws);
    const Eigen::Vector2d ap = rrb::jacobian_dot_times_qd(p, q, qd, pw);
    EXPECT_LE(max_abs(a.head<2>() - ap), 1e-12 * max_abs(ap));
  }
}

}  // namespace

namespace {

// The one-pass calls give what the separate calls give.
TEST(SpatialStage, OnePassCallsEqualTheSeparateCalls) {
  const SpatialChain c = rrb::testing::load_arm(rrb::testing::kPanda, kTipOffset);
  const int n = c.dof();
  SpatialWorkspace ws(c);
  rrb::SpatialStage st(n);
  std::mt19937 rng(107);
  const VectorXd q = random_vector(rng, n, -2.5, 2.5), qd = random_vector(rng, n, -2.0, 2.0);
  rrb::evaluate_stage(c, q, qd, ws, st);
  MatrixXd M(n, n);
  VectorXd h(n);
  Matrix6Xd J(6, n), J2(6, n);
  Vector3d x;
  Matrix3d R;
  rrb::mass_matrix(c, q, ws, M);
  rrb::bias_forces(c, q, qd, ws, h);
  rrb::spatial_jacobian(c, q, ws, J, &x, &R);
  const Vector6d a = rrb::jacobian_dot_times_qd(c, q, qd, ws);
  Vector6d a2;
  rrb::jacobian_with_dot(c, q, qd, ws, J2, a2);
  EXPECT_EQ(st.M, M);
  // bias_forces runs Newton-Euler in body coordinates, the stage in world coordinates: equal to
  // rounding.
  EXPECT_LE(max_abs(st.h - h), 1e-12 * max_abs(h));
  EXPECT_EQ(st.J, J);
  EXPECT_EQ(st.Jdqd, a);
  EXPECT_EQ(st.x, x);
  EXPECT_EQ(st.R, R);
  EXPECT_EQ(J2, J);
  EXPECT_EQ(a2, a);
}

}  // namespace

namespace {

std::string arm_xml(const rrb::testing::Arm& a) {
  std::ifstream in(a.file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// Joint frames that are signed permutations up to rounding are rounded and marked; the shuffles
// and sign flips then give what the dense products with the same E give, on every call.
TEST(SpatialPermutation, ShufflesMatchTheDenseProducts) {
  for (const rrb::testing::Arm& arm : {rrb::testing::kPanda, rrb::testing::kIiwa}) {
    SCOPED_TRACE(arm.name);
    // rpy 1e-13 off the file's multiples of pi/2: still within the rounding tolerance.
    std::string xml = replace_all(arm_xml(arm), "1.5707963267948966", "1.5707963267949966");
    xml = replace_all(xml, "1.570796326794897 ", "1.570796326795 ");
    const SpatialChain c = rrb::parse_urdf_chain(xml, arm.name, arm.base, arm.tip, kTipOffset, rrb::testing::kGravity);
    SpatialChain g = c;  // the same exact E on the general path
    for (std::size_t i = 0; i < c.bodies.size(); ++i) {
      const rrb::SpatialBody& b = c.bodies[i];
      EXPECT_TRUE(b.E_perm) << "body " << i;
      EXPECT_EQ(b.E.cwiseAbs().sum(), 3.0) << "body " << i << "\n" << b.E;
      EXPECT_EQ(b.E * b.E.transpose(), Matrix3d::Identity()) << "body " << i;
      for (int k = 0; k < 3; ++k) EXPECT_EQ(b.E(b.E_row[static_cast<std::size_t>(k)], k), b.E_sign[k]);
      g.bodies[i].E_perm = false;
    }
    const int n = c.dof();
    SpatialWorkspace wc(c), wg(g);
    rrb::SpatialStage sc(n), sg(n);
    MatrixXd Mc(n, n), Mg(n, n);
    VectorXd tc(n), tg(n);
    std::mt19937 rng(108);
    for (int s = 0; s < 20; ++s) {
      SCOPED_TRACE("state " + std::to_string(s));
      const VectorXd q = random_vector(rng, n, -2.8, 2.8), qd = random_vector(rng, n, -2.0, 2.0),
                     qdd = random_vector(rng, n, -5.0, 5.0);
      rrb::evaluate_stage(c, q, qd, wc, sc);
      rrb::evaluate_stage(g, q, qd, wg, sg);
      EXPECT_LE(max_abs(sc.M - sg.M), 1e-13 * max_abs(sg.M));
      EXPECT_LE(max_abs(sc.h - sg.h), 1e-13 * max_abs(sg.h));
      EXPECT_LE(max_abs(sc.J - sg.J), 1e-13 * max_abs(sg.J));
      EXPECT_LE(max_abs(sc.Jdqd - sg.Jdqd), 1e-13 * max_abs(sg.Jdqd));
      EXPECT_LE(max_abs(sc.R - sg.R), 1e-14);
      rrb::mass_matrix(c, q, wc, Mc);
      rrb::mass_matrix(g, q, wg, Mg);
      EXPECT_LE(max_abs(Mc - Mg), 1e-13 * max_abs(Mg));
      EXPECT_LE(max_abs(Mg - sg.M), 1e-13 * max_abs(Mg));
      rrb::inverse_dynamics(c, q, qd, qdd, wc, tc);
      rrb::inverse_dynamics(g, q, qd, qdd, wg, tg);
      EXPECT_LE(max_abs(tc - tg), 1e-13 * max_abs(tg));
      rrb::bias_forces(c, q, qd, wc, tc);
      EXPECT_LE(max_abs(tc - sg.h), 1e-12 * max_abs(sg.h));
    }
  }
}

// Frames further than the tolerance from a signed permutation, and general rotations, are left
// as they are on the general path.
TEST(SpatialPermutation, OnlyNearPermutationsAreRounded) {
  rrb::SpatialBody b;
  b.E << 0.0, 0.0, -1.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0;
  ASSERT_TRUE(rrb::mark_signed_permutation(b));
  EXPECT_EQ(b.E_row[0], 1);
  EXPECT_EQ(b.E_row[1], 2);
  EXPECT_EQ(b.E_row[2], 0);
  EXPECT_EQ(b.E_sign, Vector3d(1.0, -1.0, -1.0));
  const Matrix3d near = Eigen::AngleAxisd(1e-13, Vector3d(1, 2, 3).normalized()).toRotationMatrix() * b.E;
  b.E = near;
  EXPECT_TRUE(rrb::mark_signed_permutation(b));
  EXPECT_LE(max_abs(b.E - near), 1e-12);
  EXPECT_EQ(b.E.cwiseAbs().sum(), 3.0);
  const Matrix3d far = Eigen::AngleAxisd(1e-9, Vector3d(1, 2, 3).normalized()).toRotationMatrix() * b.E;
  b.E = far;
  EXPECT_FALSE(rrb::mark_signed_permutation(b));
  EXPECT_FALSE(b.E_perm);
  EXPECT_EQ(b.E, far);
  b.E = Eigen::AngleAxisd(0.7, Vector3d(1, 0, 0)).toRotationMatrix();
  EXPECT_FALSE(rrb::mark_signed_permutation(b));
  b.E.setIdentity();
  b.E.col(1) = b.E.col(0);  // two columns on one axis: not a permutation
  EXPECT_FALSE(rrb::mark_signed_permutation(b));
}

}  // namespace
