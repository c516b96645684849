// Paths: derivatives against finite differences of position, continuity where promised, and the
// geometry each type promises.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "problems/path/path.hpp"

namespace rrb {
namespace {

// Central differences of x and xd within one piece, against xd and xdd.
void expect_derivatives(const Path& path, double tol) {
  const double h = 1e-5;
  for (int k = 0; k < path.num_pieces(); ++k) {
    const double a = path.breaks()[k], b = path.breaks()[k + 1];
    for (int i = 1; i < 20; ++i) {
      const double t = a + (b - a) * i / 20.0;
      const PathPoint p = path.eval(t, k), lo = path.eval(t - h, k), hi = path.eval(t + h, k);
      EXPECT_LT(((hi.x - lo.x) / (2 * h) - p.xd).norm(), tol) << "piece " << k << " t " << t;
      EXPECT_LT(((hi.xd - lo.xd) / (2 * h) - p.xdd).norm(), tol) << "piece " << k << " t " << t;
    }
  }
}

TEST(Paths, PiecewisePolynomialDerivativesAndPieces) {
  PiecewisePolynomialPath path({{0.0, 1.0, {1.0, 2.0, -0.5, 0.25}, {0.0, 0.0, 3.0}, {}},
                                {1.0, 2.5, {2.75, 1.75, 0.0, 0.0}, {0.0, 6.0, -3.0, 1.0}, {}}});
  expect_derivatives(path, 1e-8);
  EXPECT_EQ(path.num_pieces(), 2);
  EXPECT_EQ(path.piece_at(0.0), 0);
  EXPECT_EQ(path.piece_at(0.999), 0);
  EXPECT_EQ(path.piece_at(1.0), 1);  // right side at a breakpoint
  EXPECT_EQ(path.piece_at(2.5), 1);  // the last piece holds its end
  // Horner against direct evaluation.
  const double t = 0.7;
  EXPECT_NEAR(path.eval(t).x.x(), 1.0 + 2.0 * t - 0.5 * t * t + 0.25 * t * t * t, 1e-15);
  EXPECT_NEAR(path.eval(t).xdd.y(), 6.0, 1e-15);
}

TEST(Paths, LineQuinticStartsAndEndsAtRest) {
  const Eigen::Vector2d a(0.3, -0.2), b(1.1, 0.5);
  StraightLinePath path(a, b, TimeLaw::quintic, 0.5, 2.5);
  expect_derivatives(path, 1e-7);
  for (double t : {0.5, 2.5}) {
    EXPECT_LT(path.eval(t).xd.norm(), 1e-14);
    EXPECT_LT(path.eval(t).xdd.norm(), 1e-12);
  }
  EXPECT_LT((path.eval(0.5).x - a).norm(), 1e-15);
  EXPECT_LT((path.eval(2.5).x - b).norm(), 1e-15);
  EXPECT_LT((path.eval(1.5).x - 0.5 * (a + b)).norm(), 1e-15);  // symmetric law
  // Every point lies on the segment.
  for (int i = 0; i <= 10; ++i) {
    const Eigen::Vector2d d = path.eval(0.5 + 0.2 * i).x - a, u = (b - a).normalized();
    EXPECT_NEAR(d.x() * u.y() - d.y() * u.x(), 0.0, 1e-15);
  }
}

TEST(Paths, LineBangBangHasTwoPiecesWithAnAccelerationJump) {
  const Eigen::Vector2d a(0.0, 0.0), b(1.0, 2.0);
  StraightLinePath path(a, b, TimeLaw::bang_bang, 0.0, 2.0);
  ASSERT_EQ(path.num_pieces(), 2);
  expect_derivatives(path, 1e-7);
  const PathPoint left = path.eval(1.0, 0), right = path.eval(1.0, 1);
  EXPECT_LT((left.x - right.x).norm(), 1e-15);
  EXPECT_LT((left.xd - right.xd).norm(), 1e-15);
  EXPECT_LT((left.xdd + right.xdd).norm(), 1e-15);                  // +a then -a
  EXPECT_NEAR(left.xdd.norm(), 4.0 / 4.0 * (b - a).norm(), 1e-14);  // s'' = 4 / D^2
  EXPECT_LT((path.eval(2.0).x - b).norm(), 1e-15);
  EXPECT_LT(path.eval(2.0).xd.norm(), 1e-15);
}

TEST(Paths, CircleStaysOnItsCircle) {
  const Eigen::Vector2d c(0.4, -0.1);
  const double r = 0.3;
  CirclePath path(c, r, std::numbers::pi / 3, 1.5, 0.0, 4.0);
  expect_derivatives(path, 1e-7);
  for (int i = 0; i <= 40; ++i) {
    const PathPoint p = path.eval(0.1 * i);
    const Eigen::Vector2d x = p.x, v = p.xd;
    EXPECT_NEAR((x - c).norm(), r, 1e-15);
    EXPECT_NEAR((x - c).dot(v), 0.0, 1e-14);  // velocity tangent
  }
  EXPECT_LT((path.eval(0.0).x - (c + r * Eigen::Vector2d(0.5, std::sqrt(3.0) / 2))).norm(), 1e-15);
  // 1.5 revolutions end diametrically opposite the start.
  EXPECT_LT((path.eval(4.0).x - (2 * c - path.eval(0.0).x)).norm(), 1e-14);
  EXPECT_LT(path.eval(4.0).xd.norm(), 1e-14);
}

TEST(Paths, CircleAtAConstantRate) {
  const Eigen::Vector2d c(0.0, 0.0);
  CirclePath path(c, 0.5, 0.0, 2.0, 0.0, 4.0, TimeLaw::constant);
  expect_derivatives(path, 1e-7);
  const double w = 2 * std::numbers::pi * 2.0 / 4.0;
  for (double t : {0.0, 1.3, 4.0}) {
    EXPECT_NEAR(path.eval(t).xd.norm(), 0.5 * w, 1e-14);       // constant speed
    EXPECT_NEAR(path.eval(t).xdd.norm(), 0.5 * w * w, 1e-13);  // centripetal only
  }
  EXPECT_LT((path.eval(4.0).x - path.eval(0.0).x).norm(), 1e-14);  // whole revolutions
}

// Path::distance_range over [a, b] against |X| sampled densely: the range holds every sample, is
// attained where it says, and no sample is far inside it (the extremes are found, not bounded loosely).
void expect_distance_range(const Path& path, double a, double b, const std::string& what) {
  const Path::DistanceRange r = path.distance_range(a, b);
  constexpr int kSamples = 100000;
  double lo = INFINITY, hi = 0.0, speed = 0.0;
  for (int i = 0; i <= kSamples; ++i) {
    const double t = a + (b - a) * i / kSamples;
    const PathPoint p = path.eval(t);
    lo = std::min(lo, p.x.norm());
    hi = std::max(hi, p.x.norm());
    speed = std::max(speed, p.xd.norm());
  }
  // Between samples |X| moves by at most speed * (b - a) / kSamples / 2 (and speed is sampled too).
  const double slack = 2.0 * speed * (b - a) / kSamples + 1e-12;
  EXPECT_LE(r.least, lo + 1e-12) << what;
  EXPECT_GE(r.greatest, hi - 1e-12) << what;
  EXPECT_GE(r.least, lo - slack) << what;
  EXPECT_LE(r.greatest, hi + slack) << what;
  EXPECT_GE(r.t_least, a) << what;
  EXPECT_LE(r.t_least, b) << what;
  EXPECT_GE(r.t_greatest, a) << what;
  EXPECT_LE(r.t_greatest, b) << what;
  EXPECT_NEAR(path.eval(r.t_least).x.norm(), r.least, 1e-9) << what;
  EXPECT_NEAR(path.eval(r.t_greatest).x.norm(), r.greatest, 1e-9) << what;
}

TEST(Paths, DistanceRangeHoldsEverySampleAndIsAttained) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const std::string what = "trial " + std::to_string(trial);
    const double T = 1.0 + 0.5 * (u(rng) + 1.0);
    const double a = 0.3 * T * (u(rng) + 1.0) / 2.0, b = T - 0.3 * T * (u(rng) + 1.0) / 2.0;
    // Polynomials of degree 1 to 7 in two pieces that meet (so the extremes are values of eval).
    std::vector<double> x0, y0, x1, y1;
    const int degree = 1 + trial % 7;
    for (int k = 0; k <= degree; ++k)
      for (auto* c : {&x0, &y0, &x1, &y1}) c->push_back(u(rng) * 3.0);
    const PiecewisePolynomialPath first({{0.0, 0.5 * T, x0, y0, {}}}), second({{0.5 * T, T, x1, y1, {}}});
    const Eigen::Vector2d gap = first.eval(0.5 * T).x - second.eval(0.5 * T).x;
    x1[0] += gap.x();
    y1[0] += gap.y();
    const PiecewisePolynomialPath poly({{0.0, 0.5 * T, x0, y0, {}}, {0.5 * T, T, x1, y1, {}}});
    expect_distance_range(poly, 0.0, T, what + " polynomial");
    expect_distance_range(poly, a, b, what + " polynomial, part");
    // Lines, some passing close by the origin (least inside the segment).
    const Eigen::Vector2d p(u(rng), u(rng)),
        q = trial % 2 ? Eigen::Vector2d(-p + 0.1 * Eigen::Vector2d(u(rng), 0.0)) : Eigen::Vector2d(u(rng), u(rng));
    for (TimeLaw law : {TimeLaw::quintic, TimeLaw::bang_bang}) {
      const StraightLinePath line(p, q, law, 0.0, T);
      expect_distance_range(line, 0.0, T, what + " line");
      expect_distance_range(line, a, b, what + " line, part");
    }
    // Circles around or away from the origin, part of a turn or several, either way round.
    const Eigen::Vector2d c =
        trial % 3 == 0 ? Eigen::Vector2d(0.1 * u(rng), 0.1 * u(rng)) : Eigen::Vector2d(u(rng), u(rng));
    for (TimeLaw law : {TimeLaw::quintic, TimeLaw::constant}) {
      const CirclePath circle(c, 0.2 + (u(rng) + 1.0) / 2.0, 3.0 * u(rng), 2.0 * u(rng), 0.0, T, law);
      expect_distance_range(circle, 0.0, T, what + " circle");
      expect_distance_range(circle, a, b, what + " circle, part");
    }
  }
}

// The same in space: polynomials with z, lines and circles in a random plane off the origin.
TEST(Paths, DistanceRangeInSpace) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    const std::string what = "3-D trial " + std::to_string(trial);
    const double T = 1.5;
    std::vector<double> x, y, z;
    for (int k = 0; k <= 1 + trial % 5; ++k)
      for (auto* c : {&x, &y, &z}) c->push_back(u(rng));
    const PiecewisePolynomialPath poly({{0.0, T, x, y, z}});
    EXPECT_EQ(poly.dim(), 3);
    expect_distance_range(poly, 0.0, T, what + " polynomial");
    const Eigen::Vector3d p(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng));
    const StraightLinePath line(p, q, TimeLaw::quintic, 0.0, T);
    expect_distance_range(line, 0.2, T - 0.1, what + " line");
    const Eigen::Vector3d e = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    const Eigen::Vector3d f = e.cross(Eigen::Vector3d(u(rng), u(rng), u(rng))).normalized();
    const Eigen::Vector3d centre(u(rng), u(rng), u(rng));
    const CirclePath circle(centre, e, f, 0.3, u(rng), 1.5 * u(rng), 0.0, T, TimeLaw::quintic);
    EXPECT_EQ(circle.dim(), 3);
    expect_distance_range(circle, 0.0, T, what + " circle");
    expect_derivatives(circle, 1e-7);
    for (int i = 0; i <= 10; ++i) {  // at its radius from the centre, in its plane
      const Eigen::Vector3d point = circle.eval(0.15 * i).x;
      EXPECT_NEAR((point - centre).norm(), 0.3, 1e-15) << what;
      EXPECT_NEAR((point - centre).dot(e.cross(f)), 0.0, 1e-15) << what;
    }
  }
}

// A pass by the origin at distance d, inside a fixed sampling's step for small d: found where it is,
// by a polynomial and by a line.
TEST(Paths, DistanceRangeFindsANarrowDip) {
  const double c = 0.123456789;  // not on any round sampling grid
  for (double d : {1e-3, 1e-6, 1e-9}) {
    const PiecewisePolynomialPath poly({{0.0, 1.0, {-2.0 * c, 2.0}, {d}, {}}});  // x = 2 (t - c), y = d
    const StraightLinePath line(Eigen::Vector2d(-2.0 * c, d), Eigen::Vector2d(2.0 * (1.0 - c), d), TimeLaw::quintic,
                                0.0, 1.0);
    for (const Path* path : {static_cast<const Path*>(&poly), static_cast<const Path*>(&line)}) {
      const Path::DistanceRange r = path->distance_range(0.0, 1.0);
      EXPECT_NEAR(r.least, d, 1e-9 * d) << d;
      EXPECT_NEAR(path->eval(r.t_least).x.x(), 0.0, 1e-12) << d;
      EXPECT_NEAR(r.greatest, std::hypot(2.0 * (1.0 - c), d), 1e-12) << d;
    }
  }
}

}  // namespace
}  // namespace rrb
