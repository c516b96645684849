// The robot model as the whole-path transcription (transcription.hpp) sees it: the tip point
// f(q) (m = 2 in the plane, 3 in space), its Jacobian J (m x n), the inverse dynamics
// tau = M(q) qdd + h(q, qd) with gravity (rrb::inverse_dynamics, the rollout's), and their exact
// first derivatives, for a planar chain or a spatial one behind one interface.
//
// Planar: the planar model's functions and the templated planar Newton-Euler of
// problems/model/planar_chain_derivatives.hpp on dual numbers, as before. Spatial: the spatial
// model's functions, d tau / d (q, qd) from the body-coordinate Newton-Euler template
// (problems/model/spatial_templates.hpp) on Dual, one pass per direction, d tau / d qdd = M(q) by
// the composite-rigid-body algorithm, and d (J^T lambda) / d q from the kinematics template on Dual.
// Second derivatives (the exact Hessian) exist for the planar chain only (planar() non-null).
#pragma once

#include <memory>

#include "problems/problem.hpp"

namespace rrb {

class TranscriptionModel {
 public:
  // Throws std::invalid_argument if the task is not the robot's tip point (m = 2 planar, 3 spatial).
  explicit TranscriptionModel(const Problem& p);
  ~TranscriptionModel();
  TranscriptionModel(const TranscriptionModel&) = delete;
  TranscriptionModel& operator=(const TranscriptionModel&) = delete;

  int dof() const { return n_; }
  int task_dim() const { return m_; }
  const PlanarChain* planar() const { return planar_; }  // null for a spatial chain

  // f(q) (m).
  void tip(const Ref<const VectorXd>& q, Ref<VectorXd> x) const;
  // J(q) (m x n).
  void jacobian(const Ref<const VectorXd>& q, Ref<MatrixXd> J) const;
  // tau (n).
  void torque(const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd, const Ref<const VectorXd>& qdd,
              Ref<VectorXd> tau) const;
  // d tau / d q, d tau / d qd, d tau / d qdd (n x n each).
  void torque_derivatives(const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd, const Ref<const VectorXd>& qdd,
                          Ref<MatrixXd> dq, Ref<MatrixXd> dqd, Ref<MatrixXd> dqdd) const;
  // d (J(q)^T lambda) / d q (n x n), lambda: m.
  void jt_derivative(const Ref<const VectorXd>& q, const Ref<const VectorXd>& lambda, Ref<MatrixXd> d) const;

 private:
  struct Buffers;  // transcription_model.cpp
  const PlanarChain* planar_ = nullptr;
  const SpatialChain* spatial_ = nullptr;
  int n_ = 0, m_ = 0;
  std::unique_ptr<Buffers> b_;
};

}  // namespace rrb
