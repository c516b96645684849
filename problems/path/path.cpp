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
}

PathPoint PiecewisePolynomialPath::eval(double t, int piece) const {
  const Segment& s = segments_[piece];
  const Scalar3 x = polynomial(s.x, t), y = polynomial(s.y, t);
  return {{x.s, y.s}, {x.sd, y.sd}, {x.sdd, y.sdd}};
}

StraightLinePath::StraightLinePath(Eigen::Vector2d start, Eigen::Vector2d end, TimeLaw law, double t0, double t1)
    : start_(start), end_(end), law_(law) {
  breaks_ = law == TimeLaw::quintic ? std::vector<double>{t0, t1} : std::vector<double>{t0, 0.5 * (t0 + t1), t1};
}

PathPoint StraightLinePath::eval(double t, int piece) const {
  const Scalar3 s = time_law(law_, t, breaks_.front(), breaks_.back(), piece);
  const Eigen::Vector2d d = end_ - start_;
  return {start_ + s.s * d, s.sd * d, s.sdd * d};
}

CirclePath::CirclePath(Eigen::Vector2d centre, double radius, double start_angle, double revolutions, double t0,
                       double t1, TimeLaw law)
    : centre_(centre), radius_(radius), start_angle_(start_angle), revolutions_(revolutions), law_(law) {
  breaks_ = {t0, t1};
}

PathPoint CirclePath::eval(double t, int /*piece*/) const {
  const Scalar3 s = time_law(law_, t, breaks_.front(), breaks_.back(), 0);
  const double span = 2.0 * std::numbers::pi * revolutions_;
  const double th = start_angle_ + span * s.s, thd = span * s.sd, thdd = span * s.sdd;
  const Eigen::Vector2d u(std::cos(th), std::sin(th)), v(-u.y(), u.x());
  return {centre_ + radius_ * u, radius_ * thd * v, radius_ * (thdd * v - thd * thd * u)};
}

}  // namespace rrb
