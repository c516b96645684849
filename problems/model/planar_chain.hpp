// Planar serial chain of n revolute joints: model (constant description) and workspace (buffers).
//
// Conventions. Joint i sits at the distal end of link i-1 (joint 0 at the world origin); its angle
// q_i is measured from link i-1, so the absolute angle of link i is phi_i = q_0 + ... + q_i. Link i
// has length l_i, mass m_i, centre of mass at distance com_i along the link and rotational inertia
// I_i about that centre. The end effector is the distal end of the last link. Gravity is a vector
// in the plane of motion ([0, 0] for a horizontal plane).
//
// Every function below works on a Workspace sized once by the model and allocates nothing.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace rrb {

using Eigen::Ref;
using Eigen::Vector2d;
using Eigen::VectorXd;
using Matrix2Xd = Eigen::Matrix<double, 2, Eigen::Dynamic>;
using Eigen::MatrixXd;

struct Link {
  double mass = 0.0;     // kg, > 0
  double length = 0.0;   // m, > 0
  double com = 0.0;      // m, distance of the centre of mass from the proximal joint
  double inertia = 0.0;  // kg m^2, about the centre of mass, >= 0
};

struct PlanarChain {
  std::vector<Link> links;
  Vector2d gravity = Vector2d::Zero();  // m/s^2, in the plane
  VectorXd tau_max;                     // N m, upper limits (> 0), one per joint
  VectorXd tau_min;                     // N m, lower limits (< 0); equals -tau_max when not given

  int dof() const { return static_cast<int>(links.size()); }
};

// Pre-sized buffers for one chain. Create once, reuse in every call.
struct ChainWorkspace {
  explicit ChainWorkspace(const PlanarChain& chain);
  VectorXd phi, omega, alpha;                          // absolute angle, rate and acceleration of each link (n)
  Matrix2Xd u;                                         // unit vector along each link, (cos phi_i, sin phi_i) (2 x n)
  Matrix2Xd p;                                         // joint positions (2 x n+1), column n is the end effector
  Matrix2Xd acc_joint;                                 // joint accelerations (2 x n+1)
  Matrix2Xd force;                                     // force from link i-1 on link i (2 x n+1), column n is zero
  VectorXd moment;                                     // moment from link i-1 on link i (n+1)
  Eigen::Matrix<double, 3, Eigen::Dynamic> spatial_s;  // joint motion subspaces (3 x n)
  std::vector<Eigen::Matrix3d> composite;              // composite inertias about the origin
};

// End-effector position X = f(q).
Vector2d end_effector(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws);

// Jacobian J (2 x n) with J q_dot = X_dot; also returns f(q) through `x` when not null.
void jacobian(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws, Ref<Matrix2Xd> J,
              Vector2d* x = nullptr);

// J_dot q_dot (2): end-effector acceleration when q_ddot = 0.
Vector2d jacobian_dot_times_qd(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                               ChainWorkspace& ws);

// Joint-space inertia M(q) (n x n) by the composite-rigid-body algorithm, every quantity expressed
// at the world origin so that no spatial transforms are needed.
void mass_matrix(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws, Ref<MatrixXd> M);

// Recursive Newton-Euler: tau = M(q) q_ddot + h(q, q_dot) (n), gravity included.
void inverse_dynamics(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                      const Ref<const VectorXd>& qdd, ChainWorkspace& ws, Ref<VectorXd> tau);

// h(q, q_dot) (n): Coriolis, centrifugal and gravity terms (Newton-Euler with q_ddot = 0).
void bias_forces(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd, ChainWorkspace& ws,
                 Ref<VectorXd> h);

// Everything a control stage needs from one kinematics pass (each link angle's sine and cosine
// computed once): the tip x, J, J_dot q_dot, M and h, equal to what the functions above give.
void planar_stage(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                  ChainWorkspace& ws, Vector2d& x, Ref<Matrix2Xd> J, Vector2d& Jdqd, Ref<MatrixXd> M,
                  Ref<VectorXd> h);

// Kinetic and potential energy (for invariants in tests and diagnostics).
double kinetic_energy(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                      ChainWorkspace& ws);
double potential_energy(const PlanarChain& c, const Ref<const VectorXd>& q, ChainWorkspace& ws);

}  // namespace rrb
