#include "problems/path/orientation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rrb {
namespace {

// theta, theta', theta'' of ascending-power coefficients c at t (Horner).
void angle_rates(const std::vector<double>& c, double t, double& a, double& ad, double& add) {
  a = ad = add = 0.0;
  for (std::size_t k = c.size(); k-- > 0;) {
    add = add * t + 2.0 * ad;
    ad = ad * t + a;
    a = a * t + c[k];
  }
}

}  // namespace

OrientationPath::OrientationPath(Eigen::Matrix3d R0, Eigen::Vector3d axis, std::vector<Segment> segments)
    : R0_(R0), axis_(axis), segments_(std::move(segments)) {
  if (!(std::abs(axis_.norm() - 1.0) <= 1e-9)) throw std::invalid_argument("orientation path: axis not of unit length");
  if (segments_.empty()) return;
  breaks_.push_back(segments_.front().t0);
  for (const Segment& s : segments_) {
    if (!(s.t1 > s.t0) || !(std::abs(s.t0 - breaks_.back()) <= 1e-9)) throw std::invalid_argument("orientation path: segments not contiguous");
    breaks_.push_back(s.t1);
  }
}

int OrientationPath::piece_at(double t) const {
  if (breaks_.size() < 3) return 0;
  const auto it = std::upper_bound(breaks_.begin() + 1, breaks_.end() - 1, t);
  return static_cast<int>(it - breaks_.begin()) - 1;
}

void OrientationPath::eval(double t, int piece, Eigen::Matrix3d& R, Eigen::Vector3d& w, Eigen::Vector3d& wd) const {
  if (segments_.empty()) {
    R = R0_;
    w.setZero();
    wd.setZero();
    return;
  }
  double a = 0.0, ad = 0.0, add = 0.0;
  angle_rates(segments_[static_cast<std::size_t>(piece)].angle, t, a, ad, add);
  R = Eigen::AngleAxisd(a, axis_).toRotationMatrix() * R0_;
  w = ad * axis_;
  wd = add * axis_;
}

PosePath::PosePath(std::shared_ptr<const Path> position, std::shared_ptr<const OrientationPath> orientation)
    : position_(std::move(position)), orientation_(std::move(orientation)) {
  if (!position_ || !orientation_) throw std::invalid_argument("pose path: a part is missing");
  breaks_ = position_->breaks();
  const std::vector<double>& ob = orientation_->breaks();
  // The orientation's interior breakpoints inside the position path's span; a break within
  // rounding of one already there is that one.
  for (std::size_t k = 1; k + 1 < ob.size(); ++k) {
    const double b = ob[k];
    if (!(b > breaks_.front() && b < breaks_.back())) continue;
    const bool near = std::any_of(breaks_.begin(), breaks_.end(), [&](double c) { return std::abs(b - c) <= 1e-12; });
    if (!near) breaks_.push_back(b);
  }
  std::sort(breaks_.begin(), breaks_.end());
}

PathPoint PosePath::eval(double t, int piece) const {
  // Each part's piece is the one holding the middle of this piece, so at a breakpoint both parts
  // give their one-sided values on the same side.
  const double mid = 0.5 * (breaks_[static_cast<std::size_t>(piece)] + breaks_[static_cast<std::size_t>(piece) + 1]);
  PathPoint r = position_->eval(t, position_->piece_at(mid));
  r.oriented = true;
  orientation_->eval(t, orientation_->piece_at(mid), r.R, r.w, r.wd);
  return r;
}

double rotation_angle_between(const Eigen::Matrix3d& R_des, const Eigen::Matrix3d& R) {
  // From the quaternion of R_des^T R: 2 atan2(|v|, |w|) is accurate at small and large angles alike.
  const Eigen::Quaterniond e(Eigen::Matrix3d(R_des.transpose() * R));
  return 2.0 * std::atan2(e.vec().norm(), std::abs(e.w()));
}

}  // namespace rrb
