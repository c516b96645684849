// The forward kinematics and recursive Newton-Euler passes as templates on the scalar type, so that
// the same code runs on double (the fast path, instantiated in spatial_chain.cpp) and on a
// forward-mode dual number (problems/model/dual.hpp) for derivatives.
//
// Every spatial vector is expressed at the world origin in world axes (Featherstone, RBDA,
// Section 2.8 and Table 5.1 in its "absolute coordinates" form): a joint's motion subspace is
// s = (a, p x a) for a revolute joint about the world axis a through p and (0, a) for a prismatic
// one, body velocities add as v_i = v_{i-1} + s_i qd_i, and s_i's rate is v_i x s_i. A body's
// spatial inertia at the origin is held as (m, h = m c, I_O), I_O the rotational inertia about
// the origin, and applied with structured 3-vector products, never as a dense 6 x 6.
#pragma once

#include <Eigen/Geometry>  // cross products
#include <cmath>
#include <vector>

#include "problems/model/dual.hpp"
#include "problems/model/spatial_chain.hpp"

namespace rrb {

// sin and cos of one angle: one libm call for double (glibc's sincos), the generic pair otherwise.
template <class S>
inline void sin_cos(const S& x, S& s, S& c) {
  using std::cos;
  using std::sin;
  s = sin(x);
  c = cos(x);
}
inline void sin_cos(double x, double& s, double& c) { ::sincos(x, &s, &c); }
// On a dual number (nested or not) from one sin_cos of its value: one libm call in all, where sin
// and cos of a Dual2 apart make eight.
template <class T>
inline void sin_cos(const DualT<T>& x, DualT<T>& s, DualT<T>& c) {
  T sv, cv;
  sin_cos(x.v, sv, cv);
  s = {sv, cv * x.d};
  c = {cv, -(sv * x.d)};
}

// A signed permutation's rows known at compile time: column k of E is +-e_Rk.
template <int R0, int R1, int R2>
struct AxisPerm {
  static constexpr int r0 = R0, r1 = R1, r2 = R2;
};

// f(AxisPerm<...>{}) for body b's permutation (b.E_perm), so that the shuffles compile to register
// moves (runtime indices would go through memory and stall on store forwarding).
template <class F>
inline decltype(auto) with_axis_perm(const SpatialBody& b, F&& f) {
  switch (3 * b.E_row[0] + b.E_row[1]) {
    case 1:
      return f(AxisPerm<0, 1, 2>{});
    case 2:
      return f(AxisPerm<0, 2, 1>{});
    case 3:
      return f(AxisPerm<1, 0, 2>{});
    case 5:
      return f(AxisPerm<1, 2, 0>{});
    case 6:
      return f(AxisPerm<2, 0, 1>{});
    default:
      return f(AxisPerm<2, 1, 0>{});
  }
}

// Body poses, motion subspaces and inertias at the world origin; the tip frame. q: n.
template <class S, class Q>
void spatial_kinematics(const SpatialChain& c, const Q& q, SpatialWorkspaceT<S>& ws) {
  using V3 = Eigen::Matrix<S, 3, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;
  // The joint angles' sines and cosines first: no call inside the loop below, whose values can
  // then stay in registers.
  for (std::size_t i = 0; i < c.bodies.size(); ++i)
    if (c.bodies[i].type == SpatialJointType::revolute) sin_cos(S(q[static_cast<Eigen::Index>(i)]), ws.sq[i], ws.cq[i]);
  // The parent's rotation is read from ws.R, where it was written column by column, never copied
  // into a local M3: Eigen copies a 3 x 3 as packets [0,1], [2,3], ..., and the next body's load of
  // column 1 ([3,4]) then spans two stores still in flight, which stalls on store forwarding (24%
  // of this function in `perf annotate` when Rp was a local copy).
  const M3 identity = M3::Identity();
  const M3* Rpp = &identity;
  V3 pp = V3::Zero();
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    const M3& Rp = *Rpp;
    const SpatialBody& b = c.bodies[i];
    const auto k = static_cast<Eigen::Index>(i);
    M3 A;  // the joint frame in world axes, Rp E
    if (b.E_perm)
      with_axis_perm(b, [&](auto P) {
        using PT = decltype(P);
        A.col(0) = S(b.E_sign[0]) * Rp.col(PT::r0);
        A.col(1) = S(b.E_sign[1]) * Rp.col(PT::r1);
        A.col(2) = S(b.E_sign[2]) * Rp.col(PT::r2);
      });
    else
      A.noalias() = Rp * b.E.template cast<S>();
    V3 p = pp;
    p.noalias() += Rp * b.r.template cast<S>();
    M3& R = ws.R[i];
    const V3 a = A.col(2);  // the joint axis (z of the joint frame) in world axes
    if (b.type == SpatialJointType::revolute) {
      // R = A Rz(q): only the first two columns turn.
      const S sq = ws.sq[i], cq = ws.cq[i];
      R.col(0) = cq * A.col(0) + sq * A.col(1);
      R.col(1) = cq * A.col(1) - sq * A.col(0);
      R.col(2) = a;
      ws.sw[i] = a;
      ws.sv[i] = p.cross(a);
    } else {
      for (int col = 0; col < 3; ++col) R.col(col) = A.col(col);  // by columns: see Rpp above
      p += a * q[k];
      ws.sw[i].setZero();
      ws.sv[i] = a;
    }
    ws.p[i] = p;
    // Inertia about the world origin: I_O = I_c + m (|c|^2 1 - c c^T) (parallel axes).
    V3 cw = p;
    cw.noalias() += R * b.com.template cast<S>();
    const S m = S(b.mass);
    ws.h[i] = m * cw;
    // R I_c R^T and m c c^T are symmetric: the upper triangle is computed and mirrored.
    M3 RI;
    RI.noalias() = R * b.inertia.template cast<S>();
    M3& Io = ws.Io[i];
    const V3& h = ws.h[i];
    const S hc = h.dot(cw);
    for (int r = 0; r < 3; ++r)
      for (int col = r; col < 3; ++col) {
        S v = RI.row(r).dot(R.row(col)) - h[r] * cw[col];
        if (r == col) v += hc;
        Io(r, col) = v;
        Io(col, r) = v;
      }
    Rpp = &R;
    pp = p;
  }
  const M3& Rp = *Rpp;
  ws.R_tip.noalias() = Rp * c.tip_E.template cast<S>();
  ws.p_tip = pp;
  ws.p_tip.noalias() += Rp * c.tip_r.template cast<S>();
}

// Forward Newton-Euler pass after spatial_kinematics: body velocities and spatial accelerations
// without gravity, a_i = a_{i-1} + s_i qdd_i + v_i x s_i qd_i. qdd null means q_ddot = 0.
template <class S, class QD, class QDD>
void spatial_motion_pass(const SpatialChain& c, const QD& qd, const QDD* qdd, SpatialWorkspaceT<S>& ws) {
  using V3 = Eigen::Matrix<S, 3, 1>;
  V3 vw = V3::Zero(), vv = V3::Zero(), aw = V3::Zero(), av = V3::Zero();
  for (std::size_t i = 0; i < c.bodies.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const V3 uw = ws.sw[i] * qd[k], uv = ws.sv[i] * qd[k];  // s_i qd_i
    vw += uw;
    vv += uv;
    // Motion cross product v x u = (w x uw, w x uv + v x uw) (RBDA eq. 2.31).
    aw += vw.cross(uw);
    av += vw.cross(uv) + vv.cross(uw);
    if (qdd) {
      aw += ws.sw[i] * (*qdd)[k];
      av += ws.sv[i] * (*qdd)[k];
    }
    ws.vw[i] = vw;
    ws.vv[i] = vv;
    ws.aw[i] = aw;
    ws.av[i] = av;
  }
}

// Backward Newton-Euler pass after spatial_motion_pass: f_i = I_i (a_i - a_g) + v_i x* I_i v_i,
// gravity entering as the uniform acceleration (0, -g); joint forces tau_i = s_i . (sum of f over
// bodies i..n-1). tau: n.
template <class S, class T>
void spatial_force_pass(const SpatialChain& c, SpatialWorkspaceT<S>& ws, T& tau) {
  using V3 = Eigen::Matrix<S, 3, 1>;
  const V3 g = c.gravity.template cast<S>();
  V3 fn = V3::Zero(), ff = V3::Zero();
  for (std::size_t j = c.bodies.size(); j-- > 0;) {
    const S m = S(c.bodies[j].mass);
    const V3& h = ws.h[j];
    const V3& vw = ws.vw[j];
    const V3& vv = ws.vv[j];
    const V3 av = ws.av[j] - g;
    // Spatial inertia times motion (w, v): (I_O w + h x v, m v - h x w) (RBDA eq. 2.63).
    V3 n1 = h.cross(av), n2 = h.cross(vv);
    n1.noalias() += ws.Io[j] * ws.aw[j];
    n2.noalias() += ws.Io[j] * vw;
    const V3 f1 = m * av - h.cross(ws.aw[j]);
    const V3 f2 = m * vv - h.cross(vw);
    // Force cross product v x* f = (w x n + v x f, w x f) (RBDA eq. 2.32).
    fn += n1 + vw.cross(n2) + vv.cross(f2);
    ff += f1 + vw.cross(f2);
    ws.fn[j] = fn;
    ws.ff[j] = ff;
    tau[static_cast<Eigen::Index>(j)] = ws.sw[j].dot(fn) + ws.sv[j].dot(ff);
  }
}

// Recursive Newton-Euler with gravity: tau = M(q) qdd + h(q, qd). q, qd, qdd, tau: n.
template <class S, class Q, class QD, class QDD, class T>
void spatial_rnea(const SpatialChain& c, const Q& q, const QD& qd, const QDD& qdd, SpatialWorkspaceT<S>& ws, T& tau) {
  spatial_kinematics(c, q, ws);
  spatial_motion_pass(c, qd, &qdd, ws);
  spatial_force_pass(c, ws, tau);
}

// Recursive Newton-Euler in body coordinates (RBDA, Table 5.1 as written there): each body's
// velocity, acceleration and force in its own frame, so its inertia is the constant (m, h, I_O) of
// the workspace and no world rotation is accumulated; gravity enters as the base's acceleration
// -g. The inverse-dynamics fast path: fewer operations than the world-coordinate passes, which
// evaluate_stage uses because the Jacobian and CRBA need world quantities anyway. Uses ws.vw..ff
// as body-frame scratch. q, qd, qdd, tau: n; qdd null means q_ddot = 0.
template <class S, class Q, class QD, class QDD, class T>
void spatial_rnea_body(const SpatialChain& c, const Q& q, const QD& qd, const QDD* qdd, SpatialWorkspaceT<S>& ws,
                       T& tau) {
  using V3 = Eigen::Matrix<S, 3, 1>;
  using M3 = Eigen::Matrix<S, 3, 3>;
  const std::size_t n = c.bodies.size();
  V3 wp = V3::Zero(), vp = V3::Zero(), awp = V3::Zero(), avp = -c.gravity.template cast<S>();
  for (std::size_t i = 0; i < n; ++i) {
    const SpatialBody& b = c.bodies[i];
    const auto k = static_cast<Eigen::Index>(i);
    // X: the body frame in the parent's (rotation R, origin p).
    const M3 E = b.E.template cast<S>();
    M3& R = ws.R[i];
    V3& p = ws.p[i];
    p = b.r.template cast<S>();
    if (b.type == SpatialJointType::revolute) {
      S sq, cq;
      sin_cos(S(q[k]), sq, cq);
      R.col(0) = cq * E.col(0) + sq * E.col(1);
      R.col(1) = cq * E.col(1) - sq * E.col(0);
      R.col(2) = E.col(2);
    } else {
      R = E;
      p += E.col(2) * q[k];
    }
    // Motion from the parent's coordinates to the body's: w' = R^T w, v' = R^T (v + w x p).
    V3 w, v, aw, av;
    w.noalias() = R.transpose() * wp;
    v.noalias() = R.transpose() * (vp + wp.cross(p));
    aw.noalias() = R.transpose() * awp;
    av.noalias() = R.transpose() * (avp + awp.cross(p));
    const S qdi = qd[k];
    const S qddi = qdd ? S((*qdd)[k]) : S(0);
    // s = (e_z, 0) revolute, (0, e_z) prismatic; a += s qdd + v x s qd.
    if (b.type == SpatialJointType::revolute) {
      w[2] += qdi;
      aw += V3(w[1] * qdi, -w[0] * qdi, qddi);
      av += V3(v[1] * qdi, -v[0] * qdi, S(0));
    } else {
      v[2] += qdi;
      av += V3(w[1] * qdi, -w[0] * qdi, qddi);
    }
    ws.vw[i] = w;
    ws.vv[i] = v;
    // f = I a + v x* I v with I = (m, h, I_O) in body axes.
    const S m = S(b.mass);
    const V3& h = ws.local_h[i];
    V3 n1 = h.cross(av), n2 = h.cross(v);
    n1.noalias() += ws.local_Io[i] * aw;
    n2.noalias() += ws.local_Io[i] * w;
    const V3 f1 = m * av - h.cross(aw);
    const V3 f2 = m * v - h.cross(w);
    ws.fn[i] = n1 + w.cross(n2) + v.cross(f2);
    ws.ff[i] = f1 + w.cross(f2);
    wp = w;
    vp = v;
    awp = aw;
    avp = av;
  }
  // Backward: tau_i = s_i . f_i, then f_parent += X^T f (f' = R f, n' = R n + p x R f).
  for (std::size_t j = n; j-- > 0;) {
    const auto k = static_cast<Eigen::Index>(j);
    const V3& nf = ws.fn[j];
    const V3& ff = ws.ff[j];
    tau[k] = c.bodies[j].type == SpatialJointType::revolute ? nf[2] : ff[2];
    if (j == 0) break;
    V3 Rf, Rn;
    Rf.noalias() = ws.R[j] * ff;
    Rn.noalias() = ws.R[j] * nf;
    ws.ff[j - 1] += Rf;
    ws.fn[j - 1] += Rn + ws.p[j].cross(Rf);
  }
}

// After spatial_kinematics: out_j = lambda . (J's column j), J the tip's geometric Jacobian (its
// linear rows with lambda of 3, all six with lambda of 6). The linear part of column j is
// sv_j + sw_j x p_tip (every spatial vector of the kinematics is at the world origin, so the tip
// point moves at v + w x p_tip), the angular part sw_j.
template <class S, class L>
void spatial_jacobian_transpose_times(const SpatialChain& c, const SpatialWorkspaceT<S>& ws, const L& lambda,
                                      std::vector<S>& out) {
  using V3 = Eigen::Matrix<S, 3, 1>;
  const V3 l{S(lambda[0]), S(lambda[1]), S(lambda[2])};
  const bool pose = lambda.size() == 6;
  const V3 la = pose ? V3{S(lambda[3]), S(lambda[4]), S(lambda[5])} : V3::Zero();
  for (std::size_t j = 0; j < c.bodies.size(); ++j) {
    const V3 col = ws.sv[j] + ws.sw[j].cross(ws.p_tip);
    out[j] = l.dot(col);
    if (pose) out[j] += la.dot(ws.sw[j]);
  }
}

}  // namespace rrb
