// What a local method sees at one RK4 stage: the state, the desired path point, and the model
// quantities every method needs. The rollout fills it once per stage (allocation-free), so the
// model is evaluated once however many methods' pieces use it.
#pragma once

#include "problems/model/planar_chain.hpp"
#include "problems/path/path.hpp"
#include "problems/problem.hpp"

namespace rrb {

struct StageData {
  explicit StageData(const PlanarChain& chain);

  double t = 0.0;  // s
  int piece = 0;   // the path piece this stage belongs to (one-sided values at breakpoints)
  VectorXd q, qd;  // n
  PathPoint des;   // X_des, X_dot_des, X_ddot_des at t
  Vector2d x;      // f(q)
  Matrix2Xd J;     // 2 x n
  Vector2d Jdqd;   // J_dot q_dot
  Vector2d b;      // X_ddot_des - J_dot q_dot: the acceleration-level task J q_ddot = b (eq. 4)
  MatrixXd M;      // n x n, M(q)
  VectorXd h;      // n, h(q, q_dot): Coriolis, centrifugal, gravity
};

// Fills s for (t, piece, q, qd). Allocation-free once s and ws are sized for the chain.
void evaluate_stage(const Problem& p, double t, int piece, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                    ChainWorkspace& ws, StageData& s);

}  // namespace rrb
