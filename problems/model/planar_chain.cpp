#include "problems/model/planar_chain.hpp"

#include <cmath>

namespace rrb {
namespace {

// z x r for a vector r in the plane.
inline Vector2d perp(const Vector2d& r) { return {-r.y(), r.x()}; }
// Scalar cross product of two vectors in the plane.
inline double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

void absolute_angles(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws) {
  double phi = 0.0;
  ws.p.col(0).setZero();
  for (int i = 0; i < c.dof(); ++i) {
    phi += q[i];
    ws.phi[i] = phi;
    ws.p.col(i + 1) = ws.p.col(i) + c.links[i].length * Vector2d(std::cos(phi), std::sin(phi));
  }
}

}  // namespace

ChainWorkspace::ChainWorkspace(const PlanarChain& chain)
    : phi(chain.dof()),
      omega(chain.dof()),
      alpha(chain.dof()),
      p(2, chain.dof() + 1),
      acc_joint(2, chain.dof() + 1),
      force(2, chain.dof() + 1),
      moment(chain.dof() + 1),
      spatial_s(3, chain.dof()),
      composite(chain.dof()),
      zero(VectorXd::Zero(chain.dof())) {}

Vector2d end_effector(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws) {
  absolute_angles(c, q, ws);
  return ws.p.col(c.dof());
}

void jacobian(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws, Ref<Matrix2Xd> J, Vector2d* x) {
  absolute_angles(c, q, ws);
  const int n = c.dof();
  const Vector2d tip = ws.p.col(n);
  // Column j: velocity of the tip for a unit rate of joint j, z x (tip - p_j).
  for (int j = 0; j < n; ++j) J.col(j) = perp(tip - ws.p.col(j));
  if (x) *x = tip;
}

Vector2d jacobian_dot_times_qd(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                               ChainWorkspace& /*ws*/) {
  // Tip acceleration with q_ddot = 0: only the centripetal terms -l_i omega_i^2 u_i remain.
  Vector2d a = Vector2d::Zero();
  double phi = 0.0, omega = 0.0;
  for (int i = 0; i < c.dof(); ++i) {
    phi += q[i];
    omega += qd[i];
    a -= c.links[i].length * omega * omega * Vector2d(std::cos(phi), std::sin(phi));
  }
  return a;
}

void mass_matrix(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws, Ref<MatrixXd> M) {
  absolute_angles(c, q, ws);
  const int n = c.dof();
  // Spatial vectors [omega, v_x, v_y] of the body point at the world origin. Joint i turns about
  // p_i: S_i = [1, z x (0 - p_i)] = [1, p_iy, -p_ix].
  for (int i = 0; i < n; ++i) ws.spatial_s.col(i) << 1.0, ws.p(1, i), -ws.p(0, i);
  // Composite inertia of links i..n-1 about the origin: a plain sum, since every inertia is
  // already expressed in the same frame.
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const Link& L = c.links[i];
    const Vector2d cm = ws.p.col(i) + L.com * Vector2d(std::cos(ws.phi[i]), std::sin(ws.phi[i]));
    const double m = L.mass;
    Eigen::Matrix3d I;
    I << L.inertia + m * cm.squaredNorm(), -m * cm.y(), m * cm.x(),  //
        -m * cm.y(), m, 0.0,                                         //
        m * cm.x(), 0.0, m;
    sum += I;
    ws.composite[i] = sum;
  }
  // M_ij = S_i^T Ic_max(i,j) S_j.
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      const double v = ws.spatial_s.col(i).dot(ws.composite[j] * ws.spatial_s.col(j));
      M(i, j) = v;
      M(j, i) = v;
    }
  }
}

void inverse_dynamics(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                      const Ref<const VectorXd>& qdd, ChainWorkspace& ws, Ref<VectorXd> tau) {
  const int n = c.dof();
  absolute_angles(c, q, ws);
  // Forward pass. The base accelerates at -g, which puts gravity into every link's inertial force.
  double omega = 0.0, alpha = 0.0;
  ws.acc_joint.col(0) = -c.gravity;
  for (int i = 0; i < n; ++i) {
    omega += qd[i];
    alpha += qdd[i];
    ws.omega[i] = omega;
    ws.alpha[i] = alpha;
    const Vector2d u(std::cos(ws.phi[i]), std::sin(ws.phi[i]));
    ws.acc_joint.col(i + 1) = ws.acc_joint.col(i) + c.links[i].length * (alpha * perp(u) - omega * omega * u);
  }
  // Backward pass: force and moment that link i-1 exerts on link i, from Newton and Euler about
  // the centre of mass of link i.
  ws.force.col(n).setZero();
  ws.moment[n] = 0.0;
  for (int i = n - 1; i >= 0; --i) {
    const Link& L = c.links[i];
    const Vector2d u(std::cos(ws.phi[i]), std::sin(ws.phi[i]));
    const Vector2d a_com = ws.acc_joint.col(i) + L.com * (ws.alpha[i] * perp(u) - ws.omega[i] * ws.omega[i] * u);
    const Vector2d f_next = ws.force.col(i + 1);
    const Vector2d f = L.mass * a_com + f_next;
    ws.force.col(i) = f;
    ws.moment[i] =
        ws.moment[i + 1] + L.inertia * ws.alpha[i] + cross(L.com * u, f) + cross((L.length - L.com) * u, f_next);
    tau[i] = ws.moment[i];
  }
}

void bias_forces(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd, ChainWorkspace& ws,
                 Ref<VectorXd> h) {
  inverse_dynamics(c, q, qd, ws.zero, ws, h);
}

double kinetic_energy(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                      ChainWorkspace& ws) {
  absolute_angles(c, q, ws);
  double T = 0.0, omega = 0.0;
  Vector2d v_joint = Vector2d::Zero();
  for (int i = 0; i < c.dof(); ++i) {
    const Link& L = c.links[i];
    omega += qd[i];
    const Vector2d vu = perp(Vector2d(std::cos(ws.phi[i]), std::sin(ws.phi[i])));
    const Vector2d v_com = v_joint + L.com * omega * vu;
    T += 0.5 * L.mass * v_com.squaredNorm() + 0.5 * L.inertia * omega * omega;
    v_joint += L.length * omega * vu;
  }
  return T;
}

double potential_energy(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws) {
  absolute_angles(c, q, ws);
  double V = 0.0;
  for (int i = 0; i < c.dof(); ++i) {
    const Link& L = c.links[i];
    const Vector2d cm = ws.p.col(i) + L.com * Vector2d(std::cos(ws.phi[i]), std::sin(ws.phi[i]));
    V -= L.mass * c.gravity.dot(cm);
  }
  return V;
}

}  // namespace rrb
