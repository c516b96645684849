#include "solvers/kernels/lp_certificate.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace rrb {

LpCertificate lp_duality_certificate(const Robot& robot, const StageData& s, const Ref<const VectorXd>& qdd) {
  const int n = robot.dof();
  const int m = static_cast<int>(s.J.rows());
  const int want = n + 1 - m;  // active torque rows at a generic vertex
  const VectorXd tau = s.M * qdd + s.h;
  double t = 0.0;
  for (int i = 0; i < n; ++i)
    t = std::max(t, tau[i] >= 0 ? tau[i] / robot.tau_max()[i] : -tau[i] / std::abs(robot.tau_min()[i]));
  MatrixXd K = MatrixXd::Zero(n + 1, n + 1);  // columns: the gradients of J's rows and the active rows
  VectorXd gk(want);
  K.topLeftCorner(n, m) = s.J.transpose();
  int active = 0;
  for (int k = 0; k < 2 * n; ++k) {
    const int i = k % n;
    const double sign = k < n ? 1.0 : -1.0;
    const double limit = k < n ? robot.tau_max()[i] : std::abs(robot.tau_min()[i]);
    const double value = sign * tau[i] / limit;  // tau'_i on that side
    if (std::abs(value - t) > 1e-9 * std::max(1.0, t)) continue;
    if (active == want) return {};  // degenerate: more active rows than a vertex needs
    K.block(0, m + active, n, 1) = sign * s.M.row(i).transpose() / limit;
    K(n, m + active) = -1.0;
    gk[active] = -sign * s.h[i] / limit;
    ++active;
  }
  if (active != want) return {};
  VectorXd c = VectorXd::Zero(n + 1);
  c[n] = 1.0;
  const Eigen::FullPivLU<MatrixXd> lu(K);
  if (!lu.isInvertible()) return {};
  const VectorXd y = lu.solve(-c);  // (nu, mu)
  LpCertificate cert;
  cert.generic = true;
  cert.peak = t;
  cert.min_mu = y.tail(want).minCoeff();
  cert.dual = -s.b.dot(y.head(m)) - gk.dot(y.tail(want));
  return cert;
}

}  // namespace rrb
