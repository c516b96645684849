#include "problems/model/robot.hpp"

namespace rrb {

int Robot::dof() const {
  return std::visit([](const auto& c) { return c.dof(); }, model_);
}
const VectorXd& Robot::tau_max() const {
  return std::visit([](const auto& c) -> const VectorXd& { return c.tau_max; }, model_);
}
const VectorXd& Robot::tau_min() const {
  return std::visit([](const auto& c) -> const VectorXd& { return c.tau_min; }, model_);
}
const VectorXd& Robot::q_min() const {
  static const VectorXd none;
  return spatial() ? spatial()->q_min : none;
}
const VectorXd& Robot::q_max() const {
  static const VectorXd none;
  return spatial() ? spatial()->q_max : none;
}

RobotWorkspace::RobotWorkspace(const Robot& r) {
  if (const PlanarChain* c = r.planar()) planar.emplace(*c);
  if (const SpatialChain* c = r.spatial()) {
    spatial.emplace(*c);
    spatial_stage.emplace(c->dof());
  }
}

void tip_point(const Robot& r, const Ref<const VectorXd>& q, RobotWorkspace& ws, PointVector& x, Eigen::Matrix3d* R,
               MatrixXd* J) {
  if (const PlanarChain* c = r.planar()) {
    Vector2d x2;
    if (J) {
      J->resize(2, c->dof());
      jacobian(*c, q, *ws.planar, *J, &x2);
    } else {
      x2 = end_effector(*c, q, *ws.planar);
    }
    x = x2;
    if (R) R->setIdentity();
    return;
  }
  const SpatialChain& c = *r.spatial();
  Eigen::Vector3d x3;
  Eigen::Matrix3d R3;
  if (J) {
    Matrix6Xd& J6 = ws.spatial_stage->J;
    spatial_jacobian(c, q, *ws.spatial, J6, &x3, &R3);
    *J = J6.topRows(3);
  } else {
    tip_pose(c, q, *ws.spatial, x3, R3);
  }
  x = x3;
  if (R) *R = R3;
}

void normalised_torque(const Robot& r, const Ref<const VectorXd>& tau, Ref<VectorXd> out) {
  const VectorXd &hi = r.tau_max(), &lo = r.tau_min();
  for (int i = 0; i < r.dof(); ++i) out[i] = tau[i] >= 0.0 ? tau[i] / hi[i] : tau[i] / -lo[i];
}

}  // namespace rrb
