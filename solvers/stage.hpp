// What a local method sees at one RK4 stage: the state, the desired path point, and the model
// quantities every method needs. The rollout fills it once per stage (allocation-free), so the
// model is evaluated once however many methods' pieces use it. The task has m rows (2 for a planar
// position, 3 for a spatial position, 6 for a pose): J is m x n and b has m entries.
#pragma once

#include "problems/model/robot.hpp"
#include "problems/path/path.hpp"
#include "problems/problem.hpp"

namespace rrb {

// A task-space vector: m <= 6 entries in fixed capacity, so it never allocates.
using TaskVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

struct StageData {
  explicit StageData(const Problem& p);

  int m = 2;       // task rows
  double t = 0.0;  // s
  int piece = 0;   // the path piece this stage belongs to (one-sided values at breakpoints)
  VectorXd q, qd;  // n
  PathPoint des;   // X_des, X_dot_des, X_ddot_des at t
  PointVector x;   // the tip point f(q): 2 or 3 coordinates
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // the tip rotation (identity in the plane)
  MatrixXd J;                                       // m x n
  TaskVector Jdqd;                                  // J_dot q_dot (m)
  TaskVector b;  // X_ddot_des - J_dot q_dot: the acceleration-level task J q_ddot = b (eq. 4); for a
                 // pose, its last 3 rows w_dot_des - (J_dot q_dot)_ang
  MatrixXd M;    // n x n, M(q)
  VectorXd h;    // n, h(q, q_dot): Coriolis, centrifugal, gravity
};

// Fills s for (t, piece, q, qd). Allocation-free once s and ws are sized for the problem.
void evaluate_stage(const Problem& p, double t, int piece, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                    RobotWorkspace& ws, StageData& s);

}  // namespace rrb
