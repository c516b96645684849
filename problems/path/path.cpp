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

// Time law on [t0, t1]; `piece` selects the half of a bang-bang law; `ramp` is smooth_start's.
Scalar3 time_law(TimeLaw law, double t, double t0, double t1, int piece, double ramp = 0.0) {
  const double D = t1 - t0;
  const double u = (t - t0) / D;
  Scalar3 r;
  if (law == TimeLaw::smooth_start) {
    // Rate W (3 v^2 - 2 v^3) over the ramp (v = (t - t0) / ramp), then W; W makes s(t1) = 1. Both
    // sides of the join agree in s, s' and s'' (= 0), so the side is taken from t alone.
    const double W = 1.0 / (D - 0.5 * ramp), v = (t - t0) / ramp;
    if (v < 1.0) {
      r.s = W * ramp * v * v * v * (1.0 - 0.5 * v);
      r.sd = W * v * v * (3.0 - 2.0 * v);
      r.sdd = W * 6.0 * v * (1.0 - v) / ramp;
    } else {
      r.s = W * (t - t0 - 0.5 * ramp);
      r.sd = W;
    }
  } else if (law == TimeLaw::constant) {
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

// sum_k c_k t^k by Horner's rule.
double value(const std::vector<double>& c, double t) {
  double r = 0.0;
  for (auto k = c.size(); k-- > 0;) r = r * t + c[k];
  return r;
}

std::vector<double> derivative(const std::vector<double>& c) {
  std::vector<double> d;
  for (std::size_t k = 1; k < c.size(); ++k) d.push_back(static_cast<double>(k) * c[k]);
  return d;
}

std::vector<double> product(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.empty() || b.empty()) return {};
  std::vector<double> p(a.size() + b.size() - 1, 0.0);
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j) p[i + j] += a[i] * b[j];
  return p;
}

// Appends the real roots in [lo, hi] of the polynomial c (ascending powers). Between consecutive
// roots of its derivative (found the same way) the polynomial is monotone, so each such interval
// holds at most one root, where the sign changes, and bisection finds it to rounding.
void roots_in(std::vector<double> c, double lo, double hi, std::vector<double>& out) {
  while (!c.empty() && c.back() == 0.0) c.pop_back();
  if (c.size() <= 1) return;  // a constant: no isolated roots
  if (c.size() == 2) {
    const double t = -c[0] / c[1];
    if (t >= lo && t <= hi) out.push_back(t);
    return;
  }
  std::vector<double> ends{lo};
  roots_in(derivative(c), lo, hi, ends);
  ends.push_back(hi);
  std::sort(ends.begin(), ends.end());
  for (std::size_t i = 0; i + 1 < ends.size(); ++i) {
    double p = ends[i], q = ends[i + 1];
    double fp = value(c, p);
    const double fq = value(c, q);
    if (fp == 0.0) out.push_back(p);
    if (fp == 0.0 || fq == 0.0 || (fp < 0.0) == (fq < 0.0)) continue;  // no sign change (or NaN)
    for (int k = 0; k < 200; ++k) {                                    // 200 halvings: far below rounding
      const double m = 0.5 * (p + q);
      if (!(m > p && m < q)) break;
      const double fm = value(c, m);
      if (fm == 0.0) {
        p = q = m;
        break;
      }
      if ((fm < 0.0) == (fp < 0.0)) {
        p = m;
        fp = fm;
      } else {
        q = m;
      }
    }
    out.push_back(0.5 * (p + q));
  }
  if (value(c, hi) == 0.0) out.push_back(hi);
}

// Adds |x| at t to the range.
void extend(Path::DistanceRange& r, bool first, double t, const PointVector& x) {
  const double d = x.norm();
  if (first || !(d >= r.least)) r.least = d, r.t_least = t;  // NaN wins, so it is seen
  if (first || !(d <= r.greatest)) r.greatest = d, r.t_greatest = t;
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

Path::DistanceRange PiecewisePolynomialPath::distance_range(double a, double b) const {
  DistanceRange r;
  bool first = true;
  const int last = num_pieces() - 1;
  for (int k = 0; k <= last; ++k) {
    const Segment& s = segments_[static_cast<std::size_t>(k)];
    const double lo = k == 0 ? a : std::max(a, s.t0), hi = k == last ? b : std::min(b, s.t1);
    if (!(lo <= hi)) continue;
    // Extrema of |X|^2 inside: roots of d|X|^2/dt / 2 = x x' + y y' (+ z z').
    std::vector<double> t{lo, hi};
    const std::vector<double> half_slope = [&] {
      std::vector<double> p;
      for (const std::vector<double>* c : {&s.x, &s.y, &s.z}) {  // s.z is empty in the plane
        const std::vector<double> q = product(*c, derivative(*c));
        if (p.size() < q.size()) p.resize(q.size(), 0.0);
        for (std::size_t i = 0; i < q.size(); ++i) p[i] += q[i];
      }
      return p;
    }();
    roots_in(half_slope, lo, hi, t);
    for (double ti : t) {
      extend(r, first, ti, eval(ti, k).x);
      first = false;
    }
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

// The positions of [a, b] (within the time law's span, where s is monotone) are the segment from
// X(a) to X(b): farthest from the origin at an end, nearest at the foot of the perpendicular.
Path::DistanceRange StraightLinePath::distance_range(double a, double b) const {
  const double t0 = breaks_.front(), t1 = breaks_.back();
  a = std::clamp(a, t0, t1);
  b = std::clamp(b, t0, t1);
  const PointVector p = eval(a).x, q = eval(b).x, d = q - p;
  DistanceRange r;
  extend(r, true, a, p);
  extend(r, false, b, q);
  const double dd = d.squaredNorm();
  if (dd > 0.0) {
    const double u = std::clamp(-p.dot(d) / dd, 0.0, 1.0);
    if (u > 0.0 && u < 1.0) {
      // The time of the foot: s(t) = s(a) + u (s(b) - s(a)), by bisection on the monotone law.
      const double sa = (p - start_).dot(end_ - start_), sb = (q - start_).dot(end_ - start_);
      const double target = sa + u * (sb - sa);
      double lo = a, hi = b;
      for (int k = 0; k < 200 && lo < hi; ++k) {
        const double m = 0.5 * (lo + hi);
        if (!(m > lo && m < hi)) break;
        ((eval(m).x - start_).dot(end_ - start_) < target ? lo : hi) = m;
      }
      const double d_foot = (p + u * d).norm();
      if (!(d_foot >= r.least)) r.least = d_foot, r.t_least = 0.5 * (lo + hi);
    }
  }
  return r;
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
                       double revolutions, double t0, double t1, TimeLaw law, double ramp)
    : centre_(centre),
      u_(u),
      v_(v),
      radius_(radius),
      start_angle_(start_angle),
      revolutions_(revolutions),
      law_(law),
      ramp_(ramp) {
  if (law == TimeLaw::smooth_start) {
    if (!(ramp > 0.0 && ramp < t1 - t0)) throw std::invalid_argument("circle: ramp outside (0, t1 - t0)");
    breaks_ = {t0, t0 + ramp, t1};
  } else {
    breaks_ = {t0, t1};
  }
}

PathPoint CirclePath::eval(double t, int /*piece*/) const {
  const Scalar3 s = time_law(law_, t, breaks_.front(), breaks_.back(), 0, ramp_);
  const double span = 2.0 * std::numbers::pi * revolutions_;
  const double th = start_angle_ + span * s.s, thd = span * s.sd, thdd = span * s.sdd;
  // e = cos th u + sin th v points from the centre; f = de/dth = -sin th u + cos th v.
  const PointVector e = std::cos(th) * u_ + std::sin(th) * v_, f = -std::sin(th) * u_ + std::cos(th) * v_;
  return {centre_ + radius_ * e, radius_ * thd * f, radius_ * (thdd * f - thd * thd * e)};
}

// theta is monotone over the law's span, so over [a, b] it covers [theta(a), theta(b)]; |X|^2 =
// |c|^2 + rho^2 + 2 rho p cos(theta - phi), with (p cos phi, p sin phi) = (c . u, c . v) the centre
// projected on the circle's plane (p = |c| in the plane), is greatest where theta passes phi
// (mod 2 pi), least where it passes phi + pi, and otherwise at an end.
Path::DistanceRange CirclePath::distance_range(double a, double b) const {
  const double t0 = breaks_.front(), t1 = breaks_.back();
  a = std::clamp(a, t0, t1);
  b = std::clamp(b, t0, t1);
  const double span = 2.0 * std::numbers::pi * revolutions_;
  const auto theta = [&](double t) { return start_angle_ + span * time_law(law_, t, t0, t1, 0, ramp_).s; };
  DistanceRange r;
  extend(r, true, a, eval(a).x);
  extend(r, false, b, eval(b).x);
  const double ta = theta(a), tb = theta(b), lo = std::min(ta, tb), hi = std::max(ta, tb);
  const double cu = centre_.dot(u_), cv = centre_.dot(v_);
  const double phi = std::atan2(cv, cu), c2 = centre_.squaredNorm(), pr = std::hypot(cu, cv);
  // The time at which theta first passes `target` (mod 2 pi) in [lo, hi], if it does.
  const auto passes = [&](double target, double& t) {
    const double turn = 2.0 * std::numbers::pi;
    const double th = target + turn * std::ceil((lo - target) / turn);
    if (!(th <= hi)) return false;
    double x = a, y = b;  // bisection on the monotone theta(t)
    const bool rising = tb >= ta;
    for (int k = 0; k < 200; ++k) {
      const double m = 0.5 * (x + y);
      if (!(m > x && m < y)) break;
      ((theta(m) < th) == rising ? x : y) = m;
    }
    t = 0.5 * (x + y);
    return true;
  };
  double t = 0.0;
  // In the plane these are |c| + rho and ||c| - rho|.
  const double greatest = std::sqrt(c2 + radius_ * radius_ + 2.0 * radius_ * pr);
  const double least = std::sqrt(std::max(0.0, c2 + radius_ * radius_ - 2.0 * radius_ * pr));
  if (passes(phi, t)) r.greatest = greatest, r.t_greatest = t;
  if (passes(phi + std::numbers::pi, t) && !(least >= r.least)) r.least = least, r.t_least = t;
  return r;
}

}  // namespace rrb
