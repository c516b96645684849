#include "solvers/kernels/transcription_model.hpp"

#include <Eigen/LU>
#include <optional>
#include <stdexcept>
#include <string>

#include "problems/model/dual.hpp"
#include "problems/model/planar_chain_derivatives.hpp"
#include "problems/model/spatial_templates.hpp"
#include "problems/path/orientation.hpp"

namespace rrb {
namespace {

using VectorXdual = Eigen::Matrix<Dual, Eigen::Dynamic, 1>;

// 1/2 vee(E - E^T): for a rotation E by angle a about the unit axis k, sin(a) k.
Eigen::Vector3d skew_vee(const Eigen::Matrix3d& E) {
  return 0.5 * Eigen::Vector3d(E(2, 1) - E(1, 2), E(0, 2) - E(2, 0), E(1, 0) - E(0, 1));
}

}  // namespace

struct TranscriptionModel::Buffers {
  explicit Buffers(const Robot& r) {
    if (const PlanarChain* c = r.planar()) {
      planar.emplace(*c);
      J2.resize(2, c->dof());
      ne = std::make_unique<NeBuffers<Dual>>(c->dof());
      jt = std::make_unique<JtBuffers<Dual>>(c->dof());
    }
    if (const SpatialChain* c = r.spatial()) {
      const int n = c->dof();
      spatial.emplace(*c);
      dual.emplace(*c);
      J6.resize(6, n);
      q.resize(n);
      qd.resize(n);
      qdd.resize(n);
      tau.resize(n);
      out.resize(static_cast<std::size_t>(n));
    }
  }
  std::optional<ChainWorkspace> planar;
  Matrix2Xd J2;
  std::unique_ptr<NeBuffers<Dual>> ne;
  std::unique_ptr<JtBuffers<Dual>> jt;
  std::optional<SpatialWorkspace> spatial;
  std::optional<SpatialWorkspaceT<Dual>> dual;
  Matrix6Xd J6;
  VectorXdual q, qd, qdd, tau;
  std::vector<Dual> out;
  MatrixXd Jr, JJt;  // project(): m x n, m x m
  VectorXd res;      // project(): m
};

TranscriptionModel::TranscriptionModel(const Problem& p)
    : planar_(p.robot.planar()), spatial_(p.robot.spatial()), n_(p.robot.dof()), m_(p.task_dim()) {
  const bool pose_task = spatial_ && m_ == 6;
  if (m_ != p.robot.point_dim() && !pose_task)
    throw std::invalid_argument(
        "the whole-path transcription tracks the tip point (task of " + std::to_string(p.robot.point_dim()) +
        " rows) or a spatial arm's tip pose (6 rows), not a task of " + std::to_string(m_) + " rows");
  b_ = std::make_unique<Buffers>(p.robot);
  b_->Jr.resize(m_, n_);
  b_->JJt.resize(m_, m_);
  b_->res.resize(m_);
}

TranscriptionModel::~TranscriptionModel() = default;

void TranscriptionModel::tip(const Ref<const VectorXd>& q, Ref<VectorXd> x) const {
  if (planar_) {
    x = end_effector(*planar_, q, *b_->planar);
    return;
  }
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  tip_pose(*spatial_, q, *b_->spatial, p, R);
  x = p;
}

double TranscriptionModel::orientation_error(const Ref<const VectorXd>& q, const PathPoint& des) const {
  if (!pose()) return 0.0;
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  tip_pose(*spatial_, q, *b_->spatial, p, R);
  return rotation_angle_between(des.R, R);
}

void TranscriptionModel::residual(const Ref<const VectorXd>& q, const PathPoint& des, Ref<VectorXd> r) const {
  if (planar_) {
    r = end_effector(*planar_, q, *b_->planar) - des.x;
    return;
  }
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  tip_pose(*spatial_, q, *b_->spatial, p, R);
  r.head(3) = p - des.x;
  if (pose()) r.tail(3) = skew_vee(des.R.transpose() * R);
}

void TranscriptionModel::residual_jacobian(const Ref<const VectorXd>& q, const PathPoint& des, Ref<MatrixXd> Jr) const {
  if (!pose()) {
    jacobian(q, Jr);
    return;
  }
  Eigen::Matrix3d R;
  spatial_jacobian(*spatial_, q, *b_->spatial, b_->J6, nullptr, &R);
  const Eigen::Matrix3d E = des.R.transpose() * R;
  const Eigen::Matrix3d L = 0.5 * (E.trace() * Eigen::Matrix3d::Identity() - E) * des.R.transpose();
  Jr.topRows(3) = b_->J6.topRows(3);
  Jr.bottomRows(3).noalias() = L * b_->J6.bottomRows(3);
}

bool TranscriptionModel::project(const PathPoint& des, VectorXd& q) const {
  Buffers& b = *b_;
  const double tol = 1e-14 * (1.0 + des.x.norm());
  for (int it = 0; it < 20; ++it) {
    residual(q, des, b.res);
    if (b.res.norm() < tol) return true;
    residual_jacobian(q, des, b.Jr);
    b.JJt.noalias() = b.Jr * b.Jr.transpose();
    const Eigen::FullPivLU<MatrixXd> lu(b.JJt);
    if (!lu.isInvertible()) return false;
    q -= b.Jr.transpose() * lu.solve(b.res);
    if (!q.allFinite()) return false;
  }
  residual(q, des, b.res);
  // A residual of zero at an angle of pi (sin = 0) is not on the path: the angle decides.
  return b.res.norm() < 1e-10 && orientation_error(q, des) < 1e-6;
}

void TranscriptionModel::jacobian(const Ref<const VectorXd>& q, Ref<MatrixXd> J) const {
  if (planar_) {
    rrb::jacobian(*planar_, q, *b_->planar, b_->J2);
    J = b_->J2;
    return;
  }
  spatial_jacobian(*spatial_, q, *b_->spatial, b_->J6);
  J = b_->J6.topRows(m_);
}

void TranscriptionModel::torque(const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                                const Ref<const VectorXd>& qdd, Ref<VectorXd> tau) const {
  if (planar_)
    inverse_dynamics(*planar_, q, qd, qdd, *b_->planar, tau);
  else
    inverse_dynamics(*spatial_, q, qd, qdd, *b_->spatial, tau);
}

void TranscriptionModel::torque_derivatives(const Ref<const VectorXd>& q, const Ref<const VectorXd>& qd,
                                            const Ref<const VectorXd>& qdd, Ref<MatrixXd> dq, Ref<MatrixXd> dqd,
                                            Ref<MatrixXd> dqdd) const {
  if (planar_) {
    inverse_dynamics_derivatives(*planar_, q, qd, qdd, dq, dqd, dqdd, *b_->ne);
    return;
  }
  Buffers& b = *b_;
  for (int which = 0; which < 2; ++which) {
    Ref<MatrixXd>& d = which == 0 ? dq : dqd;
    for (int j = 0; j < n_; ++j) {
      for (int i = 0; i < n_; ++i) {
        b.q[i] = Dual(q[i], which == 0 && i == j ? 1.0 : 0.0);
        b.qd[i] = Dual(qd[i], which == 1 && i == j ? 1.0 : 0.0);
        b.qdd[i] = Dual(qdd[i]);
      }
      spatial_rnea_body(*spatial_, b.q, b.qd, &b.qdd, *b.dual, b.tau);
      for (int i = 0; i < n_; ++i) d(i, j) = b.tau[i].d;
    }
  }
  mass_matrix(*spatial_, q, *b.spatial, dqdd);
}

void TranscriptionModel::jt_derivative(const Ref<const VectorXd>& q, const Ref<const VectorXd>& lambda,
                                       Ref<MatrixXd> d) const {
  if (planar_) {
    jacobian_transpose_derivative(*planar_, q, Vector2d(lambda[0], lambda[1]), d, *b_->jt);
    return;
  }
  Buffers& b = *b_;
  for (int j = 0; j < n_; ++j) {
    for (int i = 0; i < n_; ++i) b.q[i] = Dual(q[i], i == j ? 1.0 : 0.0);
    spatial_kinematics(*spatial_, b.q, *b.dual);
    spatial_jacobian_transpose_times(*spatial_, *b.dual, lambda, b.out);
    for (int i = 0; i < n_; ++i) d(i, j) = b.out[static_cast<std::size_t>(i)].d;
  }
}

}  // namespace rrb
