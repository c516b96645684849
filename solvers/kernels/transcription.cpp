#include "solvers/kernels/transcription.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "solvers/kernels/transcription_model.hpp"

namespace rrb {
namespace {

constexpr double kInf = 1e20;  // Ipopt's "no bound"

// Grid: segment ends (0, breakpoints inside (0, duration), duration) and the node times.
std::vector<double> make_grid(const Problem& p, int intervals, std::vector<int>& segment_start) {
  const double T = p.duration;
  if (!(T > 0.0)) throw std::invalid_argument("the problem's duration must be positive");
  // Breakpoints closer than this to 0, to duration or to each other are one cut.
  const double merge = 1e-9 * T;
  std::vector<double> cuts{0.0};
  for (double b : p.path->breaks())
    if (b > merge && b < T - merge && b - cuts.back() > merge) cuts.push_back(b);
  cuts.push_back(T);
  std::vector<double> t{0.0};
  segment_start.clear();
  for (std::size_t s = 0; s + 1 < cuts.size(); ++s) {
    const double a = cuts[s], len = cuts[s + 1] - a;
    const double want = static_cast<double>(intervals > 0 ? intervals : intervals_for(T)) * len / T;
    const int K = std::max(3, static_cast<int>(std::lround(want)));
    segment_start.push_back(static_cast<int>(t.size()) - 1);
    for (int k = 1; k < K; ++k) t.push_back(a + len * k / K);
    t.push_back(cuts[s + 1]);
  }
  segment_start.push_back(static_cast<int>(t.size()) - 1);  // one past: the last node
  return t;
}

}  // namespace

int intervals_for(double duration) {
  return std::max(kMinIntervals, static_cast<int>(std::ceil(duration / kMaxInterval - 1e-9)));
}

std::vector<int> Transcription::union_of(std::initializer_list<const Stencil*> stencils, int extra) {
  std::vector<int> u;
  if (extra >= 1) u.push_back(extra);
  for (const Stencil* s : stencils)
    for (int k : s->node)
      if (k >= 1) u.push_back(k);
  std::sort(u.begin(), u.end());
  u.erase(std::unique(u.begin(), u.end()), u.end());
  return u;
}

Transcription::Transcription(const Problem& problem, int intervals, PathObjective objective, bool exact_hessian)
    : p_(&problem),
      objective_(objective),
      n_(problem.robot.dof()),
      m_(problem.task_dim()),
      model_(std::make_shared<TranscriptionModel>(problem)),
      qd_(problem.robot.dof()),
      qdd_(problem.robot.dof()),
      tau_(problem.robot.dof()),
      dq_(problem.robot.dof(), problem.robot.dof()),
      dqd_(problem.robot.dof(), problem.robot.dof()),
      dqdd_(problem.robot.dof(), problem.robot.dof()),
      J_(problem.task_dim(), problem.robot.dof()),
      tip_(problem.robot.point_dim()),
      jt_(problem.robot.dof()),
      djt_(problem.robot.dof(), problem.robot.dof()) {
  if (intervals < 0) throw std::invalid_argument("the number of intervals must be >= 0");
  std::vector<int> seg;  // first node of every segment, then the last node
  t_ = make_grid(problem, intervals, seg);
  const int N = static_cast<int>(t_.size()) - 1;
  const int nseg = static_cast<int>(seg.size()) - 1;
  q_.resize(n_, N + 1);
  // The desired point (and orientation) at every node; at a breakpoint both sides agree on them.
  for (double t : t_) des_.push_back(problem.path->eval(t));

  auto h_of = [&](int s) { return (t_[seg[s + 1]] - t_[seg[s]]) / (seg[s + 1] - seg[s]); };
  auto central = [&](int k, double h) {
    TorquePoint e;
    e.node = k;
    e.qd = {{k - 1, k + 1}, {-0.5 / h, 0.5 / h}, 0.0};
    e.qdd = {{k - 1, k, k + 1}, {1 / (h * h), -2 / (h * h), 1 / (h * h)}, 0.0};
    return e;
  };
  auto backward_qd = [](int k, double h) { return Stencil{{k, k - 1, k - 2}, {1.5 / h, -2 / h, 0.5 / h}, 0.0}; };
  auto forward_qd = [](int k, double h) { return Stencil{{k, k + 1, k + 2}, {-1.5 / h, 2 / h, -0.5 / h}, 0.0}; };
  auto one_sided = [&](int k, double h, int dir) {  // dir -1: backward, +1: forward
    TorquePoint e;
    e.node = k;
    e.qd = dir < 0 ? backward_qd(k, h) : forward_qd(k, h);
    const double h2 = h * h;
    e.qdd = {{k, k + dir, k + 2 * dir, k + 3 * dir}, {2 / h2, -5 / h2, 4 / h2, -1 / h2}, 0.0};
    return e;
  };

  reported_.assign(static_cast<std::size_t>(N + 1), -1);
  for (int s = 0; s < nseg; ++s) {
    const double h = h_of(s);
    const int a = seg[s], b = seg[s + 1];
    if (s == 0) {
      // Start: qd0 imposed, qdd from the Taylor expansions of q_1 and q_2 with q'(0) = qd0.
      TorquePoint e;
      e.node = 0;
      e.qd = {{}, {}, 1.0};
      const double h2 = h * h;
      e.qdd = {{0, 1, 2}, {-3.5 / h2, 4 / h2, -0.5 / h2}, -3 / h};
      reported_[0] = static_cast<int>(points_.size());
      points_.push_back(e);
    } else {
      // Breakpoint a: the right-hand side (the left one was added with the previous segment).
      reported_[static_cast<std::size_t>(a)] = static_cast<int>(points_.size());
      points_.push_back(one_sided(a, h, +1));
      Continuity c;
      c.node = a;
      c.left = backward_qd(a, h_of(s - 1));
      c.right = forward_qd(a, h);
      cont_.push_back(c);
    }
    for (int k = a + 1; k < b; ++k) {
      reported_[static_cast<std::size_t>(k)] = static_cast<int>(points_.size());
      points_.push_back(central(k, h));
    }
    // Segment end: backward formulas (the end node, or the left-hand side of a breakpoint).
    if (s == nseg - 1) reported_[static_cast<std::size_t>(b)] = static_cast<int>(points_.size());
    points_.push_back(one_sided(b, h, -1));
  }

  // Variables and the derivative coefficients of every point.
  nvar_ = N * n_;
  for (Continuity& c : cont_) {
    c.lambda = nvar_;
    nvar_ += m_;
    c.cols = union_of({&c.left, &c.right}, c.node);
    for (int m : c.cols) {
      double w = 0.0;
      for (std::size_t j = 0; j < c.left.node.size(); ++j)
        if (c.left.node[j] == m) w += c.left.w[j];
      for (std::size_t j = 0; j < c.right.node.size(); ++j)
        if (c.right.node[j] == m) w -= c.right.w[j];
      c.c.push_back(w);
    }
  }
  if (objective_ == PathObjective::peak) s_ = nvar_++;
  for (TorquePoint& e : points_) {
    if (objective_ == PathObjective::sum_squares) {
      e.u = nvar_;
      nvar_ += n_;
    }
    e.cols = union_of({&e.qd, &e.qdd}, e.node);
    for (int m : e.cols) {
      double wqd = 0.0, wqdd = 0.0;
      for (std::size_t j = 0; j < e.qd.node.size(); ++j)
        if (e.qd.node[j] == m) wqd += e.qd.w[j];
      for (std::size_t j = 0; j < e.qdd.node.size(); ++j)
        if (e.qdd.node[j] == m) wqdd += e.qdd.w[j];
      e.cq.push_back(m == e.node ? 1.0 : 0.0);
      e.cqd.push_back(wqd);
      e.cqdd.push_back(wqdd);
    }
  }

  // Rows and the Jacobian's structure, block by block, each block row-major.
  int row = 0;
  for (int k = 1; k <= N; ++k) {
    for (int r = 0; r < m_; ++r)
      for (int j = 0; j < n_; ++j) structure_.push_back({row + r, var(k) + j});
    row += m_;
  }
  for (Continuity& c : cont_) {
    c.row = row;
    c.jac = static_cast<int>(structure_.size());
    for (int i = 0; i < n_; ++i) {
      for (int m : c.cols)
        for (int j = 0; j < n_; ++j) structure_.push_back({row + i, var(m) + j});
      for (int r = 0; r < m_; ++r) structure_.push_back({row + i, c.lambda + r});
    }
    row += n_;
  }
  const bool peak = objective_ == PathObjective::peak;
  for (TorquePoint& e : points_) {
    e.row = row;
    e.jac = static_cast<int>(structure_.size());
    const int rows = (peak ? 2 : 1) * n_;
    for (int r = 0; r < rows; ++r) {
      for (int m : e.cols)
        for (int j = 0; j < n_; ++j) structure_.push_back({row + r, var(m) + j});
      structure_.push_back({row + r, peak ? s_ : e.u + r});
    }
    row += rows;
  }
  ncon_ = row;
  if (exact_hessian) build_hessian_structure();
}

double Transcription::limit(int i, double tau) const {
  return tau >= 0.0 ? p_->robot.tau_max()[i] : -p_->robot.tau_min()[i];
}
double Transcription::normalised(int i, double tau) const { return tau / limit(i, tau); }

void Transcription::fill_q(const VectorXd& x, MatrixXd& q) const {
  q.col(0) = p_->q0;
  for (Eigen::Index k = 1; k < q.cols(); ++k) q.col(k) = x.segment(var(static_cast<int>(k)), n_);
}

void Transcription::apply(const Stencil& s, const MatrixXd& q, Ref<VectorXd> out) const {
  out = s.w_qd0 * p_->qd0;
  for (std::size_t j = 0; j < s.node.size(); ++j) out += s.w[j] * q.col(s.node[j]);
}

void Transcription::point_torque(const TorquePoint& e, const MatrixXd& q, VectorXd& qd, VectorXd& qdd,
                                 VectorXd& tau) const {
  apply(e.qd, q, qd);
  apply(e.qdd, q, qdd);
  model_->torque(q.col(e.node), qd, qdd, tau);
}

void Transcription::point_derivatives(const TorquePoint& e, const MatrixXd& q) const {
  apply(e.qd, q, qd_);
  apply(e.qdd, q, qdd_);
  model_->torque_derivatives(q.col(e.node), qd_, qdd_, dq_, dqd_, dqdd_);
}

double Transcription::objective_value(const VectorXd& x) const {
  if (objective_ == PathObjective::peak) return x[s_];
  double f = 0.0;
  for (const TorquePoint& e : points_)
    for (int i = 0; i < n_; ++i) f += std::pow(normalised(i, x[e.u + i] * p_->robot.tau_max()[i]), 2);
  return f;
}

void Transcription::objective_gradient(const VectorXd& x, Ref<VectorXd> grad) const {
  grad.setZero();
  if (objective_ == PathObjective::peak) {
    grad[s_] = 1.0;
    return;
  }
  // u = tau / tau_max, so tau' = u tau_max / lim(u) and d tau'^2 / du = 2 u (tau_max / lim)^2,
  // continuous through u = 0, where it is 0.
  for (const TorquePoint& e : points_)
    for (int i = 0; i < n_; ++i) {
      const double u = x[e.u + i];
      grad[e.u + i] = 2.0 * u * std::pow(p_->robot.tau_max()[i] / limit(i, u), 2);
    }
}

void Transcription::constraints(const VectorXd& x, Ref<VectorXd> g) const {
  fill_q(x, q_);
  const int N = intervals();
  for (int k = 1; k <= N; ++k)
    model_->residual(q_.col(k), des_[static_cast<std::size_t>(k)], g.segment(m_ * (k - 1), m_));
  VectorXd& jt = jt_;
  for (const Continuity& c : cont_) {
    apply(c.left, q_, qd_);
    apply(c.right, q_, qdd_);  // qdd_ as a second velocity buffer
    model_->jacobian(q_.col(c.node), J_);
    jt.noalias() = J_.transpose() * x.segment(c.lambda, m_);
    g.segment(c.row, n_) = qd_ - qdd_ - jt;
  }
  for (const TorquePoint& e : points_) {
    point_torque(e, q_, qd_, qdd_, tau_);
    if (objective_ == PathObjective::peak) {
      const double s = x[s_];
      for (int i = 0; i < n_; ++i) {
        g[e.row + i] = tau_[i] / p_->robot.tau_max()[i] - s;
        g[e.row + n_ + i] = tau_[i] / -p_->robot.tau_min()[i] + s;
      }
    } else {
      for (int i = 0; i < n_; ++i) g[e.row + i] = tau_[i] / p_->robot.tau_max()[i] - x[e.u + i];
    }
  }
}

void Transcription::jacobian_values(const VectorXd& x, Ref<VectorXd> v) const {
  fill_q(x, q_);
  const int N = intervals();
  Eigen::Index idx = 0;
  for (int k = 1; k <= N; ++k) {
    model_->residual_jacobian(q_.col(k), des_[static_cast<std::size_t>(k)], J_);
    for (int r = 0; r < m_; ++r)
      for (int j = 0; j < n_; ++j) v[idx++] = J_(r, j);
  }
  MatrixXd& djt = djt_;
  for (const Continuity& c : cont_) {
    model_->jacobian(q_.col(c.node), J_);
    model_->jt_derivative(q_.col(c.node), x.segment(c.lambda, m_), djt);
    idx = c.jac;
    for (int i = 0; i < n_; ++i) {
      for (std::size_t m = 0; m < c.cols.size(); ++m)
        for (int j = 0; j < n_; ++j) v[idx++] = (i == j ? c.c[m] : 0.0) - (c.cols[m] == c.node ? djt(i, j) : 0.0);
      for (int r = 0; r < m_; ++r) v[idx++] = -J_(r, i);
    }
  }
  const bool peak = objective_ == PathObjective::peak;
  for (const TorquePoint& e : points_) {
    point_derivatives(e, q_);
    idx = e.jac;
    for (int r = 0; r < (peak ? 2 : 1) * n_; ++r) {
      const int i = r % n_;
      const bool upper = r < n_;
      const double scale = upper ? 1.0 / p_->robot.tau_max()[i] : 1.0 / -p_->robot.tau_min()[i];
      for (std::size_t m = 0; m < e.cols.size(); ++m)
        for (int j = 0; j < n_; ++j)
          v[idx++] = scale * (e.cq[m] * dq_(i, j) + e.cqd[m] * dqd_(i, j) + e.cqdd[m] * dqdd_(i, j));
      v[idx++] = peak && !upper ? 1.0 : -1.0;  // s (upper: -1, lower: +1), or u_{e,i}: -1
    }
  }
}

NlpProblem Transcription::nlp() const {
  NlpProblem p;
  p.n = nvar_;
  p.m = ncon_;
  p.x_lo = VectorXd::Constant(nvar_, -kInf);
  p.x_hi = VectorXd::Constant(nvar_, kInf);
  if (s_ >= 0) p.x_lo[s_] = 0.0;
  // A spatial arm's joint ranges bound every node's positions (a planar chain has none).
  if (p_->robot.has_position_limits())
    for (int k = 1; k <= intervals(); ++k)
      for (int j = 0; j < n_; ++j) {
        p.x_lo[var(k) + j] = std::max(-kInf, p_->robot.q_min()[j]);
        p.x_hi[var(k) + j] = std::min(kInf, p_->robot.q_max()[j]);
      }
  p.g_lo = VectorXd::Zero(ncon_);
  p.g_hi = VectorXd::Zero(ncon_);
  if (objective_ == PathObjective::peak)
    for (const TorquePoint& e : points_)
      for (int i = 0; i < n_; ++i) {
        p.g_lo[e.row + i] = -kInf;      // tau_i / tau_max_i - s <= 0
        p.g_hi[e.row + n_ + i] = kInf;  // tau_i / |tau_min_i| + s >= 0
      }
  p.jacobian_structure = structure_;
  p.f = [this](const VectorXd& x) { return objective_value(x); };
  p.grad_f = [this](const VectorXd& x, Ref<VectorXd> g) { objective_gradient(x, g); };
  p.g = [this](const VectorXd& x, Ref<VectorXd> g) { constraints(x, g); };
  p.jacobian = [this](const VectorXd& x, Ref<VectorXd> v) { jacobian_values(x, v); };
  if (!hstructure_.empty()) {
    p.hessian_structure = hstructure_;
    p.hessian = [this](const VectorXd& x, double obj_factor, const VectorXd& lambda, Ref<VectorXd> v) {
      hessian_values(x, obj_factor, lambda, v);
    };
  }
  return p;
}

MatrixXd Transcription::positions(const VectorXd& x) const {
  MatrixXd q(n_, intervals() + 1);
  fill_q(x, q);
  return q;
}

VectorXd Transcription::pack(const MatrixXd& q_nodes) const {
  VectorXd x = VectorXd::Zero(nvar_);
  for (int k = 1; k <= intervals(); ++k) x.segment(var(k), n_) = q_nodes.col(k);
  fill_q(x, q_);
  for (const Continuity& c : cont_) {
    apply(c.left, q_, qd_);
    apply(c.right, q_, qdd_);
    model_->jacobian(q_.col(c.node), J_);
    if (m_ == 2) {
      const Eigen::Matrix2d JJt = J_ * J_.transpose();
      x.segment(c.lambda, 2) = JJt.lu().solve(J_ * (qd_ - qdd_));
    } else {
      const MatrixXd JJt = J_ * J_.transpose();
      x.segment(c.lambda, m_) = JJt.lu().solve(J_ * (qd_ - qdd_));
    }
  }
  if (s_ >= 0) x[s_] = peak(x);
  if (objective_ == PathObjective::sum_squares)
    for (const TorquePoint& e : points_) {
      point_torque(e, q_, qd_, qdd_, tau_);
      x.segment(e.u, n_) = tau_.cwiseQuotient(p_->robot.tau_max());
    }
  return x;
}

double Transcription::peak(const VectorXd& x) const {
  fill_q(x, q_);
  double pk = 0.0;
  for (const TorquePoint& e : points_) {
    point_torque(e, q_, qd_, qdd_, tau_);
    for (int i = 0; i < n_; ++i) pk = std::max(pk, std::abs(normalised(i, tau_[i])));
  }
  return pk;
}

double Transcription::max_path_error(const VectorXd& x) const {
  fill_q(x, q_);
  double err = 0.0;
  for (int k = 0; k <= intervals(); ++k) {
    model_->tip(q_.col(k), tip_);
    err = std::max(err, (tip_ - des_[static_cast<std::size_t>(k)].x).norm());
  }
  return err;
}

double Transcription::max_orientation_error(const VectorXd& x) const {
  if (!model_->pose()) return 0.0;
  fill_q(x, q_);
  double err = 0.0;
  for (int k = 0; k <= intervals(); ++k)
    err = std::max(err, model_->orientation_error(q_.col(k), des_[static_cast<std::size_t>(k)]));
  return err;
}

Trajectory Transcription::trajectory(const VectorXd& x) const {
  fill_q(x, q_);
  const int N = intervals();
  Trajectory tr;
  tr.t = t_;
  tr.q = q_;
  tr.qd.resize(n_, N + 1);
  tr.qdd.resize(n_, N + 1);
  tr.tau.resize(n_, N + 1);
  for (int k = 0; k <= N; ++k) {
    point_torque(points_[static_cast<std::size_t>(reported_[static_cast<std::size_t>(k)])], q_, qd_, qdd_, tau_);
    tr.qd.col(k) = qd_;
    tr.qdd.col(k) = qdd_;
    tr.tau.col(k) = tau_;
  }
  return tr;
}

}  // namespace rrb
