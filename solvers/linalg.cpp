#include "solvers/linalg.hpp"

#include <cmath>

namespace rrb {

double TaskLQ::factorise(const Eigen::Ref<const Eigen::Matrix<double, 2, Eigen::Dynamic>>& J) {
  l11_ = J.row(0).norm();
  if (!(l11_ > 0.0)) return 0.0;
  q1_ = J.row(0).transpose() / l11_;
  l21_ = q1_.dot(J.row(1));
  q2_ = J.row(1).transpose() - l21_ * q1_;
  const double c = q1_.dot(q2_);  // re-orthogonalise once ("twice is enough")
  q2_ -= c * q1_;
  l21_ += c;
  l22_ = q2_.norm();
  if (!(l22_ > 0.0)) return 0.0;
  q2_ /= l22_;
  // Singular values of L (those of J): s1 s2 = |det L|, s1^2 + s2^2 = |L|_F^2.
  const double det = l11_ * l22_;
  const double fro2 = l11_ * l11_ + l21_ * l21_ + l22_ * l22_;
  const double smax2 = 0.5 * (fro2 + std::sqrt(std::max(0.0, fro2 * fro2 - 4.0 * det * det)));
  const double smax = std::sqrt(smax2);
  return (det / smax) / smax;
}

void TaskLQ::min_norm_solve(const Eigen::Vector2d& b, Eigen::Ref<Eigen::VectorXd> x) const {
  // J x = L Q x = b with x in the row space: x = Q^T y, L y = b.
  const double y1 = b[0] / l11_;
  const double y2 = (b[1] - l21_ * y1) / l22_;
  x = y1 * q1_ + y2 * q2_;
}

}  // namespace rrb
