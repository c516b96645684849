// Paths: derivatives against finite differences of position, continuity where promised, and the
// geometry each type promises.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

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

}  // namespace
}  // namespace rrb
