// Small linear-algebra pieces shared by methods; allocation-free on pre-sized buffers.
#pragma once

#include <Eigen/Core>

namespace rrb {

// LQ factorisation of a full-row-rank 2 x n matrix, J = L Q with L lower triangular (2 x 2) and the
// rows of Q orthonormal, by Gram-Schmidt with one re-orthogonalisation (exact to rounding for two
// rows). Gives the minimum-norm solution of J x = b without forming J J^T, so the condition number
// is that of J, not its square.
class TaskLQ {
 public:
  explicit TaskLQ(int n = 0) : q1_(n), q2_(n) {}
  void resize(int n) {
    q1_.resize(n);
    q2_.resize(n);
  }
  // Factorises J; returns sigma_min / sigma_max of J (0 when a row vanishes).
  double factorise(const Eigen::Ref<const Eigen::Matrix<double, 2, Eigen::Dynamic>>& J);
  // x = J^+ b, the minimum-norm solution (after factorise()).
  void min_norm_solve(const Eigen::Vector2d& b, Eigen::Ref<Eigen::VectorXd> x) const;
  const Eigen::VectorXd& row0() const { return q1_; }  // orthonormal basis of the row space of J
  const Eigen::VectorXd& row1() const { return q2_; }

 private:
  Eigen::VectorXd q1_, q2_;
  double l11_ = 0.0, l21_ = 0.0, l22_ = 0.0;
};

}  // namespace rrb
