// Dual numbers for forward-mode differentiation of the models' recursions: Dual, a + b eps
// (eps^2 = 0) with one derivative direction, and its Eigen NumTraits, so that fixed-size Eigen
// matrices of duals run the model's templates (spatial_templates.hpp, planar_chain_derivatives):
// seeding q_j's derivative with 1 gives d/dq_j of every result. Dual is DualT<double>; nested,
// Dual2 = DualT<Dual> is forward over forward: (a + b e1) + (c + d e1) e2, seeded with b = 1 along
// one direction and c = 1 along another, gives the mixed second derivative in d (x.d.d), which is how
// the spatial templates are differentiated twice. HDual (hyper-dual) carries two directions and
// their mixed second derivative in four plain doubles, for the planar chain's scalar recursions.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <type_traits>

namespace rrb {

// The arithmetic is forced inline: a nested dual's operators are small, and called out of line
// (through the shared library's PLT, as GCC chose to) they cost more than the work they do.
#define RRB_DUAL_INLINE [[gnu::always_inline]] inline

template <class T>
struct DualT {
  T v{};  // value
  T d{};  // derivative along the seeded direction
  DualT() = default;
  DualT(T value, T derivative = T(0)) : v(value), d(derivative) {}  // NOLINT: implicit
  // A constant of a nested dual from a plain number (one conversion, as for Dual).
  template <class U, std::enable_if_t<std::is_arithmetic_v<U> && !std::is_arithmetic_v<T>, int> = 0>
  DualT(U value) : v(value), d(0) {}  // NOLINT: implicit

  RRB_DUAL_INLINE DualT& operator+=(const DualT& o) {
    v += o.v;
    d += o.d;
    return *this;
  }
  RRB_DUAL_INLINE DualT& operator-=(const DualT& o) {
    v -= o.v;
    d -= o.d;
    return *this;
  }
  RRB_DUAL_INLINE DualT& operator*=(const DualT& o) {
    d = d * o.v + v * o.d;
    v *= o.v;
    return *this;
  }
  RRB_DUAL_INLINE DualT& operator/=(const DualT& o) {
    d = (d * o.v - v * o.d) / (o.v * o.v);
    v /= o.v;
    return *this;
  }
  // Hidden friends, so that a plain number converts on either side (2.0 * x).
  RRB_DUAL_INLINE friend DualT operator+(DualT a, const DualT& b) { return a += b; }
  RRB_DUAL_INLINE friend DualT operator-(DualT a, const DualT& b) { return a -= b; }
  RRB_DUAL_INLINE friend DualT operator*(DualT a, const DualT& b) { return a *= b; }
  RRB_DUAL_INLINE friend DualT operator/(DualT a, const DualT& b) { return a /= b; }
  RRB_DUAL_INLINE friend DualT operator-(const DualT& a) { return {-a.v, -a.d}; }
  RRB_DUAL_INLINE friend DualT operator+(const DualT& a) { return a; }
  RRB_DUAL_INLINE friend bool operator<(const DualT& a, const DualT& b) { return a.v < b.v; }
  RRB_DUAL_INLINE friend bool operator>(const DualT& a, const DualT& b) { return a.v > b.v; }
  RRB_DUAL_INLINE friend bool operator<=(const DualT& a, const DualT& b) { return a.v <= b.v; }
  RRB_DUAL_INLINE friend bool operator>=(const DualT& a, const DualT& b) { return a.v >= b.v; }
  RRB_DUAL_INLINE friend bool operator==(const DualT& a, const DualT& b) { return a.v == b.v && a.d == b.d; }
  RRB_DUAL_INLINE friend bool operator!=(const DualT& a, const DualT& b) { return !(a == b); }

  RRB_DUAL_INLINE friend DualT sin(const DualT& a) {
    using std::cos;
    using std::sin;
    return {sin(a.v), cos(a.v) * a.d};
  }
  RRB_DUAL_INLINE friend DualT cos(const DualT& a) {
    using std::cos;
    using std::sin;
    return {cos(a.v), -sin(a.v) * a.d};
  }
  RRB_DUAL_INLINE friend DualT sqrt(const DualT& a) {
    using std::sqrt;
    const T s = sqrt(a.v);
    return {s, a.d / (T(2) * s)};
  }
  RRB_DUAL_INLINE friend DualT abs(const DualT& a) { return a.v < T(0) ? -a : a; }
  RRB_DUAL_INLINE friend DualT abs2(const DualT& a) { return a * a; }
  RRB_DUAL_INLINE friend DualT conj(const DualT& a) { return a; }
  RRB_DUAL_INLINE friend DualT real(const DualT& a) { return a; }
  RRB_DUAL_INLINE friend DualT imag(const DualT&) { return {}; }
};

using Dual = DualT<double>;
using Dual2 = DualT<Dual>;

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
template <class T>
struct NumTraits<rrb::DualT<T>> : NumTraits<double> {
  using Real = rrb::DualT<T>;
  using NonInteger = rrb::DualT<T>;
  using Nested = rrb::DualT<T>;
  using Literal = rrb::DualT<T>;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 2 * NumTraits<T>::ReadCost,
    AddCost = 2 * NumTraits<T>::AddCost,
    MulCost = 3 * NumTraits<T>::MulCost
  };
};
}  // namespace Eigen
