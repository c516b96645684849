// The LP-duality certificate of lp-inf-local's optimum, shared by its tests.
#pragma once

#include <Eigen/LU>
#include <cmath>

#include "random_states.hpp"
#include "solvers/stage.hpp"

namespace rrb::testing {

// An optimality certificate for any n, by LP duality: at the returned point take the n - 1 torque
// rows that are active (the generic case; a state with more is reported and skipped), solve
// c + [J 0]^T nu + G_active^T mu = 0 for the multipliers (full-pivot LU, here), and check mu >= 0.
// Then -b^T nu - g_active^T mu is the dual objective of a dual feasible point, a lower bound on the
// optimum (weak duality): equal to the peak reached, it proves that peak optimal.
struct Certificate {
  bool generic = false;  // exactly n - 1 active rows
  double min_mu = 0, dual = 0;
};
inline Certificate duality_certificate(const Problem& p, const StageData& s, const VectorXd& qdd) {
  const int n = p.robot.dof();
  const double t = peak(p.robot, s.M * qdd + s.h);
  MatrixXd K = MatrixXd::Zero(n + 1, n + 1);  // columns: the gradients of J's rows and the active rows
  VectorXd gk(n - 1);
  K.block(0, 0, n, 2) = s.J.transpose();
  int active = 0;
  for (int k = 0; k < 2 * n; ++k) {
    const int i = k % n;
    const double sign = k < n ? 1.0 : -1.0;
    const double limit = k < n ? p.robot.planar()->tau_max[i] : std::abs(p.robot.planar()->tau_min[i]);
    const double value = sign * (s.M.row(i).dot(qdd) + s.h[i]) / limit;  // tau'_i on that side
    if (std::abs(value - t) > 1e-9 * std::max(1.0, t)) continue;
    if (++active > n - 1) return {};
    K.block(0, 1 + active, n, 1) = sign * s.M.row(i).transpose() / limit;
    K(n, 1 + active) = -1.0;
    gk[active - 1] = -sign * s.h[i] / limit;
  }
  if (active != n - 1) return {};
  VectorXd c = VectorXd::Zero(n + 1);
  c[n] = 1.0;
  const Eigen::FullPivLU<MatrixXd> lu(K);
  if (!lu.isInvertible()) return {};
  const VectorXd y = lu.solve(-c);  // (nu, mu)
  Certificate cert;
  cert.generic = true;
  cert.min_mu = y.tail(n - 1).minCoeff();
  cert.dual = -s.b.dot(y.head(2)) - gk.dot(y.tail(n - 1));
  return cert;
}

}  // namespace rrb::testing
