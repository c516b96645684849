// Inverse kinematics: the position-level helpers the suite needs to put an arm
// on a path point (initialising a whole-path solve, choosing a start configuration) and the
// minimum-norm joint rates for a task velocity.
#pragma once

#include "problems/model/planar_chain.hpp"
#include "problems/model/robot.hpp"

namespace rrb {

// Moves q onto the task point x_des by minimum-norm Gauss-Newton steps, q += J^T (J J^T)^-1 e;
// false if it does not get there (a singular J, a non-finite q, or no convergence in 20 steps).
bool project_to_point(const PlanarChain& c, const Vector2d& x_des, VectorXd& q, ChainWorkspace& ws);

// The same for either kind of robot: the tip point (2 or 3 coordinates, Robot::point_dim) onto
// x_des; a planar chain goes through the function above, unchanged.
bool project_to_point(const Robot& r, const PointVector& x_des, VectorXd& q, RobotWorkspace& ws);

// q from its first n - 2 angles `first`: the last two joints are solved in closed form to put the
// tip on x (the elbow angle q_(n-1) takes the sign of `elbow`). False if the last two links cannot
// reach x. q is resized to n.
bool complete_last_two(const PlanarChain& c, const Ref<const VectorXd>& first, const Vector2d& x, double elbow,
                       VectorXd& q);

// The minimum-norm joint rates for the task velocity xd at q: q_dot = J^T (J J^T)^-1 xd.
VectorXd min_norm_rates(const PlanarChain& c, const Ref<const VectorXd>& q, const Vector2d& xd, ChainWorkspace& ws);

}  // namespace rrb
