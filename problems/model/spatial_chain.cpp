// The double instantiation of the kinematics and Newton-Euler templates, and the algorithms that
// only run on double: the Jacobian, J_dot q_dot, the composite-rigid-body algorithm, energies and
// the one-pass stage evaluation.
#include "problems/model/spatial_chain.hpp"

#include <array>
#include <cmath>

#include "problems/model/spatial_templates.hpp"

namespace rrb {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Ref;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

// J: 6 x n. Column i is s_i moved to the tip point p: linear s_v + s_w x p, angular s_w.
void fill_jacobian(const SpatialWorkspace& ws, Ref<Matrix6Xd> J) {
  const Vector3d& p = ws.p_tip;
  for (Eigen::Index i = 0; i < J.cols(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    J.col(i).head<3>() = ws.sv[k] + ws.sw[k].cross(p);
    J.col(i).tail<3>() = ws.sw[k];
  }
}

// The tip point's classical acceleration from the last body's spatial velocity (w, v_O) and
// spatial acceleration (alpha, a_O): a_p = a_O + alpha x p + w x (v_O + w x p) (RBDA eq. 2.40).
Vector6d tip_acceleration(const SpatialWorkspace& ws) {
  const std::size_t n = ws.vw.size();
  Vector6d out = Vector6d::Zero();
  if (n == 0) return out;
  const Vector3d& p = ws.p_tip;
  const Vector3d& w = ws.vw[n - 1];
  const Vector3d vp = ws.vv[n - 1] + w.cross(p);
  out.head<3>() = ws.av[n - 1] + ws.aw[n - 1].cross(p) + w.cross(vp);
  out.tail<3>() = ws.aw[n - 1];
  return out;
}

// Composite-rigid-body algorithm (RBDA, Table 6.2) in world coordinates: the composite inertia of
// bodies j..n-1 is the plain sum of their (m, h, I_O); F = I^c_j s_j and M_ij = s_i . F, i <= j.
void crba(const SpatialChain& c, SpatialWorkspace& ws, Ref<MatrixXd> M) {
  const std::size_t n = c.bodies.size();
  // The composite rotational inertia is held as three columns: a Matrix3d sum runs as packets
  // [0,1], [2,3], ... and the product's load of column 1 ([3,4]) then stalled on store forwarding
  // (a third of this function in `perf annotate`).
  double m = 0.0;
  Vector3d h = Vector3d::Zero();
  Vector3d I0 = Vector3d::Zero(), I1 = Vector3d::Zero(), I2 = Vector3d::Zero();
  for (std::size_t j = n; j-- > 0;) {
    m += c.bodies[j].mass;
    h += ws.h[j];
    I0 += ws.Io[j].col(0);
    I1 += ws.Io[j].col(1);
    I2 += ws.Io[j].col(2);
    const Vector3d& sw = ws.sw[j];
    const Vector3d& sv = ws.sv[j];
    Vector3d Fn = h.cross(sv);
    Fn += I0 * sw[0];  // the Matrix3d product's order of sums: M bit for bit as before
    Fn += I1 * sw[1];
    Fn += I2 * sw[2];
    const Vector3d Ff = m * sv - h.cross(sw);
    const auto jj = static_cast<Eigen::Index>(j);
    for (std::size_t i = 0; i <= j; ++i) {
      const auto ii = static_cast<Eigen::Index>(i);
      const double v = ws.sw[i].dot(Fn) + ws.sv[i].dot(Ff);
      M(ii, jj) = v;
      M(jj, ii) = v;
    }
  }
}

}  // namespace

bool mark_signed_permutation(SpatialBody& b, double tol) {
  b.E_perm = false;
  Matrix3d E = Matrix3d::Zero();
  std::array<int, 3> row{};
  Vector3d sign;
  bool used[3] = {false, false, false};
  for (int k = 0; k < 3; ++k) {
    int found = -1;
    for (int r = 0; r < 3; ++r) {
      const double e = b.E(r, k);
      if (std::abs(e) <= tol) continue;
      if (std::abs(std::abs(e) - 1.0) > tol || found >= 0) return false;
      found = r;
    }
    if (found < 0 || used[found]) return false;
    used[found] = true;
    row[static_cast<std::size_t>(k)] = found;
    sign[k] = b.E(found, k) > 0.0 ? 1.0 : -1.0;
    E(found, k) = sign[k];
  }
  b.E = E;
  b.E_row = row;
  b.E_sign = sign;
  b.E_perm = true;
  return true;
}

void tip_pose(const SpatialChain& c, const Ref<const VectorXd>& q, SpatialWorkspace& ws, Vector3d& x, Matrix3d& R) {
  spatial_kinematics(c, q, ws);
  x = ws.p_tip;
  R = ws.R_tip;
}

void spatial_jacobian(const SpatialChain& c, const Ref<const VectorXd>& q, SpatialWorkspace& ws, Ref<Matrix6Xd> J,
                      Vector3d* x, Matrix3d* R) {
  spatial_kinematics(c, q, ws);
  fill_jacobian(ws, J);
  if (x) *x = ws.p_tip;
  if (R) *R = ws.R_tip;
}

Vector6d jacobian_dot_times_qd(const SpatialChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                               SpatialWorkspace& ws) {
  spatial_kinematics(c, q, ws);
  spatial_motion_pass(c, qd, static_cast<const VectorXd*>(nullptr), ws);
  return tip_acceleration(ws);
}

void jacobian_with_dot(const SpatialChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                       SpatialWorkspace& ws, Ref<Matrix6Xd> J, Vector6d& Jdqd) {
  spatial_kinematics(c, q, ws);
  fill_jacobian(ws, J);
  spatial_motion_pass(c, qd, static_cast<const VectorXd*>(nullptr), ws);
  Jdqd = tip_acceleration(ws);
}

void mass_matrix(const SpatialChain& c, const Ref<const VectorXd>& q, SpatialWorkspace& ws, Ref<MatrixXd> M) {
  spatial_kinematics(c, q, ws);
  crba(c, ws, M);
}

void inverse_dynamics(const SpatialChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                      const Ref<const VectorXd>& qdd, SpatialWorkspace& ws, Ref<VectorXd> tau) {
  spatial_rnea_body(c, q, qd, &qdd, ws, tau);
}

void bias_forces(const SpatialChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                 SpatialWorkspace& ws, Ref<VectorXd> h) {
  spatial_rnea_body(c, q, qd, static_cast<const Ref<const VectorXd>*>(nullptr), ws, h);
}

double kinetic_energy(const SpatialChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                      SpatialWorkspace& ws) {
  spatial_kinematics(c, q, ws);
  spatial_motion_pass(c, qd, static_cast<const VectorXd*>(nullptr), ws);
  double e = 0.0;
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    // 1/2 v . I v with I v = (I_O w + h x v, m v - h x w).
    const Vector3d& w = ws.vw[i];
    const Vector3d& v = ws.vv[i];
    const Vector3d n = ws.Io[i] * w + ws.h[i].cross(v);
    const Vector3d f = c.bodies[i].mass * v - ws.h[i].cross(w);
    e += 0.5 * (w.dot(n) + v.dot(f));
  }
  return e;
}

double potential_energy(const SpatialChain& c, const Ref<const VectorXd>& q, SpatialWorkspace& ws) {
  spatial_kinematics(c, q, ws);
  double e = 0.0;
  for (std::size_t i = 0; i < c.bodies.size(); ++i) e -= c.gravity.dot(ws.h[i]);  // h = m c
  return e;
}

void evaluate_stage(const SpatialChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                    SpatialWorkspace& ws, SpatialStage& out) {
  spatial_kinematics(c, q, ws);
  out.x = ws.p_tip;
  out.R = ws.R_tip;
  fill_jacobian(ws, out.J);
  spatial_motion_pass(c, qd, static_cast<const VectorXd*>(nullptr), ws);
  out.Jdqd = tip_acceleration(ws);
  spatial_force_pass(c, ws, out.h);
  crba(c, ws, out.M);
}

}  // namespace rrb
