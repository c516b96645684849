#include "solvers/kernels/inf_norm_lp.hpp"

namespace rrb {

InfNormLp::InfNormLp(const Robot& robot, int m)
    : robot_(&robot),
      n_(robot.dof()),
      m_(m),
      C_(MatrixXd::Zero(m + 2 * robot.dof(), robot.dof() + 1)),
      lo_(m + 2 * robot.dof()),
      hi_(m + 2 * robot.dof()),
      tau_(robot.dof()),
      tn_(robot.dof()) {}

void InfNormLp::set_stage(const StageData& s) {
  const int n = n_, m = m_;
  constexpr double kInf = 1e20;  // Ipopt's "no bound"
  C_.block(0, 0, m, n) = s.J;
  lo_.head(m) = s.b;
  hi_.head(m) = s.b;
  for (int i = 0; i < n; ++i) {
    C_.block(m + i, 0, 1, n) = s.M.row(i);
    C_(m + i, n) = -robot_->tau_max()[i];
    C_.block(m + n + i, 0, 1, n) = -s.M.row(i);
    C_(m + n + i, n) = robot_->tau_min()[i];  // -|tau_min_i|
    lo_[m + i] = -kInf;
    hi_[m + i] = -s.h[i];
    lo_[m + n + i] = -kInf;
    hi_[m + n + i] = s.h[i];
  }
}

void InfNormLp::set_stage_scaled(const StageData& s, Ref<MatrixXd> A, Ref<VectorXd> b, Ref<MatrixXd> G,
                                 Ref<VectorXd> g) const {
  const int n = n_;
  A.leftCols(n) = s.J;
  A.col(n).setZero();
  b = s.b;
  for (int i = 0; i < n; ++i) {
    const double up = robot_->tau_max()[i], down = -robot_->tau_min()[i];
    G.row(i).head(n) = s.M.row(i) / up;
    g[i] = -s.h[i] / up;
    G.row(n + i).head(n) = -s.M.row(i) / down;
    g[n + i] = s.h[i] / down;
  }
  G.col(n).setConstant(-1.0);
}

double InfNormLp::peak_of(const StageData& s, const Ref<const VectorXd>& qdd) const {
  tau_.noalias() = s.M * qdd;
  tau_ += s.h;
  normalised_torque(*robot_, tau_, tn_);
  return tn_.cwiseAbs().maxCoeff();
}

NlpProblem InfNormLp::as_nlp() const {
  NlpProblem p;
  const int nv = n_ + 1, m = m_ + 2 * n_;
  p.n = nv;
  p.m = m;
  p.linear = true;
  p.x_lo = VectorXd::Constant(nv, -1e20);
  p.x_hi = VectorXd::Constant(nv, 1e20);
  p.x_lo[n_] = 0.0;  // t >= 0
  p.g_lo = VectorXd::Zero(m);
  p.g_hi = VectorXd::Zero(m);
  p.x0 = VectorXd::Zero(nv);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < nv; ++c) p.jacobian_structure.push_back({r, c});
  const int last = n_;
  p.f = [last](const VectorXd& x) { return x[last]; };
  p.grad_f = [last](const VectorXd&, Ref<VectorXd> g) {
    g.setZero();
    g[last] = 1.0;
  };
  p.g = [this](const VectorXd& x, Ref<VectorXd> g) { g.noalias() = C_ * x; };
  p.jacobian = [this](const VectorXd&, Ref<VectorXd> v) {
    // Row-major, as the structure was declared.
    for (Eigen::Index r = 0, k = 0; r < C_.rows(); ++r)
      for (Eigen::Index c = 0; c < C_.cols(); ++c) v[k++] = C_(r, c);
  };
  return p;
}

void InfNormLp::set_stage(const StageData& s, NlpProblem& nlp) {
  set_stage(s);
  nlp.g_lo = lo_;
  nlp.g_hi = hi_;
}

}  // namespace rrb
