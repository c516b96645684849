// The exact Hessian of the Lagrangian (transcription.hpp, "Derivatives"): its structure and values,
// from the model's second derivatives (TranscriptionModel: hyper-dual passes over the planar
// chain's recursions, nested duals through the spatial templates) mapped onto the variables.
#include <map>

#include "solvers/kernels/transcription.hpp"

namespace rrb {

// The buffers of the Hessian's assembly, sized once per transcription.
struct Transcription::AdBuffers {
  explicit AdBuffers(int n, int m) : H(3 * n, 3 * n), Hq(n, n), D(n, n), w(n), mu(n), e(m) {}
  MatrixXd H, Hq, D;
  VectorXd w, mu, e;
};

void Transcription::build_hessian_structure() {
  ad_ = std::make_shared<AdBuffers>(n_, m_);
  std::map<std::pair<int, int>, int> index;
  auto slot = [&](int r, int c) {  // r >= c
    const auto [it, fresh] = index.try_emplace({r, c}, static_cast<int>(hstructure_.size()));
    if (fresh) hstructure_.push_back({r, c});
    return it->second;
  };
  // An n x n block between the variables of nodes a (rows) and b (columns): slots where lower.
  auto block = [&](int a, int b, std::vector<int>& out) {
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j) {
        const int r = var(a) + i, c = var(b) + j;
        out.push_back(r >= c ? slot(r, c) : -1);
      }
  };
  const int N = intervals();
  hess_track_.assign(static_cast<std::size_t>(N + 1), {});
  for (int k = 1; k <= N; ++k) block(k, k, hess_track_[static_cast<std::size_t>(k)]);
  for (Continuity& c : cont_) {
    c.hess_qq.clear();
    c.hess_lq.clear();
    block(c.node, c.node, c.hess_qq);
    for (int r = 0; r < m_; ++r)
      for (int j = 0; j < n_; ++j) c.hess_lq.push_back(slot(c.lambda + r, var(c.node) + j));
  }
  for (TorquePoint& e : points_) {
    e.hess.clear();
    const int cols = static_cast<int>(e.cols.size());
    for (int ma = 0; ma < cols; ++ma)
      for (int ja = 0; ja < n_; ++ja)
        for (int mb = 0; mb < cols; ++mb)
          for (int jb = 0; jb < n_; ++jb) {
            const int r = var(e.cols[static_cast<std::size_t>(ma)]) + ja;
            const int c = var(e.cols[static_cast<std::size_t>(mb)]) + jb;
            e.hess.push_back(r >= c ? slot(r, c) : -1);
          }
  }
  hess_u_.clear();
  if (objective_ == PathObjective::sum_squares)
    for (const TorquePoint& e : points_)
      for (int i = 0; i < n_; ++i) hess_u_.push_back(slot(e.u + i, e.u + i));
}

void Transcription::hessian_values(const VectorXd& x, double obj_factor, const VectorXd& lambda,
                                   Ref<VectorXd> v) const {
  v.setZero();
  if (hstructure_.empty() || !ad_) return;
  fill_q(x, q_);
  AdBuffers& ad = *ad_;
  const TranscriptionModel& model = *model_;
  auto add_block = [&](const std::vector<int>& idx, const MatrixXd& B) {
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j < n_; ++j)
        if (const int s = idx[static_cast<std::size_t>(i * n_ + j)]; s >= 0) v[s] += B(i, j);
  };
  const int N = intervals();
  for (int k = 1; k <= N; ++k) {
    const auto lk = lambda.segment(m_ * (k - 1), m_);
    if (lk.isZero(0.0)) continue;
    model.residual_hessian(q_.col(k), des_[static_cast<std::size_t>(k)], lk, ad.Hq);
    add_block(hess_track_[static_cast<std::size_t>(k)], ad.Hq);
  }
  for (const Continuity& c : cont_) {
    // g = qd^- - qd^+ - J(q_b)^T lambda_b: only the last term is nonlinear.
    ad.mu = -lambda.segment(c.row, n_);
    const auto lb = x.segment(c.lambda, m_);
    model.jt_hessian(q_.col(c.node), ad.mu, lb, ad.Hq);
    add_block(c.hess_qq, ad.Hq);
    // d^2 / d lambda_r d q_j of mu^T J^T lambda_b = sum_i mu_i d J_{r,i} / d q_j.
    for (int r = 0; r < m_; ++r) {
      ad.e.setZero();
      ad.e[r] = 1.0;
      model.jt_derivative(q_.col(c.node), ad.e, ad.D);
      for (int j = 0; j < n_; ++j) v[c.hess_lq[static_cast<std::size_t>(r * n_ + j)]] += ad.mu.dot(ad.D.col(j));
    }
  }
  const bool peak = objective_ == PathObjective::peak;
  const VectorXd& tau_max = p_->robot.tau_max();
  const VectorXd& tau_min = p_->robot.tau_min();
  for (const TorquePoint& e : points_) {
    // The rows' multipliers over the limits: lambda^T g = w^T tau + (terms linear in s or u).
    bool any = false;
    for (int i = 0; i < n_; ++i) {
      ad.w[i] = lambda[e.row + i] / tau_max[i];
      if (peak) ad.w[i] += lambda[e.row + n_ + i] / -tau_min[i];
      any = any || ad.w[i] != 0.0;
    }
    if (!any) continue;
    apply(e.qd, q_, qd_);
    apply(e.qdd, q_, qdd_);
    model.torque_hessian(q_.col(e.node), qd_, qdd_, ad.w, ad.H);
    // z = C x_cols with z_A = c_A[m] q_m, A in (q, qd, qdd): H_cols(ma ja, mb jb) = sum_AB cA cB H_z.
    const std::size_t cols = e.cols.size();
    const std::vector<double>* c[3] = {&e.cq, &e.cqd, &e.cqdd};
    std::size_t idx = 0;
    for (std::size_t ma = 0; ma < cols; ++ma)
      for (int ja = 0; ja < n_; ++ja)
        for (std::size_t mb = 0; mb < cols; ++mb)
          for (int jb = 0; jb < n_; ++jb, ++idx) {
            const int s = e.hess[idx];
            if (s < 0) continue;
            double h = 0.0;
            for (int A = 0; A < 3; ++A) {
              const double ca = (*c[A])[ma];
              if (ca == 0.0) continue;
              for (int B = 0; B < 3; ++B) {
                const double cb = (*c[B])[mb];
                if (cb != 0.0) h += ca * cb * ad.H(A * n_ + ja, B * n_ + jb);
              }
            }
            v[s] += h;
          }
  }
  if (!peak) {
    std::size_t k = 0;
    for (const TorquePoint& e : points_)
      for (int i = 0; i < n_; ++i, ++k)
        v[hess_u_[k]] += obj_factor * 2.0 * std::pow(tau_max[i] / limit(i, x[e.u + i]), 2);
  }
}

}  // namespace rrb
