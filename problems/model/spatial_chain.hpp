// Spatial serial chain of revolute and prismatic joints: model (constant description), workspace
// (buffers) and the free functions that evaluate kinematics and rigid-body dynamics.
//
// Conventions (docs/spatial-model.md). The base frame is the world frame. Body i is the rigid body
// moved by joint i (its child link and every link fixed to it). Every joint moves about or along
// the z axis of its own frame (the URDF reader rotates the joint frames to make it so); body i's
// frame is joint i's frame after the motion. Results are in world axes: positions, rotations,
// the Jacobian's rows (linear first, then angular) and accelerations. Internally every spatial
// vector is expressed at the world origin in world axes (Featherstone, RBDA, Section 2.8), so
// composite inertias add without transforms.
//
// Every function works on a SpatialWorkspace sized once by the model and allocates nothing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace rrb {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

enum class SpatialJointType { revolute, prismatic };

// Body i: joint i and the rigid body it moves.
struct SpatialBody {
  SpatialJointType type = SpatialJointType::revolute;
  Eigen::Matrix3d E = Eigen::Matrix3d::Identity();    // joint frame in the parent body's frame, q = 0
  Eigen::Vector3d r = Eigen::Vector3d::Zero();        // m, joint origin in the parent body's frame
  double mass = 0.0;                                  // kg, > 0
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // m, centre of mass in the body frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // kg m^2, about the com, body axes
  // E as a signed permutation, when it is one (set by mark_signed_permutation): column k of E is
  // E_sign[k] times the unit vector of axis E_row[k], so that the kinematics forms R_parent E as a
  // column shuffle with sign flips. E_perm false: E is a general rotation, the dense product.
  bool E_perm = false;
  std::array<int, 3> E_row{0, 1, 2};
  Eigen::Vector3d E_sign = Eigen::Vector3d::Ones();
};

// If every entry of b.E is within tol of 0, 1 or -1 and the rounded matrix is a signed
// permutation, rounds E to it and sets E_perm, E_row, E_sign; otherwise clears E_perm and leaves E
// as it is. Returns E_perm. The URDF reader calls it on every body (rpy of multiples of pi/2 give
// such frames up to rounding, as on both arms).
bool mark_signed_permutation(SpatialBody& b, double tol = 1e-12);

struct SpatialChain {
  std::vector<SpatialBody> bodies;                      // base to tip; body 0's parent is the base
  std::vector<std::string> joint_names;                 // one per joint
  Eigen::Matrix3d tip_E = Eigen::Matrix3d::Identity();  // tip frame in the last body's frame
  Eigen::Vector3d tip_r = Eigen::Vector3d::Zero();      // m, tip point in the last body's frame
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();    // m/s^2, world frame
  Eigen::VectorXd q_min, q_max;                         // rad or m, position limits (+-inf for a continuous joint)
  Eigen::VectorXd tau_min, tau_max;                     // N m or N: -effort and effort

  int dof() const { return static_cast<int>(bodies.size()); }
};

// Pre-sized buffers, templated on the scalar so that the kinematics and Newton-Euler templates
// (spatial_templates.hpp) can run on dual numbers. All vectors at the world origin, world axes.
template <class S>
struct SpatialWorkspaceT {
  using V3 = Eigen::Matrix<S, 3, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;
  explicit SpatialWorkspaceT(const SpatialChain& c)
      : R(n(c)),
        p(n(c)),
        sw(n(c)),
        sv(n(c)),
        h(n(c)),
        Io(n(c)),
        vw(n(c)),
        vv(n(c)),
        aw(n(c)),
        av(n(c)),
        fn(n(c)),
        ff(n(c)),
        cm(n(c)),
        ch(n(c)),
        cI(n(c)),
        local_h(n(c)),
        local_Io(n(c)),
        cq(n(c)),
        sq(n(c)) {
    // Each body's inertia about its own origin in its own axes, for the body-frame Newton-Euler
    // (constant: I_O = I_c + m (|c|^2 1 - c c^T)).
    for (std::size_t i = 0; i < c.bodies.size(); ++i) {
      const SpatialBody& b = c.bodies[i];
      local_h[i] = (b.mass * b.com).template cast<S>();
      local_Io[i] =
          (b.inertia + b.mass * (b.com.squaredNorm() * Eigen::Matrix3d::Identity() - b.com * b.com.transpose()))
              .template cast<S>();
    }
  }
  std::vector<M3> R;         // body rotations (world from body)
  std::vector<V3> p;         // body origins
  std::vector<V3> sw, sv;    // joint motion subspace: angular, linear part
  std::vector<V3> h;         // first moment of mass m c
  std::vector<M3> Io;        // rotational inertia about the world origin
  std::vector<V3> vw, vv;    // body velocity: angular, linear (of the point at the origin)
  std::vector<V3> aw, av;    // spatial acceleration without gravity
  std::vector<V3> fn, ff;    // force on the body from its parent: moment about the origin, force
  std::vector<S> cm;         // composite-rigid-body inertias (CRBA): mass,
  std::vector<V3> ch;        //   first moment,
  std::vector<M3> cI;        //   rotational inertia about the origin
  std::vector<V3> local_h;   // body-frame first moment m c (constant, from the chain)
  std::vector<M3> local_Io;  // body-frame rotational inertia about the body origin (constant)
  std::vector<S> cq, sq;     // cos and sin of the revolute joints' angles (kinematics scratch)
  M3 R_tip;                  // tip frame rotation
  V3 p_tip;                  // tip point

 private:
  static std::size_t n(const SpatialChain& c) { return c.bodies.size(); }
};
using SpatialWorkspace = SpatialWorkspaceT<double>;

// Forward kinematics of the tip: position x (3) and rotation R (3 x 3, world from tip).
void tip_pose(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialWorkspace& ws,
              Eigen::Vector3d& x, Eigen::Matrix3d& R);

// Geometric Jacobian of the tip point, J: 6 x n, rows 0-2 the tip point's velocity, rows 3-5 the
// angular velocity, world axes. Also returns the tip pose when x, R are not null.
void spatial_jacobian(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialWorkspace& ws,
                      Eigen::Ref<Matrix6Xd> J, Eigen::Vector3d* x = nullptr, Eigen::Matrix3d* R = nullptr);

// J_dot q_dot (6): the tip point's classical acceleration (linear, then angular) when q_ddot = 0.
Vector6d jacobian_dot_times_qd(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q,
                               const Eigen::Ref<const Eigen::VectorXd>& qd, SpatialWorkspace& ws);

// J (6 x n) and J_dot q_dot (6) from one kinematics pass.
void jacobian_with_dot(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, SpatialWorkspace& ws, Eigen::Ref<Matrix6Xd> J,
                       Vector6d& Jdqd);

// Joint-space inertia M (n x n) by the composite-rigid-body algorithm (RBDA, Table 6.2).
void mass_matrix(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialWorkspace& ws,
                 Eigen::Ref<Eigen::MatrixXd> M);

// Recursive Newton-Euler with gravity (RBDA, Table 5.1): tau = M q_ddot + h (n).
void inverse_dynamics(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                      SpatialWorkspace& ws, Eigen::Ref<Eigen::VectorXd> tau);

// h (n): Coriolis, centrifugal and gravity terms (Newton-Euler with q_ddot = 0).
void bias_forces(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q,
                 const Eigen::Ref<const Eigen::VectorXd>& qd, SpatialWorkspace& ws, Eigen::Ref<Eigen::VectorXd> h);

// Kinetic energy 1/2 q_dot^T M q_dot and potential energy -sum m_i g . c_i.
double kinetic_energy(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd, SpatialWorkspace& ws);
double potential_energy(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q, SpatialWorkspace& ws);

// Everything a control stage needs, from one kinematics pass.
struct SpatialStage {
  explicit SpatialStage(int n) : J(6, n), M(n, n), h(n) {}
  Eigen::Vector3d x;  // tip position
  Eigen::Matrix3d R;  // tip rotation
  Matrix6Xd J;        // 6 x n tip Jacobian
  Vector6d Jdqd;      // J_dot q_dot
  Eigen::MatrixXd M;  // n x n joint-space inertia
  Eigen::VectorXd h;  // n bias forces
};
void evaluate_stage(const SpatialChain& c, const Eigen::Ref<const Eigen::VectorXd>& q,
                    const Eigen::Ref<const Eigen::VectorXd>& qd, SpatialWorkspace& ws, SpatialStage& out);

}  // namespace rrb
