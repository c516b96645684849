#include "problems/path/path.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rrb {
namespace {

struct Scalar3 {
  double s = 0.0, sd = 0.0, sdd = 0.0;
};

// Time law on [t0, t1]; `piece` selects the half of a bang-bang law.
Scalar3 time_law(TimeLaw law, double t, double t0, double t1, int piece) {
  const double D = t1 - t0;
  const double u = (t - t0) / D;
  Scalar3 r;
  if (law == TimeLaw::constant) {
    r.s = u;
    r.sd = 1.0 / D;
  } else if (law == TimeLaw::quintic) {
    r.s = u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
    r.sd = 30.0 * u * u * (1.0 - u) * (1.0 - u) / D;
    r.sdd = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (D * D);
  } else if (piece == 0) {
    r.s = 2.0 * u * u;
    r.sd = 4.0 * u / D;
    r.sdd = 4.0 / (D * D);
  } else {
    const double w = 1.0 - u;
    r.s = 1.0 - 2.0 * w * w;
    r.sd = 4.0 * w / D;
    r.sdd = -4.0 / (D * D);
  }
  return r;
}

// Value and first two derivatives of sum_k c_k t^k by Horner's rule.
Scalar3 polynomial(const std::vector<double>& c, double t) {
  Scalar3 r;
  for (auto k = c.size(); k-- > 0;) {
    r.sdd = r.sdd * t + 2.0 * r.sd;
    r.sd = r.sd * t + r.s;
    r.s = r.s * t + c[k];
  }
  return r;
}

}  // namespace

int Path::piece_at(double t) const {
  const auto it = std::upper_bound(breaks_.begin() + 1, breaks_.end() - 1, t);
  return static_cast<int>(it - breaks_.begin()) - 1;
}

PiecewisePolynomialPath::PiecewisePolynomialPath(std::vector<Segment> segments) : segments_(std::move(segments)) {
  if (segments_.empty()) throw std::invalid_argument("piecewise-polynomial path without segments");
  breaks_.push_back(segments_.front().t0);
  for (const auto& s : segments_) breaks_.push_back(s.t1);
  dim_ = segments_.front().z.empty() ? 2 : 3;
  for (const auto& s : segments_)
    if (s.z.empty() != (dim_ == 2))
      throw std::invalid_argument("piecewise-polynomial path mixing 2-D and 3-D segments");
}

PathPoint PiecewisePolynomialPath::eval(double t, int piece) const {
  const Segment& s = segments_[piece];
  PathPoint r;
  r.x.resize(dim_);
  r.xd.resize(dim_);
  r.xdd.resize(dim_);
  const std::vector<double>* coefficients[3] = {&s.x, &s.y, &s.z};
  for (int k = 0; k < dim_; ++k) {
    const Scalar3 c = polynomial(*coefficients[k], t);
    r.x[k] = c.s;
    r.xd[k] = c.sd;
    r.xdd[k] = c.sdd;
  }
  return r;
}

StraightLinePath::StraightLinePath(PointVector start, PointVector end, TimeLaw law, double t0, double t1)
    : start_(std::move(start)), end_(std::move(end)), law_(law) {
  if (start_.size() != end_.size()) throw std::invalid_argument("line path with ends of different dimensions");
  breaks_ = law == TimeLaw::quintic ? std::vector<double>{t0, t1} : std::vector<double>{t0, 0.5 * (t0 + t1), t1};
}

PathPoint StraightLinePath::eval(double t, int piece) const {
  const Scalar3 s = time_law(law_, t, breaks_.front(), breaks_.back(), piece);
  const PointVector d = end_ - start_;
  return {start_ + s.s * d, s.sd * d, s.sdd * d};
}

CirclePath::CirclePath(Eigen::Vector2d centre, double radius, double start_angle, double revolutions, double t0,
                       double t1, TimeLaw law)
    : centre_(centre),
      u_(Eigen::Vector2d::UnitX()),
      v_(Eigen::Vector2d::UnitY()),
      radius_(radius),
      start_angle_(start_angle),
      revolutions_(revolutions),
      law_(law) {
  breaks_ = {t0, t1};
}

CirclePath::CirclePath(Eigen::Vector3d centre, Eigen::Vector3d u, Eigen::Vector3d v, double radius, double start_angle,
                       double revolutions, double t0, double t1, TimeLaw law)
    : centre_(centre), u_(u), v_(v), radius_(radius), start_angle_(start_angle), revolutions_(revolutions), law_(law) {
  breaks_ = {t0, t1};
}

PathPoint CirclePath::eval(double t, int /*piece*/) const {
  const Scalar3 s = time_law(law_, t, breaks_.front(), breaks_.back(), 0);
  const double span = 2.0 * std::numbers::pi * revolutions_;
  const double th = start_angle_ + span * s.s, thd = span * s.sd, thdd = span * s.sdd;
  // e = cos th u + sin th v points from the centre; f = de/dth = -sin th u + cos th v.
  const PointVector e = std::cos(th) * u_ + std::sin(th) * v_, f = -std::sin(th) * u_ + std::cos(th) * v_;
  return {centre_ + radius_ * e, radius_ * thd * f, radius_ * (thdd * f - thd * thd * e)};
}

}  // namespace rrb
