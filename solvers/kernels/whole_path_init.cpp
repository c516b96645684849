#include "solvers/kernels/whole_path_init.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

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

MatrixXd refine_nodes(const Problem& p, const std::vector<double>& t_from, const MatrixXd& q_from,
                      const std::vector<double>& t) {
  const int n = p.robot.dof();
  const auto nodes = static_cast<std::ptrdiff_t>(t_from.size());
  if (nodes < 2 || q_from.cols() != nodes || q_from.rows() != n)
    throw std::invalid_argument("refine_nodes: q_from must be n x t_from.size(), with at least 2 nodes");
  // The pieces: node indices where a path breakpoint (or an end) lies.
  const double T = t_from.back(), merge = 1e-9 * T;
  std::vector<std::ptrdiff_t> cut{0};
  const std::vector<double> breaks = p.path->breaks();
  for (std::ptrdiff_t k = 1; k + 1 < nodes; ++k)
    if (std::any_of(breaks.begin(), breaks.end(), [&](double b) { return std::abs(b - t_from[k]) <= merge; }))
      cut.push_back(k);
  cut.push_back(nodes - 1);
  RobotWorkspace ws(p.robot);
  const std::unique_ptr<TranscriptionModel> pose = pose_model(p);
  MatrixXd q(n, static_cast<Eigen::Index>(t.size()));
  for (std::size_t k = 0; k < t.size(); ++k) {
    // The piece holding t[k], and the interval [b - 1, b] of it.
    const auto b = std::clamp<std::ptrdiff_t>(std::upper_bound(t_from.begin(), t_from.end(), t[k]) - t_from.begin(),
                                              1, nodes - 1);
    const auto piece = std::upper_bound(cut.begin(), cut.end(), b - 1) - 1;
    const std::ptrdiff_t lo = *piece, hi = *(piece + 1);
    // Four nodes about the interval, inside the piece (fewer if the piece is shorter).
    const std::ptrdiff_t width = std::min<std::ptrdiff_t>(4, hi - lo + 1);
    const std::ptrdiff_t first = std::clamp<std::ptrdiff_t>(b - 2, lo, hi - width + 1);
    VectorXd qk = VectorXd::Zero(n);
    if (b == 1 && hi >= 2 && p.qd0.size() == n) {
      // The path's first interval: the cubic through q_0 with slope qd0, q_1 and q_2, whose second
      // derivative at 0 is the scheme's start acceleration, so the finer grid's start agrees.
      const double t1 = t_from[1] - t_from[0], t2 = t_from[2] - t_from[0], s = t[k] - t_from[0];
      const VectorXd r1 = q_from.col(1) - q_from.col(0) - t1 * p.qd0, r2 = q_from.col(2) - q_from.col(0) - t2 * p.qd0;
      const double det = t1 * t1 * t2 * t2 * (t2 - t1);
      const VectorXd a = (t2 * t2 * t2 * r1 - t1 * t1 * t1 * r2) / det, c = (t1 * t1 * r2 - t2 * t2 * r1) / det;
      qk = q_from.col(0) + s * p.qd0 + s * s * a + s * s * s * c;
    } else
      for (std::ptrdiff_t i = first; i < first + width; ++i) {
        double w = 1.0;
        for (std::ptrdiff_t j = first; j < first + width; ++j)
          if (j != i) w *= (t[k] - t_from[j]) / (t_from[i] - t_from[j]);
        qk += w * q_from.col(static_cast<Eigen::Index>(i));
      }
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
