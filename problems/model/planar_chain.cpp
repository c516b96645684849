#include "problems/model/planar_chain.hpp"

#include <cmath>

namespace rrb {
namespace {

// z x r for a vector r in the plane.
inline Vector2d perp(const Vector2d& r) { return {-r.y(), r.x()}; }
// Scalar cross product of two vectors in the plane.
inline double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// The kinematics every function starts from: absolute angles phi, unit vectors u along the links
// and joint positions p. Each angle's sine and cosine is computed here once.
void kinematics(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws) {
  double phi = 0.0;
  ws.p.col(0).setZero();
  for (int i = 0; i < c.dof(); ++i) {
    phi += q[i];
    ws.phi[i] = phi;
    double s, co;
    ::sincos(phi, &s, &co);
    ws.u.col(i) << co, s;
    ws.p.col(i + 1) = ws.p.col(i) + c.links[i].length * ws.u.col(i);
  }
}

// Column j: velocity of the tip for a unit rate of joint j, z x (tip - p_j).
void jacobian_after_kinematics(const PlanarChain& c, const ChainWorkspace& ws, Ref<Matrix2Xd> J) {
  const int n = c.dof();
  const Vector2d tip = ws.p.col(n);
  for (int j = 0; j < n; ++j) J.col(j) = perp(tip - ws.p.col(j));
}

// Tip acceleration with q_ddot = 0: only the centripetal terms -l_i omega_i^2 u_i remain.
Vector2d jdqd_after_kinematics(const PlanarChain& c, const Ref<const VectorXd>& qd, const ChainWorkspace& ws) {
  Vector2d a = Vector2d::Zero();
  double omega = 0.0;
  for (int i = 0; i < c.dof(); ++i) {
    omega += qd[i];
    a -= c.links[i].length * omega * omega * ws.u.col(i);
  }
  return a;
}

void mass_matrix_after_kinematics(const PlanarChain& c, ChainWorkspace& ws, Ref<MatrixXd> M) {
  const int n = c.dof();
  // Spatial vectors [omega, v_x, v_y] of the body point at the world origin. Joint i turns about
  // p_i: S_i = [1, z x (0 - p_i)] = [1, p_iy, -p_ix].
  for (int i = 0; i < n; ++i) ws.spatial_s.col(i) << 1.0, ws.p(1, i), -ws.p(0, i);
  // Composite inertia of links i..n-1 about the origin: a plain sum, since every inertia is
  // already expressed in the same frame.
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const Link& L = c.links[i];
    const Vector2d cm = ws.p.col(i) + L.com * ws.u.col(i);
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
    const Eigen::Vector3d F = ws.composite[j] * ws.spatial_s.col(j);
    for (int i = 0; i <= j; ++i) {
      const double v = ws.spatial_s.col(i).dot(F);
      M(i, j) = v;
      M(j, i) = v;
    }
  }
}

// Recursive Newton-Euler after the kinematics; qdd (n values) null means q_ddot = 0.
void inverse_dynamics_after_kinematics(const PlanarChain& c, const Ref<const VectorXd>& qd, const double* qdd,
                                       ChainWorkspace& ws, Ref<VectorXd> tau) {
  const int n = c.dof();
  // Forward pass. The base accelerates at -g, which puts gravity into every link's inertial force.
  double omega = 0.0, alpha = 0.0;
  ws.acc_joint.col(0) = -c.gravity;
  for (int i = 0; i < n; ++i) {
    omega += qd[i];
    if (qdd) alpha += qdd[i];
    ws.omega[i] = omega;
    ws.alpha[i] = alpha;
    const Vector2d u = ws.u.col(i);
    ws.acc_joint.col(i + 1) = ws.acc_joint.col(i) + c.links[i].length * (alpha * perp(u) - omega * omega * u);
  }
  // Backward pass: force and moment that link i-1 exerts on link i, from Newton and Euler about
  // the centre of mass of link i.
  ws.force.col(n).setZero();
  ws.moment[n] = 0.0;
  for (int i = n - 1; i >= 0; --i) {
    const Link& L = c.links[i];
    const Vector2d u = ws.u.col(i);
    const Vector2d a_com = ws.acc_joint.col(i) + L.com * (ws.alpha[i] * perp(u) - ws.omega[i] * ws.omega[i] * u);
    const Vector2d f_next = ws.force.col(i + 1);
    const Vector2d f = L.mass * a_com + f_next;
    ws.force.col(i) = f;
    ws.moment[i] =
        ws.moment[i + 1] + L.inertia * ws.alpha[i] + cross(L.com * u, f) + cross((L.length - L.com) * u, f_next);
    tau[i] = ws.moment[i];
  }
}

}  // namespace

ChainWorkspace::ChainWorkspace(const PlanarChain& chain)
    : phi(chain.dof()),
      omega(chain.dof()),
      alpha(chain.dof()),
      u(2, chain.dof()),
      p(2, chain.dof() + 1),
      acc_joint(2, chain.dof() + 1),
      force(2, chain.dof() + 1),
      moment(chain.dof() + 1),
      spatial_s(3, chain.dof()),
      composite(chain.dof()) {}

Vector2d end_effector(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws) {
  kinematics(c, q, ws);
  return ws.p.col(c.dof());
}

void jacobian(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws, Ref<Matrix2Xd> J, Vector2d* x) {
  kinematics(c, q, ws);
  jacobian_after_kinematics(c, ws, J);
  if (x) *x = ws.p.col(c.dof());
}

Vector2d jacobian_dot_times_qd(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                               ChainWorkspace& ws) {
  kinematics(c, q, ws);
  return jdqd_after_kinematics(c, qd, ws);
}

void mass_matrix(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws, Ref<MatrixXd> M) {
  kinematics(c, q, ws);
  mass_matrix_after_kinematics(c, ws, M);
}

void inverse_dynamics(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                      const Ref<const VectorXd>& qdd, ChainWorkspace& ws, Ref<VectorXd> tau) {
  kinematics(c, q, ws);
  inverse_dynamics_after_kinematics(c, qd, qdd.data(), ws, tau);
}

void bias_forces(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd, ChainWorkspace& ws,
                 Ref<VectorXd> h) {
  kinematics(c, q, ws);
  inverse_dynamics_after_kinematics(c, qd, nullptr, ws, h);
}

void planar_stage(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                  ChainWorkspace& ws, Vector2d& x, Ref<Matrix2Xd> J, Vector2d& Jdqd, Ref<MatrixXd> M,
                  Ref<VectorXd> h) {
  kinematics(c, q, ws);
  x = ws.p.col(c.dof());
  jacobian_after_kinematics(c, ws, J);
  Jdqd = jdqd_after_kinematics(c, qd, ws);
  mass_matrix_after_kinematics(c, ws, M);
  inverse_dynamics_after_kinematics(c, qd, nullptr, ws, h);
}

double kinetic_energy(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                      ChainWorkspace& ws) {
  kinematics(c, q, ws);
  double T = 0.0, omega = 0.0;
  Vector2d v_joint = Vector2d::Zero();
  for (int i = 0; i < c.dof(); ++i) {
    const Link& L = c.links[i];
    omega += qd[i];
    const Vector2d vu = perp(ws.u.col(i));
    const Vector2d v_com = v_joint + L.com * omega * vu;
    T += 0.5 * L.mass * v_com.squaredNorm() + 0.5 * L.inertia * omega * omega;
    v_joint += L.length * omega * vu;
  }
  return T;
}

double potential_energy(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws) {
  kinematics(c, q, ws);
  double V = 0.0;
  for (int i = 0; i < c.dof(); ++i) {
    const Link& L = c.links[i];
    const Vector2d cm = ws.p.col(i) + L.com * ws.u.col(i);
    V -= L.mass * c.gravity.dot(cm);
  }
  return V;
}

}  // namespace rrb
