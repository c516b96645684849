#include "solvers/kernels/null_space_damping.hpp"

namespace rrb {

void add_null_space_damping(const TaskLQ& lq, const Eigen::Ref<const Eigen::VectorXd>& qd, double k,
                            Eigen::Ref<Eigen::VectorXd> qdd) {
  if (k == 0.0) return;  // the published method, untouched
  // (I - J^+ J) qd = qd - Q^T (Q qd): Q^T's columns are an orthonormal basis of J's row space.
  TaskVector y(lq.basis().cols());
  y.noalias() = lq.basis().transpose() * qd;
  y *= k;
  qdd -= k * qd;
  qdd.noalias() += lq.basis() * y;
}

void add_null_space_damping(const Cholesky& llt, const TaskLQ& lq, const Eigen::Ref<const Eigen::VectorXd>& qd,
                            double k, Eigen::Ref<Eigen::VectorXd> qdd, Eigen::Ref<Eigen::VectorXd> work) {
  if (k == 0.0) return;
  // N qd = L^-T (I - Q_A^T Q_A) L^T qd, A = J L^-T (see the header).
  work.noalias() = llt.matrixU() * qd;  // L^T qd
  TaskVector y(lq.basis().cols());
  y.noalias() = lq.basis().transpose() * work;
  work.noalias() -= lq.basis() * y;
  llt.matrixU().solveInPlace(work);  // L^-T
  qdd -= k * work;
}

void InertiaNullSpaceDamping::resize(int n, int m) {
  llt_.resize(n);
  g_.resize(n, m);
  jl_.resize(m, n);
  lq_.resize(n, m);
  work_.resize(n);
}

StepResult InertiaNullSpaceDamping::add(const StageData& s, double k, Ref<VectorXd> qdd) {
  if (k == 0.0) return {};
  if (!llt_.compute(s.M)) return StepResult::failure(Status::singular, "M is not positive definite (Cholesky failed)");
  g_ = s.J.transpose();
  for (int c = 0; c < s.m; ++c) llt_.matrixL().solveInPlace(g_.col(c));  // L^-1 J^T
  jl_ = g_.transpose();
  if (!(lq_.factorise(jl_) > 0.0))
    return StepResult::failure(Status::singular, "J M^-1 J^T is singular in the damping term");
  add_null_space_damping(llt_, lq_, s.qd, k, qdd, work_);
  return {};
}

}  // namespace rrb
