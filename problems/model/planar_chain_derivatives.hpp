// Derivatives of the planar chain's dynamics and of J^T lambda, beside the model they differentiate:
// a templated copy of the Newton-Euler recursion and of J(q)^T lambda that runs on the dual numbers
// of dual.hpp, and the first and second derivatives built on it. The whole-path transcription
// (solvers/kernels/transcription.hpp) uses them for its exact Jacobian and Hessian.
#pragma once

#include <vector>

#include "problems/model/dual.hpp"
#include "problems/model/planar_chain.hpp"

namespace rrb {

// Buffers of the templated recursion, sized once.
template <class S>
struct NeBuffers {
  explicit NeBuffers(int n) : q(n), qd(n), qdd(n), tau(n), c(n), s(n), omega(n), alpha(n), ax(n + 1), ay(n + 1) {}
  std::vector<S> q, qd, qdd, tau, c, s, omega, alpha, ax, ay;
};

// Planar Newton-Euler, the same recursion as rrb::inverse_dynamics (planar_chain.cpp) written on
// scalar components so that it runs on Dual.
template <class S>
void newton_euler(const PlanarChain& ch, NeBuffers<S>& b) {
  using std::cos;
  using std::sin;
  const int n = ch.dof();
  S phi{}, omega{}, alpha{};
  // The base accelerates at -g, which puts gravity into every link's inertial force.
  b.ax[0] = S{-ch.gravity.x()};
  b.ay[0] = S{-ch.gravity.y()};
  for (int i = 0; i < n; ++i) {
    phi += b.q[i];
    omega += b.qd[i];
    alpha += b.qdd[i];
    b.c[i] = cos(phi);
    b.s[i] = sin(phi);
    b.omega[i] = omega;
    b.alpha[i] = alpha;
    const double l = ch.links[i].length;
    const S w2 = omega * omega;
    // a_{i+1} = a_i + l (alpha perp(u) - omega^2 u), perp(u) = (-sin, cos).
    b.ax[i + 1] = b.ax[i] + l * (-(alpha * b.s[i]) - w2 * b.c[i]);
    b.ay[i + 1] = b.ay[i] + l * (alpha * b.c[i] - w2 * b.s[i]);
  }
  S fx{}, fy{}, moment{};
  for (int i = n - 1; i >= 0; --i) {
    const Link& L = ch.links[i];
    const S w2 = b.omega[i] * b.omega[i];
    const S acx = b.ax[i] + L.com * (-(b.alpha[i] * b.s[i]) - w2 * b.c[i]);
    const S acy = b.ay[i] + L.com * (b.alpha[i] * b.c[i] - w2 * b.s[i]);
    const S fnx = fx, fny = fy;
    fx = L.mass * acx + fnx;
    fy = L.mass * acy + fny;
    // moment_i = moment_{i+1} + I alpha + (com u) x f + ((l - com) u) x f_next
    moment = moment + L.inertia * b.alpha[i] + L.com * (b.c[i] * fy - b.s[i] * fx) +
             (L.length - L.com) * (b.c[i] * fny - b.s[i] * fnx);
    b.tau[i] = moment;
  }
}

// out_j = (J(q)^T lambda)_j, J_{:,j} = perp(tip - p_j) (planar_chain.cpp).
template <class S>
void jacobian_transpose_times(const PlanarChain& ch, const std::vector<S>& q, const Vector2d& lambda,
                              std::vector<S>& px, std::vector<S>& py, std::vector<S>& out) {
  using std::cos;
  using std::sin;
  const int n = ch.dof();
  S phi{};
  px[0] = S{};
  py[0] = S{};
  for (int i = 0; i < n; ++i) {
    phi += q[i];
    px[i + 1] = px[i] + ch.links[i].length * cos(phi);
    py[i + 1] = py[i] + ch.links[i].length * sin(phi);
  }
  for (int j = 0; j < n; ++j) out[j] = lambda.x() * (-(py[n] - py[j])) + lambda.y() * (px[n] - px[j]);
}

// Buffers of jacobian_transpose_times, sized once.
template <class S>
struct JtBuffers {
  explicit JtBuffers(int n) : q(n), px(n + 1), py(n + 1), out(n) {}
  std::vector<S> q, px, py, out;
};

// d (J(q)^T lambda) / d q (n x n) by forward differentiation.
void jacobian_transpose_derivative(const PlanarChain& ch, const Ref<const VectorXd>& q, const Vector2d& lambda,
                                   Ref<MatrixXd> d, JtBuffers<Dual>& jb);

// d tau / d (q, qd, qdd) at one state (n x n each), by forward-mode differentiation; the buffered
// form allocates nothing.
void inverse_dynamics_derivatives(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                                  const Ref<const VectorXd>& qdd, Ref<MatrixXd> dq, Ref<MatrixXd> dqd,
                                  Ref<MatrixXd> dqdd, NeBuffers<Dual>& b);
void inverse_dynamics_derivatives(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                                  const Ref<const VectorXd>& qdd, Ref<MatrixXd> dq, Ref<MatrixXd> dqd,
                                  Ref<MatrixXd> dqdd);

// H (3n x 3n) = the Hessian of w^T tau(z) in z = (q, qd, qdd), by hyper-dual passes over the lower
// triangle; the (qdd, qdd) and (qd, qdd) blocks are zero (tau = M(q) qdd + h(q, qd)) and skipped.
void weighted_dynamics_hessian(const PlanarChain& c, const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                               const Ref<const VectorXd>& qdd, const Ref<const VectorXd>& w, Ref<MatrixXd> H,
                               NeBuffers<HDual>& b);

}  // namespace rrb
