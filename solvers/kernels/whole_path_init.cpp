#include "solvers/kernels/whole_path_init.hpp"

#include <algorithm>
#include <memory>

#include "problems/model/inverse_kinematics.hpp"
#include "solvers/kernels/transcription_model.hpp"

namespace rrb {
namespace {

// Moves q onto the path at t: the tip point (project_to_point), or with a pose task the tip pose
// (pose non-null: Gauss-Newton on the transcription's residual). False if it does not get there.
bool project_node(const Problem& p, const TranscriptionModel* pose, double t, VectorXd& q, RobotWorkspace& ws) {
  const PathPoint des = p.path->eval(t);
  return pose ? pose->project(des, q) : project_to_point(p.robot, des.x, q, ws);
}

// The pose task's model for project_node, or null on a tip-point task.
std::unique_ptr<TranscriptionModel> pose_model(const Problem& p) {
  return p.task == TaskKind::pose ? std::make_unique<TranscriptionModel>(p) : nullptr;
}

}  // namespace

MatrixXd sample_rollout(const Problem& p, const Trajectory& tr, const std::vector<double>& t) {
  const int n = p.robot.dof();
  RobotWorkspace ws(p.robot);
  const std::unique_ptr<TranscriptionModel> pose = pose_model(p);
  MatrixXd q(n, static_cast<Eigen::Index>(t.size()));
  const auto& rt = tr.t;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const auto it = std::upper_bound(rt.begin(), rt.end(), t[k]);
    std::size_t b = static_cast<std::size_t>(it - rt.begin());
    b = std::clamp<std::size_t>(b, 1, rt.size() - 1);
    const std::size_t a = b - 1;
    const double H = rt[b] - rt[a];
    const double s = H > 0.0 ? std::clamp((t[k] - rt[a]) / H, 0.0, 1.0) : 0.0;
    const double s2 = s * s, s3 = s2 * s;
    const auto ca = static_cast<Eigen::Index>(a), cb = static_cast<Eigen::Index>(b);
    VectorXd qk = (2 * s3 - 3 * s2 + 1) * tr.q.col(ca) + (s3 - 2 * s2 + s) * H * tr.qd.col(ca) +
                  (-2 * s3 + 3 * s2) * tr.q.col(cb) + (s3 - s2) * H * tr.qd.col(cb);
    project_node(p, pose.get(), t[k], qk, ws);
    q.col(static_cast<Eigen::Index>(k)) = qk;
  }
  q.col(0) = p.q0;
  return q;
}

MatrixXd carry_start(const Problem& p, const std::vector<double>& t) {
  RobotWorkspace ws(p.robot);
  const std::unique_ptr<TranscriptionModel> pose = pose_model(p);
  MatrixXd q(p.robot.dof(), static_cast<Eigen::Index>(t.size()));
  VectorXd qk = p.q0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k > 0) {
      VectorXd trial = qk;
      if (project_node(p, pose.get(), t[k], trial, ws)) qk = trial;
    }
    q.col(static_cast<Eigen::Index>(k)) = qk;
  }
  return q;
}

bool within_ranges(const Robot& r, const Trajectory& tr) {
  if (!r.has_position_limits()) return true;
  for (Eigen::Index k = 0; k < tr.q.cols(); ++k)
    if ((tr.q.col(k) - r.q_min()).minCoeff() < 0.0 || (r.q_max() - tr.q.col(k)).minCoeff() < 0.0) return false;
  return true;
}

}  // namespace rrb
