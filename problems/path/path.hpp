// Desired end-effector paths X_des(t), X_dot_des(t), X_ddot_des(t): in the plane (2 coordinates)
// for a planar arm, in space (3 coordinates) for a spatial one.
//
// A path is made of pieces on which it is smooth; between pieces it may jump in acceleration
// (the paper's path does at t = T). The rollout never integrates across a breakpoint and evaluates
// each piece with its own one-sided values, which keeps RK4 at its order (docs/methods.md, Integration).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace rrb {

// A point of the path: 2 or 3 coordinates (fixed capacity, so a PathPoint never allocates).
using PointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;

struct PathPoint {
  PointVector x;    // m
  PointVector xd;   // m/s
  PointVector xdd;  // m/s^2
  // A pose path's orientation (problems/path/orientation.hpp), world axes; unset otherwise.
  bool oriented = false;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d wd = Eigen::Vector3d::Zero();  // rad/s^2
};

class Path {
 public:
  virtual ~Path() = default;
  // Breakpoints t_0 < t_1 < ... < t_K; piece k spans [t_k, t_{k+1}].
  const std::vector<double>& breaks() const { return breaks_; }
  int num_pieces() const { return static_cast<int>(breaks_.size()) - 1; }
  double start_time() const { return breaks_.front(); }
  double end_time() const { return breaks_.back(); }
  // The number of coordinates of a point: 2 (planar) or 3 (spatial).
  virtual int dim() const = 0;
  // The piece k with t in [t_k, t_{k+1}); the last piece also holds its end time.
  int piece_at(double t) const;
  // Values of piece k at t (t within that piece's span; at its ends the one-sided values).
  virtual PathPoint eval(double t, int piece) const = 0;
  PathPoint eval(double t) const { return eval(t, piece_at(t)); }
  // The least and greatest distance |X(t)| from the origin over t in [a, b] (a <= b) and where they
  // are, exact but for rounding: from the geometry of a line or circle (over the span of their time
  // law), and for polynomials at the ends and at every real root of d|X|^2/dt (the first and last
  // pieces extend past the path's ends as eval's do). Not finite when the path is not.
  struct DistanceRange {
    double least = 0.0, t_least = 0.0, greatest = 0.0, t_greatest = 0.0;
  };
  virtual DistanceRange distance_range(double a, double b) const = 0;

 protected:
  std::vector<double> breaks_;
};

// Segments of polynomials in absolute time: x(t) = sum_k x_k t^k, y(t) and z(t) likewise. A path
// whose segments have no z coefficients is planar.
class PiecewisePolynomialPath final : public Path {
 public:
  struct Segment {
    double t0 = 0.0, t1 = 0.0;
    std::vector<double> x, y, z;  // ascending powers of t; z empty on a planar path
  };
  explicit PiecewisePolynomialPath(std::vector<Segment> segments);  // contiguous, t0 < t1
  using Path::eval;
  int dim() const override { return dim_; }
  PathPoint eval(double t, int piece) const override;
  DistanceRange distance_range(double a, double b) const override;
  const std::vector<Segment>& segments() const { return segments_; }

 private:
  std::vector<Segment> segments_;
  int dim_ = 2;
};

// Scalar time law s(t) from 0 to 1 over [t0, t1], at rest at both ends.
enum class TimeLaw {
  quintic,    // s = 10 u^3 - 15 u^4 + 6 u^5, u = (t - t0)/(t1 - t0): zero velocity and acceleration at the ends
  bang_bang,  // constant acceleration to the midpoint, constant deceleration after (two pieces)
  constant,   // s = u: constant rate, not at rest at the ends (circles only)
  smooth_start  // from rest, the rate rises as a smoothstep over a ramp time, then stays constant to
                // the end (circles only; two pieces, continuous in acceleration at the join)
};

class StraightLinePath final : public Path {
 public:
  // start and end of the same dimension, 2 or 3.
  StraightLinePath(PointVector start, PointVector end, TimeLaw law, double t0, double t1);
  using Path::eval;
  int dim() const override { return static_cast<int>(start_.size()); }
  PathPoint eval(double t, int piece) const override;
  DistanceRange distance_range(double a, double b) const override;

 private:
  PointVector start_, end_;
  TimeLaw law_;
};

// X = centre + radius (cos theta u + sin theta v), theta = start_angle + 2 pi revolutions s(t),
// with a quintic s (at rest at both ends) or a constant rate. In the plane u and v are the x and y
// axes; in space they are two orthonormal vectors spanning the circle's plane.
class CirclePath final : public Path {
 public:
  CirclePath(Eigen::Vector2d centre, double radius, double start_angle, double revolutions, double t0, double t1,
             TimeLaw law = TimeLaw::quintic);
  // ramp: the smooth_start law's ramp time, 0 < ramp < t1 - t0 (unused by the other laws).
  CirclePath(Eigen::Vector3d centre, Eigen::Vector3d u, Eigen::Vector3d v, double radius, double start_angle,
             double revolutions, double t0, double t1, TimeLaw law, double ramp = 0.0);
  using Path::eval;
  int dim() const override { return static_cast<int>(centre_.size()); }
  PathPoint eval(double t, int piece) const override;
  DistanceRange distance_range(double a, double b) const override;

 private:
  PointVector centre_, u_, v_;
  double radius_, start_angle_, revolutions_;
  TimeLaw law_;
  double ramp_ = 0.0;
};

}  // namespace rrb
