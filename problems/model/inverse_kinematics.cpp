#include "problems/model/inverse_kinematics.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

namespace rrb {

bool project_to_point(const PlanarChain& c, const Vector2d& x_des, VectorXd& q, ChainWorkspace& ws) {
  Matrix2Xd J(2, c.dof());
  Vector2d x;
  for (int it = 0; it < 20; ++it) {
    jacobian(c, q, ws, J, &x);
    const Vector2d e = x_des - x;
    if (e.norm() < 1e-14 * (1.0 + x_des.norm())) return true;
    const Eigen::Matrix2d JJt = J * J.transpose();
    const Eigen::FullPivLU<Eigen::Matrix2d> lu(JJt);
    if (!lu.isInvertible()) return false;
    q += J.transpose() * lu.solve(e);
    if (!q.allFinite()) return false;
  }
  jacobian(c, q, ws, J, &x);
  return (x_des - x).norm() < 1e-10;
}

bool project_to_point(const Robot& r, const PointVector& x_des, VectorXd& q, RobotWorkspace& ws) {
  if (const PlanarChain* c = r.planar()) return project_to_point(*c, x_des, q, *ws.planar);
  PointVector x;
  MatrixXd J;
  for (int it = 0; it < 20; ++it) {
    tip_point(r, q, ws, x, nullptr, &J);
    const VectorXd e = x_des - x;
    if (e.norm() < 1e-14 * (1.0 + x_des.norm())) return true;
    const MatrixXd JJt = J * J.transpose();
    const Eigen::FullPivLU<MatrixXd> lu(JJt);
    if (!lu.isInvertible()) return false;
    q += J.transpose() * lu.solve(e);
    if (!q.allFinite()) return false;
  }
  tip_point(r, q, ws, x);
  return (x_des - x).norm() < 1e-10;
}

bool complete_last_two(const PlanarChain& c, const Ref<const VectorXd>& first, const Vector2d& x, double elbow,
                       VectorXd& q) {
  const int n = c.dof(), d = n - 2;
  q.resize(n);
  double phi = 0.0;
  Vector2d p = Vector2d::Zero();
  for (int i = 0; i < d; ++i) {
    q[i] = first[i];
    phi += first[i];
    p += c.links[i].length * Vector2d(std::cos(phi), std::sin(phi));
  }
  const double a = c.links[d].length, b = c.links[d + 1].length;
  const Vector2d r = x - p;
  const double cos2 = (r.squaredNorm() - a * a - b * b) / (2 * a * b);
  if (!(std::abs(cos2) <= 1.0)) return false;
  const double q2 = (elbow < 0 ? -1.0 : 1.0) * std::acos(cos2);
  const double phi1 = std::atan2(r.y(), r.x()) - std::atan2(b * std::sin(q2), a + b * std::cos(q2));
  q[d] = phi1 - phi;
  q[d + 1] = q2;
  return true;
}

VectorXd min_norm_rates(const PlanarChain& c, const Ref<const VectorXd>& q, const Vector2d& xd, ChainWorkspace& ws) {
  Matrix2Xd J(2, c.dof());
  jacobian(c, q, ws, J);
  const Eigen::Matrix2d JJt = J * J.transpose();
  return J.transpose() * JJt.ldlt().solve(xd);
}

}  // namespace rrb
