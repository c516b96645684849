// Desired tip orientations R_des(t) for a pose task (docs/methods.md, "Tasks"), with their angular
// velocity w_des and acceleration w_dot_des in world axes, and the pose path that joins one to a
// path of the tip point.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "problems/path/path.hpp"

namespace rrb {

// R(t) = Rot(a, theta(t)) R0: a rotation by theta(t) about a fixed unit world axis a, after the start
// orientation R0, so w = a theta' and w_dot = a theta'' exactly. theta is a piecewise polynomial in
// absolute time; a constant orientation has no segments (theta = 0, w = w_dot = 0 at every t).
class OrientationPath {
 public:
  struct Segment {
    double t0 = 0.0, t1 = 0.0;
    std::vector<double> angle;  // ascending powers of t, rad
  };
  // Segments contiguous, t0 < t1; axis of unit length.
  OrientationPath(Eigen::Matrix3d R0, Eigen::Vector3d axis, std::vector<Segment> segments);
  explicit OrientationPath(Eigen::Matrix3d R0) : OrientationPath(R0, Eigen::Vector3d::UnitZ(), {}) {}

  bool constant() const { return segments_.empty(); }
  // The segment ends t_0 < ... < t_K (empty for a constant orientation).
  const std::vector<double>& breaks() const { return breaks_; }
  // The segment with t in [t_k, t_{k+1}) (the first and last extend past the ends); 0 if constant.
  int piece_at(double t) const;
  // R, w, w_dot at t on segment `piece` (its one-sided values at its ends).
  void eval(double t, int piece, Eigen::Matrix3d& R, Eigen::Vector3d& w, Eigen::Vector3d& wd) const;
  const Eigen::Matrix3d& start_rotation() const { return R0_; }
  const Eigen::Vector3d& axis() const { return axis_; }
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  Eigen::Matrix3d R0_;
  Eigen::Vector3d axis_;
  std::vector<Segment> segments_;
  std::vector<double> breaks_;
};

// A pose path: the tip point's path and an orientation path, evaluated together. Its breakpoints
// are both paths' (their union), so the rollout never integrates across either's; eval fills the
// orientation fields of PathPoint.
class PosePath final : public Path {
 public:
  PosePath(std::shared_ptr<const Path> position, std::shared_ptr<const OrientationPath> orientation);
  using Path::eval;
  int dim() const override { return position_->dim(); }
  PathPoint eval(double t, int piece) const override;
  DistanceRange distance_range(double a, double b) const override { return position_->distance_range(a, b); }
  const Path& position() const { return *position_; }
  const OrientationPath& orientation() const { return *orientation_; }

 private:
  std::shared_ptr<const Path> position_;
  std::shared_ptr<const OrientationPath> orientation_;
};

// The angle of R_des^T R in [0, pi] (rad): the orientation error of a pose task.
double rotation_angle_between(const Eigen::Matrix3d& R_des, const Eigen::Matrix3d& R);

}  // namespace rrb
