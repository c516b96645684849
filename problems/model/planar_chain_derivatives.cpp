#include "problems/model/planar_chain_derivatives.hpp"

namespace rrb {

// d (J(q)^T lambda) / d q (n x n) by forward differentiation.
void jacobian_transpose_derivative(const PlanarChain& ch, const Ref<const VectorXd>& q, const Vector2d& lambda,
                                   Ref<MatrixXd> d, JtBuffers<Dual>& jb) {
  const int n = ch.dof();
  std::vector<Dual>&qq = jb.q, &px = jb.px, &py = jb.py, &out = jb.out;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) qq[i] = {q[i], i == j ? 1.0 : 0.0};
    jacobian_transpose_times(ch, qq, lambda, px, py, out);
    for (int i = 0; i < n; ++i) d(i, j) = out[i].d;
  }
}

void inverse_dynamics_derivatives(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                                  const Ref<const VectorXd>& qdd, Ref<MatrixXd> dq, Ref<MatrixXd> dqd,
                                  Ref<MatrixXd> dqdd, NeBuffers<Dual>& b) {
  const int n = c.dof();
  for (int which = 0; which < 3; ++which) {
    Ref<MatrixXd>& out = which == 0 ? dq : which == 1 ? dqd : dqdd;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        b.q[i] = {q[i], which == 0 && i == j ? 1.0 : 0.0};
        b.qd[i] = {qd[i], which == 1 && i == j ? 1.0 : 0.0};
        b.qdd[i] = {qdd[i], which == 2 && i == j ? 1.0 : 0.0};
      }
      newton_euler(c, b);
      for (int i = 0; i < n; ++i) out(i, j) = b.tau[i].d;
    }
  }
}

// H (3n x 3n) = the Hessian of w^T tau(z) in z = (q, qd, qdd), by hyper-dual passes over the lower
// triangle; the (qdd, qdd) and (qd, qdd) blocks are zero (tau = M(q) qdd + h(q, qd)) and skipped.
void weighted_dynamics_hessian(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                               const Ref<const VectorXd>& qdd, const Ref<const VectorXd>& w, Ref<MatrixXd> H,
                               NeBuffers<HDual>& b) {
  const int n = c.dof();
  auto seed = [&](int k, double& a, double& bb, int p, int r) {
    a = k == p ? 1.0 : 0.0;
    bb = k == r ? 1.0 : 0.0;
  };
  for (int r = 0; r < 3 * n; ++r)
    for (int p = r; p < 3 * n; ++p) {
      if (r >= n && p >= 2 * n) {  // (qd or qdd, qdd): zero
        H(p, r) = H(r, p) = 0.0;
        continue;
      }
      for (int i = 0; i < n; ++i) {
        b.q[i] = {q[i]};
        b.qd[i] = {qd[i]};
        b.qdd[i] = {qdd[i]};
        seed(i, b.q[i].a, b.q[i].b, p, r);
        seed(n + i, b.qd[i].a, b.qd[i].b, p, r);
        seed(2 * n + i, b.qdd[i].a, b.qdd[i].b, p, r);
      }
      newton_euler(c, b);
      double h = 0.0;
      for (int i = 0; i < n; ++i) h += w[i] * b.tau[i].ab;
      H(p, r) = H(r, p) = h;
    }
}

void inverse_dynamics_derivatives(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                                  const Ref<const VectorXd>& qdd, Ref<MatrixXd> dq, Ref<MatrixXd> dqd,
                                  Ref<MatrixXd> dqdd) {
  NeBuffers<Dual> b(c.dof());
  inverse_dynamics_derivatives(c, q, qd, qdd, dq, dqd, dqdd, b);
}

}  // namespace rrb
