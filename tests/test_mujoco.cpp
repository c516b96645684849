// Cross-check of the planar-chain dynamics (problems/planar_chain.*) against MuJoCo: the same chain
// is written as an MJCF model (nested bodies, one z hinge per body) and MuJoCo's joint-space
// inertia (CRBA) and bias forces (RNE) are compared with rrb::mass_matrix and rrb::bias_forces.
#include "problems/model/planar_chain.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "planar_chain_cases.hpp"

namespace {

using namespace rrb::testing;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;
using rrb::ChainWorkspace;
using rrb::Matrix2Xd;
using rrb::PlanarChain;
using RowMajorMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// MJCF of the chain. Body i has its origin at joint i (the distal end of link i-1, i.e. at
// pos="l_{i-1} 0 0" in the parent's frame) and its x axis along link i; the hinge at the body
// origin about z measures q_i relative to the parent, so the body's absolute angle is phi_i.
// Only the z component of the rotational inertia matters for planar motion about z; Ix and Iy are
// chosen to satisfy the triangle inequality (Ix + Iy >= Iz, Ix + Iz >= Iy, Iy + Iz >= Ix).
std::string chain_mjcf(const PlanarChain& c) {
  std::ostringstream x;
  x << std::setprecision(17);
  x << "<mujoco model=\"planar_chain\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
    << "  <option gravity=\"" << c.gravity.x() << " " << c.gravity.y() << " 0\""
    << " timestep=\"0.001\">\n"
    << "    <flag contact=\"disable\"/>\n"
    << "  </option>\n"
    << "  <default><joint armature=\"0\" damping=\"0\" frictionloss=\"0\" limited=\"false\"/>"
    << "</default>\n"
    << "  <worldbody>\n";
  const int n = c.dof();
  for (int i = 0; i < n; ++i) {
    const rrb::Link& L = c.links[static_cast<std::size_t>(i)];
    const double pos = i == 0 ? 0.0 : c.links[static_cast<std::size_t>(i - 1)].length;
    const double iz = L.inertia, eps = 1e-3;
    x << "<body name=\"link" << i << "\" pos=\"" << pos << " 0 0\">\n"
      << "<joint name=\"q" << i << "\" type=\"hinge\" pos=\"0 0 0\" axis=\"0 0 1\"/>\n"
      << "<inertial pos=\"" << L.com << " 0 0\" mass=\"" << L.mass << "\" diaginertia=\"" << eps << " "
      << iz + 0.5 * eps << " " << iz << "\"/>\n";
    if (i == n - 1) x << "<site name=\"tip\" pos=\"" << L.length << " 0 0\"/>\n";
  }
  for (int i = 0; i < n; ++i) x << "</body>\n";
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

// Loads an MJCF string through MuJoCo's virtual file system.
mjModel* load_from_string(const std::string& xml, std::string& error) {
  auto vfs = std::make_unique<mjVFS>();  // large struct: keep it off the stack
  mj_defaultVFS(vfs.get());
  const char* name = "planar_chain.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    error = "mj_makeEmptyFileVFS failed";
    return nullptr;
  }
  const int idx = mj_findFileVFS(vfs.get(), name);
  if (idx < 0) {
    error = "file not found in VFS";
    mj_deleteVFS(vfs.get());
    return nullptr;
  }
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), err, static_cast<int>(sizeof(err)));
  mj_deleteVFS(vfs.get());
  if (!m) error = err;
  return m;
}

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

void compare_with_mujoco(const PlanarChain& c, unsigned seed) {
  const int n = c.dof();
  std::string error;
  std::unique_ptr<mjModel, MjDeleter> m(load_from_string(chain_mjcf(c), error));
  ASSERT_TRUE(m) << "MuJoCo failed to load the model: " << error << "\n" << chain_mjcf(c);
  ASSERT_EQ(m->nq, n);
  ASSERT_EQ(m->nv, n);
  ASSERT_EQ(m->nbody, n + 1);
  std::unique_ptr<mjData, MjDeleter> d(mj_makeData(m.get()));
  ASSERT_TRUE(d);
  const int tip = mj_name2id(m.get(), mjOBJ_SITE, "tip");
  ASSERT_GE(tip, 0);

  ChainWorkspace ws(c);
  std::mt19937 rng(seed);
  MatrixXd M(n, n);
  VectorXd h(n);
  Matrix2Xd J(2, n);
  RowMajorMatrixXd Mmj(n, n), jacp(3, n);
  VectorXd hmj(n);
  for (int s = 0; s < 10; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const VectorXd q = random_vector(rng, n, -kPi, kPi);
    const VectorXd qd = random_vector(rng, n, -2.5, 2.5);
    for (int i = 0; i < n; ++i) {
      d->qpos[i] = q[i];
      d->qvel[i] = qd[i];
      d->qacc[i] = 0.0;
    }
    mj_forward(m.get(), d.get());

    // Same geometry first: tip position and translational Jacobian.
    Vector2d x;
    rrb::jacobian(c, q, ws, J, &x);
    const double* tip_pos = d->site_xpos + 3 * tip;
    EXPECT_NEAR(tip_pos[0], x.x(), 1e-12);
    EXPECT_NEAR(tip_pos[1], x.y(), 1e-12);
    EXPECT_NEAR(tip_pos[2], 0.0, 1e-12);
    mj_jacSite(m.get(), d.get(), jacp.data(), nullptr, tip);
    EXPECT_LE(max_abs(jacp.topRows(2) - J), 1e-12 * max_abs(J)) << "MuJoCo\n" << jacp << "\nrrb\n" << J;

    // Joint-space inertia.
    mj_fullM(m.get(), Mmj.data(), d->qM);
    rrb::mass_matrix(c, q, ws, M);
    EXPECT_LE(max_abs(M - Mmj), 1e-9 * max_abs(Mmj)) << "MuJoCo\n" << Mmj << "\nrrb\n" << M;

    // Bias forces (Coriolis, centrifugal, gravity) with q_ddot = 0.
    mj_rne(m.get(), d.get(), 0, hmj.data());
    rrb::bias_forces(c, q, qd, ws, h);
    const double hscale = std::max(1e-6, max_abs(hmj));
    EXPECT_LE(max_abs(h - hmj), 1e-9 * hscale) << "MuJoCo " << hmj.transpose() << "\nrrb    " << h.transpose();
    // mj_forward's own bias forces agree with the explicit RNE call.
    for (int i = 0; i < n; ++i) EXPECT_NEAR(d->qfrc_bias[i], hmj[i], 1e-12 * hscale);

    // Gravity part alone (q_dot = 0) and full inverse dynamics at a random acceleration.
    const VectorXd qdd = random_vector(rng, n, -4.0, 4.0);
    for (int i = 0; i < n; ++i) d->qacc[i] = qdd[i];
    VectorXd tau_mj(n), tau(n);
    mj_rne(m.get(), d.get(), 1, tau_mj.data());
    rrb::inverse_dynamics(c, q, qd, qdd, ws, tau);
    EXPECT_LE(max_abs(tau - tau_mj), 1e-9 * std::max(1e-6, max_abs(tau_mj)))
        << "MuJoCo " << tau_mj.transpose() << "\nrrb    " << tau.transpose();

    for (int i = 0; i < n; ++i) {
      d->qvel[i] = 0.0;
      d->qacc[i] = 0.0;
    }
    mj_forward(m.get(), d.get());
    VectorXd g_mj(n), g(n);
    mj_rne(m.get(), d.get(), 0, g_mj.data());
    rrb::bias_forces(c, q, VectorXd::Zero(n), ws, g);
    EXPECT_LE(max_abs(g - g_mj), 1e-9 * std::max(1e-6, max_abs(g_mj)))
        << "MuJoCo " << g_mj.transpose() << "\nrrb    " << g.transpose();
  }
}

TEST(PlanarChainVsMujoco, ThreeLinksGravityDown) {
  compare_with_mujoco(make_chain(3, Vector2d(0.0, -9.81), 7003), 8003);
}

TEST(PlanarChainVsMujoco, ThreeLinksTiltedGravity) {
  compare_with_mujoco(make_chain(3, Vector2d(1.3, -9.2), 7013), 8013);
}

TEST(PlanarChainVsMujoco, FiveLinksGravityDown) {
  compare_with_mujoco(make_chain(5, Vector2d(0.0, -9.81), 7005), 8005);
}

TEST(PlanarChainVsMujoco, FiveLinksTiltedGravity) {
  compare_with_mujoco(make_chain(5, Vector2d(1.3, -9.2), 7015), 8015);
}

TEST(PlanarChainVsMujoco, FiveLinksNoGravity) { compare_with_mujoco(make_chain(5, Vector2d(0.0, 0.0), 7025), 8025); }

}  // namespace
