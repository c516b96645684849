// The spatial model against MuJoCo, which loads the same URDF files with its own parser: the
// joint-space inertia (mj_fullM), the bias forces (mj_rne with qacc = 0), inverse dynamics
// (mj_rne with qacc), the tip pose and the tip point's Jacobian (mj_jac), at 100 random states of
// each arm, to 1e-9 relative. MuJoCo fuses bodies welded together and may order its joints
// differently, so joints are matched by name. The tip is a point fixed in the last moving link,
// so that its place in MuJoCo's body of that link is the same offset.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <memory>
#include <regex>
#include <sstream>

#include "spatial_arms.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using rrb::testing::max_abs;
using rrb::testing::random_vector;
using RowMajorMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// One inertial (origin rpy "0 0 0" in our files) rewritten in its principal axes: the same body,
// but MuJoCo then needs no eigen-decomposition of its own (whose iteration stops near 1e-10 and
// would limit the comparison).
std::string principal_inertial(const std::smatch& m) {
  const auto v = [&](int k) { return std::stod(m[k].str()); };
  Matrix3d I;
  I << v(3), v(4), v(5), v(4), v(6), v(7), v(5), v(7), v(8);
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(I);
  Matrix3d V = eig.eigenvectors();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  // URDF rpy: R = Rz(yaw) Ry(pitch) Rx(roll).
  const double pitch = std::asin(-V(2, 0)), roll = std::atan2(V(2, 1), V(2, 2)), yaw = std::atan2(V(1, 0), V(0, 0));
  std::ostringstream o;
  o << std::setprecision(17) << "<inertial><origin xyz=\"" << m[1].str() << "\" rpy=\"" << roll << " " << pitch << " "
    << yaw << "\"/><mass value=\"" << m[2].str() << "\"/><inertia ixx=\"" << eig.eigenvalues()[0] << "\" iyy=\""
    << eig.eigenvalues()[1] << "\" izz=\"" << eig.eigenvalues()[2] << "\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>";
  return o.str();
}

// The URDF for MuJoCo: inertials in principal axes and a <mujoco> element so that the compiler
// takes them as they are.
std::string urdf_for_mujoco(const std::string& file, int& rewritten) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  static const std::regex inertial(
      R"re(<inertial>\s*<origin xyz="([^"]*)" rpy="0 0 0"/>\s*<mass value="([^"]*)"/>\s*)re"
      R"re(<inertia ixx="([^"]*)" ixy="([^"]*)" ixz="([^"]*)" iyy="([^"]*)" iyz="([^"]*)" izz="([^"]*)"/>)re");
  std::string xml;
  auto last = text.cbegin();
  for (std::sregex_iterator it(text.begin(), text.end(), inertial), end; it != end; ++it) {
    xml.append(last, (*it)[0].first);
    xml += principal_inertial(*it);
    ++rewritten;
    last = (*it)[0].second;
  }
  xml.append(last, text.cend());
  const std::size_t robot = xml.find("<robot");
  const std::size_t end = xml.find('>', robot);
  xml.insert(end + 1,
             "\n<mujoco><compiler angle=\"radian\" discardvisual=\"true\" balanceinertia=\"false\" "
             "inertiafromgeom=\"false\"/></mujoco>\n");
  return xml;
}

mjModel* load_from_string(const std::string& xml, std::string& error) {
  auto vfs = std::make_unique<mjVFS>();  // large struct: keep it off the stack
  mj_defaultVFS(vfs.get());
  const char* name = "arm.urdf";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    error = "mj_makeEmptyFileVFS failed";
    return nullptr;
  }
  const int idx = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[idx], xml.data(), xml.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML(name, vfs.get(), err, static_cast<int>(sizeof(err)));
  mj_deleteVFS(vfs.get());
  if (!m) error = err;
  return m;
}

class SpatialVsMujoco : public ::testing::TestWithParam<rrb::testing::Arm> {};

TEST_P(SpatialVsMujoco, InertiaBiasForcesAndJacobianAgree) {
  rrb::testing::Arm arm = GetParam();
  const std::string last_link = arm.name == "panda" ? "panda_link7" : "iiwa_link_7";
  arm.tip = last_link;
  const Vector3d offset(0.02, -0.03, 0.15);
  const rrb::SpatialChain c = rrb::testing::load_arm(arm, offset);
  const int n = c.dof();

  std::string error;
  int rewritten = 0;
  std::unique_ptr<mjModel, MjDeleter> m(load_from_string(urdf_for_mujoco(arm.file, rewritten), error));
  EXPECT_EQ(rewritten, n);  // one inertial per moving link
  ASSERT_TRUE(m) << error;
  ASSERT_EQ(m->nv, n);
  for (int i = 0; i < 3; ++i) m->opt.gravity[i] = rrb::testing::kGravity[i];
  for (int i = 0; i < m->nv; ++i) {
    ASSERT_EQ(m->dof_armature[i], 0.0);
    ASSERT_EQ(m->dof_damping[i], 0.0);
  }
  std::unique_ptr<mjData, MjDeleter> d(mj_makeData(m.get()));
  // Our joint i is MuJoCo's dof[i] (and qpos adr[i]).
  std::vector<int> dof(static_cast<std::size_t>(n)), qadr(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const int j = mj_name2id(m.get(), mjOBJ_JOINT, c.joint_names[static_cast<std::size_t>(i)].c_str());
    ASSERT_GE(j, 0) << c.joint_names[static_cast<std::size_t>(i)];
    dof[static_cast<std::size_t>(i)] = m->jnt_dofadr[j];
    qadr[static_cast<std::size_t>(i)] = m->jnt_qposadr[j];
  }
  const int last_joint = mj_name2id(m.get(), mjOBJ_JOINT, c.joint_names.back().c_str());
  const int body = m->jnt_bodyid[last_joint];

  rrb::SpatialWorkspace ws(c);
  rrb::SpatialStage st(n);
  VectorXd tau(n);
  RowMajorMatrixXd Mmj(n, n), jacp(3, n), jacr(3, n);
  VectorXd hmj(n), taumj(n);
  std::mt19937 rng(arm.name == "panda" ? 301u : 302u);
  const auto at = [&](int i) { return static_cast<std::size_t>(i); };
  for (int s = 0; s < 100; ++s) {
    SCOPED_TRACE("state " + std::to_string(s));
    const VectorXd q = random_vector(rng, n, -2.8, 2.8);
    const VectorXd qd = random_vector(rng, n, -2.0, 2.0);
    const VectorXd qdd = random_vector(rng, n, -5.0, 5.0);
    for (int i = 0; i < n; ++i) {
      d->qpos[qadr[at(i)]] = q[i];
      d->qvel[dof[at(i)]] = qd[i];
      d->qacc[dof[at(i)]] = 0.0;
    }
    mj_forward(m.get(), d.get());
    rrb::evaluate_stage(c, q, qd, ws, st);

    // Tip pose: MuJoCo's body frame of the last link and the offset in it.
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> xmat(d->xmat + 9 * body);
    const Eigen::Map<const Vector3d> xpos(d->xpos + 3 * body);
    const Vector3d tip = xpos + xmat * offset;
    EXPECT_LE(max_abs(st.x - tip), 1e-12);
    EXPECT_LE(max_abs(st.R - Matrix3d(xmat)), 1e-12);

    mj_jac(m.get(), d.get(), jacp.data(), jacr.data(), tip.data(), body);
    mj_fullM(m.get(), Mmj.data(), d->qM);
    mj_rne(m.get(), d.get(), 0, hmj.data());
    MatrixXd Jmj(6, n), Mp(n, n);
    VectorXd hp(n);
    for (int i = 0; i < n; ++i) {
      Jmj.col(i).head<3>() = jacp.col(dof[at(i)]);
      Jmj.col(i).tail<3>() = jacr.col(dof[at(i)]);
      hp[i] = hmj[dof[at(i)]];
      for (int k = 0; k < n; ++k) Mp(i, k) = Mmj(dof[at(i)], dof[at(k)]);
    }
    EXPECT_LE(max_abs(st.J - Jmj), 1e-9 * max_abs(Jmj)) << "ours\n" << st.J << "\nMuJoCo\n" << Jmj;
    EXPECT_LE(max_abs(st.M - Mp), 1e-9 * max_abs(Mp)) << "ours\n" << st.M << "\nMuJoCo\n" << Mp;
    EXPECT_LE(max_abs(st.h - hp), 1e-9 * max_abs(hp)) << "ours   " << st.h.transpose() << "\nMuJoCo " << hp.transpose();

    for (int i = 0; i < n; ++i) d->qacc[dof[at(i)]] = qdd[i];
    mj_rne(m.get(), d.get(), 1, taumj.data());
    VectorXd tp(n);
    for (int i = 0; i < n; ++i) tp[i] = taumj[dof[at(i)]];
    rrb::inverse_dynamics(c, q, qd, qdd, ws, tau);
    EXPECT_LE(max_abs(tau - tp), 1e-9 * max_abs(tp)) << "ours   " << tau.transpose() << "\nMuJoCo " << tp.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, SpatialVsMujoco, ::testing::Values(rrb::testing::kPanda, rrb::testing::kIiwa),
                         [](const auto& arm) { return arm.param.name; });

}  // namespace
