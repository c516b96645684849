// An optimality certificate for the local infinity-norm LP (inf_norm_lp.hpp) at a returned q_ddot,
// by LP duality, independent of the solver that found it: lp-inf-local's tests check its optima
// with it, and the micro-benchmark settles with it which side of a disagreement with GLPK or CLP
// stopped off the optimum. No method calls it.
#pragma once

#include "solvers/stage.hpp"

namespace rrb {

// At a vertex of the LP in (q_ddot, t), n + 1 - m torque rows are active in the generic case. With
// them, c + [J 0]^T nu + G_active^T mu = 0 is square (c = e_t, rows divided by the limits); its
// solution (full-pivot LU) is dual feasible when mu >= 0, and then the dual objective
// -b^T nu - g_active^T mu is a lower bound on the optimum (weak duality). Equal to the peak that
// q_ddot reaches, which is feasible, it proves that peak optimal.
struct LpCertificate {
  bool generic = false;  // exactly n + 1 - m torque rows active (within 1e-9 of the peak) and the
                         // system invertible; otherwise nothing below is set
  double peak = 0.0;     // max_i |tau'_i| at q_ddot: the t that q_ddot attains
  double min_mu = 0.0;   // the smallest multiplier: >= 0 (to rounding) for a dual feasible point
  double dual = 0.0;     // the dual objective: a lower bound on the optimum when min_mu >= 0
};
LpCertificate lp_duality_certificate(const Robot& robot, const StageData& s, const Ref<const VectorXd>& qdd);

}  // namespace rrb
