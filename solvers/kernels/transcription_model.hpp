// The robot model as the whole-path transcription (transcription.hpp) sees it: the task residual
// r(q, t) (m = 2 in the plane, 3 for a spatial position task, 6 for a pose task) and its Jacobian,
// the task Jacobian J (m x n), the inverse dynamics
// tau = M(q) qdd + h(q, qd) with gravity (rrb::inverse_dynamics, the rollout's), and their exact
// first derivatives, for a planar chain or a spatial one behind one interface.
//
// Planar: the planar model's functions and the templated planar Newton-Euler of
// problems/model/planar_chain_derivatives.hpp on dual numbers, as before. Spatial: the spatial
// model's functions, d tau / d (q, qd) from the body-coordinate Newton-Euler template
// (problems/model/spatial_templates.hpp) on Dual, one pass per direction, d tau / d qdd = M(q) by
// the composite-rigid-body algorithm, and d (J^T lambda) / d q from the kinematics template on Dual.
// Second derivatives (the exact Hessian, transcription_model_hessian.cpp): on the planar chain by
// hyper-dual passes (HDual) over planar_chain_derivatives.hpp's recursions, on the spatial chain by
// nested duals (Dual2, forward over forward) through the same templates as the first derivatives,
// one pass per lower-triangle entry.
//
// Pose task (docs/methods.md, "Whole path"): the residual is the tip point's error (3 rows) over
//   r_o(q, t) = 1/2 vee(E - E^T),  E = R_des(t)^T R(q)   (3 rows: sin(angle) times the unit axis of E),
// zero at R = R_des. Its Jacobian follows from dR/dq_i = [w_i]x R (w_i the angular column i of the
// geometric Jacobian): dE_i = [u_i]x E with u_i = R_des^T w_i, and the identity
// [u]x E + E^T [u]x = [(tr(E) 1 - E) u]x gives d r_o / d q = 1/2 (tr(E) 1 - E) R_des^T J_w, which is
// R_des^T J_w on the path. The task Jacobian J of the continuity rows is the geometric one (6 x n).
#pragma once

#include <memory>

#include "problems/problem.hpp"

namespace rrb {

class TranscriptionModel {
 public:
  // Throws std::invalid_argument unless the task is the tip point (m = 2 planar, 3 spatial) or, on a
  // spatial arm, the tip pose (m = 6).
  explicit TranscriptionModel(const Problem& p);
  ~TranscriptionModel();
  TranscriptionModel(const TranscriptionModel&) = delete;
  TranscriptionModel& operator=(const TranscriptionModel&) = delete;

  int dof() const { return n_; }
  int task_dim() const { return m_; }
  const PlanarChain* planar() const { return planar_; }  // null for a spatial chain
  bool pose() const { return m_ == 6; }                  // the task has orientation rows

  // The tip point f(q) (2 or 3).
  void tip(const Ref<const VectorXd>& q, Ref<VectorXd> x) const;
  // The angle (rad, in [0, pi]) between the tip's rotation and des.R; 0 on a position task.
  double orientation_error(const Ref<const VectorXd>& q, const PathPoint& des) const;
  // The task residual r(q) (m) against the desired point des: f(q) - des.x, then (pose) r_o.
  void residual(const Ref<const VectorXd>& q, const PathPoint& des, Ref<VectorXd> r) const;
  // d r / d q (m x n): J's position rows, then (pose) d r_o / d q.
  void residual_jacobian(const Ref<const VectorXd>& q, const PathPoint& des, Ref<MatrixXd> Jr) const;
  // Moves q onto des (r = 0) by minimum-norm Gauss-Newton steps on r; false if it does not get there.
  bool project(const PathPoint& des, VectorXd& q) const;
  // The task Jacobian J(q) (m x n; pose: the geometric one, linear rows first).
  void jacobian(const Ref<const VectorXd>& q, Ref<MatrixXd> J) const;
  // tau (n).
  void torque(const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd, const Ref<const VectorXd>& qdd,
              Ref<VectorXd> tau) const;
  // d tau / d q, d tau / d qd, d tau / d qdd (n x n each).
  void torque_derivatives(const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd, const Ref<const VectorXd>& qdd,
                          Ref<MatrixXd> dq, Ref<MatrixXd> dqd, Ref<MatrixXd> dqdd) const;
  // d (J(q)^T lambda) / d q (n x n), lambda: m.
  void jt_derivative(const Ref<const VectorXd>& q, const Ref<const VectorXd>& lambda, Ref<MatrixXd> d) const;

  // Second derivatives. The Hessian in q (n x n) of lambda^T r(q) against des, lambda: m.
  void residual_hessian(const Ref<const VectorXd>& q, const PathPoint& des, const Ref<const VectorXd>& lambda,
                        Ref<MatrixXd> H) const;
  // The Hessian in q (n x n) of mu^T J(q)^T lb, mu: n, lb: m.
  void jt_hessian(const Ref<const VectorXd>& q, const Ref<const VectorXd>& mu, const Ref<const VectorXd>& lb,
                  Ref<MatrixXd> H) const;
  // The Hessian (3n x 3n) of w^T tau(q, qd, qdd) in z = (q, qd, qdd), w: n. Its (qd, qdd) and
  // (qdd, qdd) blocks are zero (tau = M(q) qdd + h(q, qd)).
  void torque_hessian(const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd, const Ref<const VectorXd>& qdd,
                      const Ref<const VectorXd>& w, Ref<MatrixXd> H) const;

 private:
  struct Buffers;  // transcription_model.cpp
  struct SecondBuffers;  // transcription_model_hessian.cpp, made at the first second derivative
  SecondBuffers& second() const;
  const PlanarChain* planar_ = nullptr;
  const SpatialChain* spatial_ = nullptr;
  int n_ = 0, m_ = 0;
  std::unique_ptr<Buffers> b_;
  mutable std::shared_ptr<SecondBuffers> b2_;
};

}  // namespace rrb
