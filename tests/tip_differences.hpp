// Central differences of an arm's tip, the independent reference for the task rows of the stage:
// the tip point's derivative along one joint, and the angular velocity between two rotations.
#pragma once

#include <Eigen/Geometry>

#include "problems/model/robot.hpp"

namespace rrb::testing {

// The angular velocity w with R_dot = [w]x R, from rotations a step apart: the rotation vector of
// R(t + h) R(t - h)^T over 2h.
inline Eigen::Vector3d rate_between(const Eigen::Matrix3d& before, const Eigen::Matrix3d& after, double two_h) {
  const Eigen::AngleAxisd d(Eigen::Matrix3d(after * before.transpose()));
  return d.axis() * d.angle() / two_h;
}

// The tip's motion per unit motion of joint j at q, by central differences of step h: the point's
// derivative (the linear column j of J) and the rotation's rate (the angular column).
struct TipDifference {
  Eigen::VectorXd point;
  Eigen::Vector3d angular;
};
inline TipDifference tip_difference(const Robot& robot, const Eigen::VectorXd& q, int j, double h,
                                    RobotWorkspace& ws) {
  Eigen::VectorXd qp = q, qm = q;
  qp[j] += h;
  qm[j] -= h;
  PointVector xp, xm;
  Eigen::Matrix3d Rp, Rm;
  tip_point(robot, qp, ws, xp, &Rp);
  tip_point(robot, qm, ws, xm, &Rm);
  return {(xp - xm) / (2 * h), rate_between(Rm, Rp, 2 * h)};
}

}  // namespace rrb::testing
