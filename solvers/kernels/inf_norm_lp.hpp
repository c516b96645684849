// The local infinity-norm problem as a linear programme, shared by its solvers:
//   x = (q_ddot, t):  min t  s.t.  J q_ddot = b,
//                     M_i q_ddot - tau_max_i t <= -h_i,   -M_i q_ddot - |tau_min_i| t <= h_i.
// The optimum t is the smallest peak |tau'| of any exactly tracking torque at the stage.
#pragma once

#include "solvers/backends/ipopt_adapter.hpp"
#include "solvers/stage.hpp"

namespace rrb {

class InfNormLp {
 public:
  InfNormLp() = default;
  InfNormLp(const Robot& robot, int m);  // m task rows

  int dof() const { return n_; }
  int task_rows() const { return m_; }
  // Constraint rows C ((m + 2n) x (n + 1)) and bounds lo <= C x <= hi for the stage s.
  void set_stage(const StageData& s);
  const MatrixXd& C() const { return C_; }
  const VectorXd& lo() const { return lo_; }
  const VectorXd& hi() const { return hi_; }
  // The same programme with every torque row divided by its limit, as the dense simplex takes it
  // (lp-inf-local), rows written into A (m x (n+1)), b, G (2n x (n+1)), g: the task rows A x = b and
  //   (M_i q_ddot + h_i) / tau_max_i - t <= 0,   -(M_i q_ddot + h_i) / |tau_min_i| - t <= 0.
  // Divided by the limits, the multipliers of an optimal vertex sum to 1, which makes one absolute
  // tolerance on their sign relative to t.
  void set_stage_scaled(const StageData& s, Ref<MatrixXd> A, Ref<VectorXd> b, Ref<MatrixXd> G, Ref<VectorXd> g) const;
  // max_i |tau'_i| for q_ddot at stage s: the smallest feasible t for that q_ddot.
  double peak_of(const StageData& s, const Ref<const VectorXd>& qdd) const;

  // The LP as an NlpProblem whose callbacks read this object's current stage (keep it alive and
  // unmoved while the problem is in use); set_stage(s, nlp) refreshes the stage and the bounds.
  NlpProblem as_nlp() const;
  void set_stage(const StageData& s, NlpProblem& nlp);

 private:
  const Robot* robot_ = nullptr;
  int n_ = 0, m_ = 0;
  MatrixXd C_;
  VectorXd lo_, hi_;
  mutable VectorXd tau_, tn_;
};

}  // namespace rrb
