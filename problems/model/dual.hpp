// Dual numbers for forward-mode differentiation of the models' recursions: Dual, a + b eps
// (eps^2 = 0) with one derivative direction, and its Eigen NumTraits, so that fixed-size Eigen
// matrices of duals run the model's templates (spatial_templates.hpp, planar_chain_derivatives):
// seeding q_j's derivative with 1 gives d/dq_j of every result. HDual (hyper-dual) carries two
// directions and their mixed second derivative.
#pragma once

#include <Eigen/Core>
#include <cmath>

namespace rrb {

struct Dual {
  double v = 0.0;  // value
  double d = 0.0;  // derivative along the seeded direction
  Dual() = default;
  Dual(double value, double derivative = 0.0) : v(value), d(derivative) {}  // NOLINT: implicit

  Dual& operator+=(const Dual& o) {
    v += o.v;
    d += o.d;
    return *this;
  }
  Dual& operator-=(const Dual& o) {
    v -= o.v;
    d -= o.d;
    return *this;
  }
  Dual& operator*=(const Dual& o) {
    d = d * o.v + v * o.d;
    v *= o.v;
    return *this;
  }
  Dual& operator/=(const Dual& o) {
    d = (d * o.v - v * o.d) / (o.v * o.v);
    v /= o.v;
    return *this;
  }
};

inline Dual operator+(Dual a, const Dual& b) { return a += b; }
inline Dual operator-(Dual a, const Dual& b) { return a -= b; }
inline Dual operator*(Dual a, const Dual& b) { return a *= b; }
inline Dual operator/(Dual a, const Dual& b) { return a /= b; }
inline Dual operator-(const Dual& a) { return {-a.v, -a.d}; }
inline Dual operator+(const Dual& a) { return a; }
inline bool operator<(const Dual& a, const Dual& b) { return a.v < b.v; }
inline bool operator>(const Dual& a, const Dual& b) { return a.v > b.v; }
inline bool operator<=(const Dual& a, const Dual& b) { return a.v <= b.v; }
inline bool operator>=(const Dual& a, const Dual& b) { return a.v >= b.v; }
inline bool operator==(const Dual& a, const Dual& b) { return a.v == b.v && a.d == b.d; }
inline bool operator!=(const Dual& a, const Dual& b) { return !(a == b); }

inline Dual sin(const Dual& a) { return {std::sin(a.v), std::cos(a.v) * a.d}; }
inline Dual cos(const Dual& a) { return {std::cos(a.v), -std::sin(a.v) * a.d}; }
inline Dual sqrt(const Dual& a) {
  const double s = std::sqrt(a.v);
  return {s, a.d / (2.0 * s)};
}
inline Dual abs(const Dual& a) { return a.v < 0 ? -a : a; }
inline Dual abs2(const Dual& a) { return a * a; }
inline Dual conj(const Dual& a) { return a; }
inline Dual real(const Dual& a) { return a; }
inline Dual imag(const Dual&) { return {}; }

// Hyper-dual number (forward over forward) with two directions: v + a e1 + b e2 + ab e1 e2,
// e1^2 = e2^2 = 0; ab carries the second derivative along (e1, e2).
struct HDual {
  double v = 0.0, a = 0.0, b = 0.0, ab = 0.0;
};
inline HDual operator+(HDual x, HDual y) { return {x.v + y.v, x.a + y.a, x.b + y.b, x.ab + y.ab}; }
inline HDual operator-(HDual x, HDual y) { return {x.v - y.v, x.a - y.a, x.b - y.b, x.ab - y.ab}; }
inline HDual operator-(HDual x) { return {-x.v, -x.a, -x.b, -x.ab}; }
inline HDual operator*(HDual x, HDual y) {
  return {x.v * y.v, x.v * y.a + x.a * y.v, x.v * y.b + x.b * y.v, x.v * y.ab + x.a * y.b + x.b * y.a + x.ab * y.v};
}
inline HDual operator*(double k, HDual x) { return {k * x.v, k * x.a, k * x.b, k * x.ab}; }
inline HDual& operator+=(HDual& x, HDual y) { return x = x + y; }
// f(x) with f' = d1, f'' = d2 at x.v.
inline HDual chain(HDual x, double f, double d1, double d2) {
  return {f, d1 * x.a, d1 * x.b, d1 * x.ab + d2 * x.a * x.b};
}
inline HDual cos(HDual x) {
  const double c = std::cos(x.v), s = std::sin(x.v);
  return chain(x, c, -s, -c);
}
inline HDual sin(HDual x) {
  const double c = std::cos(x.v), s = std::sin(x.v);
  return chain(x, s, c, -s);
}

}  // namespace rrb

namespace Eigen {
template <>
struct NumTraits<rrb::Dual> : NumTraits<double> {
  using Real = rrb::Dual;
  using NonInteger = rrb::Dual;
  using Nested = rrb::Dual;
  using Literal = rrb::Dual;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2,
    AddCost = 2,
    MulCost = 3
  };
};
}  // namespace Eigen
