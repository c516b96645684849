// Null-space damping of the self-motion (Kang and Freeman, ICRA 1992, "null space damping method";
// docs/methods.md, "Null-space damping"): an exactly tracking method's acceleration plus
//
//     q_ddot_d = -k N q_dot,    N = I - J_W^+ J,   J_W^+ = W^-1 J^T (J W^-1 J^T)^-1,
//
// a projector onto the null space of J in the metric W, so J q_ddot_d = 0 and the task J q_ddot = b
// stays exact. It damps the joint velocity's null-space part (the self-motion) at the rate k (1/s):
// q_dot^T W q_ddot_d = -k q_dot^T W N q_dot <= 0, since W N is symmetric positive semi-definite.
//
// One option, `damping` (k >= 0, default 0: the published method, bit for bit, since k = 0 adds
// nothing), declared by every method with a self-motion through declare_damping(). The term is
// formed from factorisations the methods already hold, allocation-free:
// - Euclidean metric (W = I): from the TaskLQ of J, N v = v - Q^T Q v;
// - a metric W = L L^T: from its Cholesky factor and the TaskLQ of A = J L^-T,
//   N v = L^-T (I - Q_A^T Q_A) L^T v, since W^-1 J^T (J W^-1 J^T)^-1 J = L^-T A^T (A A^T)^-1 A L^T.
// hs-pinv damps in the Euclidean metric, every other method in the inertia metric W = M, in which
// the term dissipates the self-motion's kinetic energy (docs/methods.md gives the choice per method).
#pragma once

#include <Eigen/Core>

#include "solvers/kernels/linalg.hpp"
#include "solvers/options.hpp"
#include "solvers/stage.hpp"
#include "solvers/status.hpp"

namespace rrb {

inline constexpr const char* kDampingDoc =
    "null-space damping k (1/s): adds -k N q_dot, N a projector onto the null space of J (the task stays "
    "exact); 0 is the published method (docs/methods.md, Null-space damping)";

// The `damping` option, declared the same way by every method that has it.
template <class O>
void declare_damping(OptionBinder<O>& b, double O::*field) {
  b.real("damping", field, kDampingDoc, Range::at_least(0.0));
}

// qdd <- qdd - k (I - J^+ J) qd, with lq the factorisation of J (m x n). Nothing when k = 0.
void add_null_space_damping(const TaskLQ& lq, const Eigen::Ref<const Eigen::VectorXd>& qd, double k,
                            Eigen::Ref<Eigen::VectorXd> qdd);

// qdd <- qdd - k (I - W^-1 J^T (J W^-1 J^T)^-1 J) qd, with llt the Cholesky factor of W (n x n) and
// lq the factorisation of J L^-T. `work` (n) is overwritten. Nothing when k = 0.
void add_null_space_damping(const Cholesky& llt, const TaskLQ& lq, const Eigen::Ref<const Eigen::VectorXd>& qd,
                            double k, Eigen::Ref<Eigen::VectorXd> qdd, Eigen::Ref<Eigen::VectorXd> work);

// The inertia-weighted term for a method that holds no factorisation of M: factorises M and J L^-T
// itself, into buffers sized by resize(n, m).
class InertiaNullSpaceDamping {
 public:
  void resize(int n, int m);
  // qdd <- qdd - k (I - M^-1 J^T (J M^-1 J^T)^-1 J) q_dot at the stage s; Status::singular when M is
  // not positive definite or J M^-1 J^T is singular (qdd is then untouched). Nothing when k = 0.
  StepResult add(const StageData& s, double k, Ref<VectorXd> qdd);

 private:
  Cholesky llt_;              // M = L L^T
  MatrixXd g_;                // n x m, L^-1 J^T
  MatrixXd jl_;               // m x n, J L^-T
  TaskLQ lq_;                 // of J L^-T
  VectorXd work_;             // n
};

}  // namespace rrb
