// TranscriptionModel's second derivatives (transcription_model.hpp), for the exact Hessian of the
// whole-path transcription's Lagrangian (transcription_hessian.cpp). One forward-over-forward pass
// per lower-triangle entry (r, p): the planar chain's scalar recursions on HDual, the spatial
// templates on Dual2 = DualT<Dual>, seeded with direction p in the inner derivative and r in the
// outer one, so that every result's x.d.d is its mixed second derivative in (q_p, q_r).
#include <Eigen/Geometry>

#include "problems/model/dual.hpp"
#include "problems/model/planar_chain_derivatives.hpp"
#include "problems/model/spatial_templates.hpp"
#include "solvers/kernels/transcription_model.hpp"

namespace rrb {
namespace {

using VectorXdual2 = Eigen::Matrix<Dual2, Eigen::Dynamic, 1>;

// x + e1 (along_p) + e2 (along_r): the seed of one variable for the pair (p, r).
Dual2 seeded(double x, bool along_p, bool along_r) { return {Dual(x, along_p ? 1.0 : 0.0), Dual(along_r ? 1.0 : 0.0)}; }

}  // namespace

struct TranscriptionModel::SecondBuffers {
  SecondBuffers(const PlanarChain* planar, const SpatialChain* c) {
    if (planar) {
      ne = std::make_unique<NeBuffers<HDual>>(planar->dof());
      jt = std::make_unique<JtBuffers<HDual>>(planar->dof());
    }
    if (c) {
      const int n = c->dof();
      ws = std::make_unique<SpatialWorkspaceT<Dual2>>(*c);
      q.resize(n);
      qd.resize(n);
      qdd.resize(n);
      tau.resize(n);
      out.resize(static_cast<std::size_t>(n));
    }
  }
  std::unique_ptr<NeBuffers<HDual>> ne;   // planar
  std::unique_ptr<JtBuffers<HDual>> jt;   // planar
  std::unique_ptr<SpatialWorkspaceT<Dual2>> ws;  // spatial
  VectorXdual2 q, qd, qdd, tau;
  std::vector<Dual2> out;
};

TranscriptionModel::SecondBuffers& TranscriptionModel::second() const {
  if (!b2_) b2_ = std::make_shared<SecondBuffers>(planar_, spatial_);
  return *b2_;
}

void TranscriptionModel::residual_hessian(const Ref<const VectorXd>& q, const PathPoint& des,
                                          const Ref<const VectorXd>& lambda, Ref<MatrixXd> H) const {
  SecondBuffers& b = second();
  if (planar_) {
    // r = tip(q) - des.x; the tip is the recursion's last position.
    JtBuffers<HDual>& jb = *b.jt;
    for (int r = 0; r < n_; ++r)
      for (int p = r; p < n_; ++p) {
        for (int i = 0; i < n_; ++i) jb.q[i] = {q[i], i == p ? 1.0 : 0.0, i == r ? 1.0 : 0.0, 0.0};
        jacobian_transpose_times(*planar_, jb.q, Vector2d::Zero(), jb.px, jb.py, jb.out);
        H(p, r) = H(r, p) = lambda[0] * jb.px[n_].ab + lambda[1] * jb.py[n_].ab;
      }
    return;
  }
  for (int r = 0; r < n_; ++r)
    for (int p = r; p < n_; ++p) {
      for (int i = 0; i < n_; ++i) b.q[i] = seeded(q[i], i == p, i == r);
      spatial_kinematics(*spatial_, b.q, *b.ws);
      const SpatialWorkspaceT<Dual2>& w = *b.ws;
      Dual2 h = lambda[0] * w.p_tip[0] + lambda[1] * w.p_tip[1] + lambda[2] * w.p_tip[2];
      if (pose()) {
        // r_o = 1/2 vee(E - E^T), E = R_des^T R: linear in R's entries.
        auto E = [&](int a, int c) {
          return des.R(0, a) * w.R_tip(0, c) + des.R(1, a) * w.R_tip(1, c) + des.R(2, a) * w.R_tip(2, c);
        };
        h += 0.5 * (lambda[3] * (E(2, 1) - E(1, 2)) + lambda[4] * (E(0, 2) - E(2, 0)) + lambda[5] * (E(1, 0) - E(0, 1)));
      }
      H(p, r) = H(r, p) = h.d.d;
    }
}

void TranscriptionModel::jt_hessian(const Ref<const VectorXd>& q, const Ref<const VectorXd>& mu,
                                    const Ref<const VectorXd>& lb, Ref<MatrixXd> H) const {
  SecondBuffers& b = second();
  if (planar_) {
    JtBuffers<HDual>& jb = *b.jt;
    const Vector2d l(lb[0], lb[1]);
    for (int r = 0; r < n_; ++r)
      for (int p = r; p < n_; ++p) {
        for (int i = 0; i < n_; ++i) jb.q[i] = {q[i], i == p ? 1.0 : 0.0, i == r ? 1.0 : 0.0, 0.0};
        jacobian_transpose_times(*planar_, jb.q, l, jb.px, jb.py, jb.out);
        double h = 0.0;
        for (int i = 0; i < n_; ++i) h += mu[i] * jb.out[static_cast<std::size_t>(i)].ab;
        H(p, r) = H(r, p) = h;
      }
    return;
  }
  for (int r = 0; r < n_; ++r)
    for (int p = r; p < n_; ++p) {
      for (int i = 0; i < n_; ++i) b.q[i] = seeded(q[i], i == p, i == r);
      spatial_kinematics(*spatial_, b.q, *b.ws);
      spatial_jacobian_transpose_times(*spatial_, *b.ws, lb, b.out);
      double h = 0.0;
      for (int i = 0; i < n_; ++i) h += mu[i] * b.out[static_cast<std::size_t>(i)].d.d;
      H(p, r) = H(r, p) = h;
    }
}

void TranscriptionModel::torque_hessian(const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                                        const Ref<const VectorXd>& qdd, const Ref<const VectorXd>& w,
                                        Ref<MatrixXd> H) const {
  SecondBuffers& b = second();
  if (planar_) {
    weighted_dynamics_hessian(*planar_, q, qd, qdd, w, H, *b.ne);
    return;
  }
  const int n = n_;
  H.setZero();
  const auto weighted = [&] {
    double h = 0.0;
    for (int i = 0; i < n; ++i) h += w[i] * b.tau[i].d.d;
    return h;
  };
  // (q, qd) x (q, qd): z_p and z_r of z = (q, qd), one pass per pair.
  for (int r = 0; r < 2 * n; ++r)
    for (int p = r; p < 2 * n; ++p) {
      for (int i = 0; i < n; ++i) {
        b.q[i] = seeded(q[i], i == p, i == r);
        b.qd[i] = seeded(qd[i], n + i == p, n + i == r);
        b.qdd[i] = Dual2(qdd[i]);
      }
      spatial_rnea_body(*spatial_, b.q, b.qd, &b.qdd, *b.ws, b.tau);
      H(p, r) = H(r, p) = weighted();
    }
  // (q, qdd): d^2 (w^T tau) / d q_p d qdd_k = (dM/dq_p w)_k (M symmetric): q_p in the inner
  // direction and qdd along w in the outer one give it for every k in one pass.
  for (int p = 0; p < n; ++p) {
    for (int i = 0; i < n; ++i) {
      b.q[i] = seeded(q[i], i == p, false);
      b.qd[i] = Dual2(qd[i]);
      b.qdd[i] = Dual2(Dual(qdd[i]), Dual(w[i]));
    }
    spatial_rnea_body(*spatial_, b.q, b.qd, &b.qdd, *b.ws, b.tau);
    for (int k = 0; k < n; ++k) H(p, 2 * n + k) = H(2 * n + k, p) = b.tau[k].d.d;
  }
}

}  // namespace rrb
