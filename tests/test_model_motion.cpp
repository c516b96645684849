// The planar-chain model along a motion: the energy balance of a simulated motion (RK4 of the
// forward dynamics) under a sinusoidal torque and without torque, and the textbook two-link arm in
// closed form.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "planar_chain_cases.hpp"
#include "problems/model/planar_chain.hpp"

namespace {

using namespace rrb::testing;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;
using rrb::ChainWorkspace;
using rrb::PlanarChain;

// ---------------------------------------------------------------------------------------------
// 5. Energy balance along a simulated motion (RK4 of the forward dynamics).

struct SimResult {
  double max_balance_error = 0.0;  // max_t |E(t) - E(0) - W(t)|
  double energy_scale = 0.0;       // max_t of T, |V - V0|, |W|
  bool finite = true;              // every state and energy stayed finite
};

// Integrates qdd = M^-1 (tau(t) - h) with the work W = int tau . qd as an extra state.
template <class Torque>
SimResult simulate_energy_balance(const PlanarChain& c, const VectorXd& q0, const VectorXd& qd0, Torque torque,
                                  double duration, double dt) {
  const int n = c.dof();
  ChainWorkspace ws(c);
  MatrixXd M(n, n);
  VectorXd h(n);
  // State x = [q, qd, W].
  auto f = [&](double t, const VectorXd& x) {
    const VectorXd q = x.head(n), qd = x.segment(n, n);
    rrb::mass_matrix(c, q, ws, M);
    rrb::bias_forces(c, q, qd, ws, h);
    const VectorXd tau = torque(t);
    VectorXd dx(2 * n + 1);
    dx.head(n) = qd;
    dx.segment(n, n) = M.llt().solve(tau - h);
    dx[2 * n] = tau.dot(qd);
    return dx;
  };
  auto energy = [&](const VectorXd& x) {
    return rrb::kinetic_energy(c, x.head(n), x.segment(n, n), ws) + rrb::potential_energy(c, x.head(n), ws);
  };
  VectorXd x(2 * n + 1);
  x << q0, qd0, 0.0;
  const double E0 = energy(x), V0 = rrb::potential_energy(c, q0, ws);
  SimResult r;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const VectorXd k1 = f(t, x);
    const VectorXd k2 = f(t + 0.5 * dt, x + 0.5 * dt * k1);
    const VectorXd k3 = f(t + 0.5 * dt, x + 0.5 * dt * k2);
    const VectorXd k4 = f(t + dt, x + dt * k3);
    x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    const double E = energy(x), W = x[2 * n];
    const double T = rrb::kinetic_energy(c, x.head(n), x.segment(n, n), ws);
    const double V = rrb::potential_energy(c, x.head(n), ws);
    if (!x.allFinite() || !std::isfinite(E) || !std::isfinite(T) || !std::isfinite(V)) {
      r.finite = false;
      break;
    }
    r.max_balance_error = std::max(r.max_balance_error, std::abs(E - E0 - W));
    r.energy_scale = std::max({r.energy_scale, T, std::abs(V - V0), std::abs(W)});
  }
  return r;
}

TEST(PlanarChainDynamics, EnergyBalanceUnderSinusoidalTorque) {
  for (const Vector2d& grav : {Vector2d(0.0, -9.81), Vector2d(1.3, -9.2)}) {
    SCOPED_TRACE(grav.transpose());
    const PlanarChain c = make_chain(3, grav, 5001);
    const VectorXd q0 = (VectorXd(3) << 0.3, -0.7, 1.1).finished();
    const VectorXd qd0 = (VectorXd(3) << 0.5, -0.2, 0.8).finished();
    const std::array<double, 3> amp{12.0, -6.0, 3.0}, w{2.1, 3.7, 5.3}, ph{0.2, 1.0, -0.6};
    auto torque = [&](double t) {
      VectorXd tau(3);
      for (int i = 0; i < 3; ++i) {
        const auto k = static_cast<std::size_t>(i);
        tau[i] = amp[k] * std::sin(w[k] * t + ph[k]);
      }
      return tau;
    };
    const SimResult r = simulate_energy_balance(c, q0, qd0, torque, 1.0, 1e-4);
    ASSERT_TRUE(r.finite);
    ASSERT_GT(r.energy_scale, 1.0);  // the motion is not trivial
    EXPECT_LE(r.max_balance_error, 1e-6 * r.energy_scale)
        << "error " << r.max_balance_error << " scale " << r.energy_scale;
  }
}

TEST(PlanarChainDynamics, EnergyConservedWithoutTorque) {
  for (const Vector2d& grav : {Vector2d(0.0, -9.81), Vector2d(1.3, -9.2)}) {
    SCOPED_TRACE(grav.transpose());
    const PlanarChain c = make_chain(3, grav, 5002);
    const VectorXd q0 = (VectorXd(3) << -0.4, 0.9, -1.3).finished();
    const VectorXd qd0 = (VectorXd(3) << 1.0, -0.5, 0.3).finished();
    auto torque = [](double) { return VectorXd::Zero(3).eval(); };
    const SimResult r = simulate_energy_balance(c, q0, qd0, torque, 1.0, 1e-4);
    ASSERT_TRUE(r.finite);
    ASSERT_GT(r.energy_scale, 1.0);
    EXPECT_LE(r.max_balance_error, 1e-6 * r.energy_scale)
        << "drift " << r.max_balance_error << " scale " << r.energy_scale;
  }
}

// ---------------------------------------------------------------------------------------------
// 6. Textbook two-link arm.

TEST(PlanarChainDynamics, TwoLinkClosedForm) {
  std::mt19937 rng(6001);
  for (const double gmag : {9.81, 0.0, 3.7}) {
    for (unsigned seed : {61u, 62u, 63u}) {
      SCOPED_TRACE("g = " + std::to_string(gmag) + " seed " + std::to_string(seed));
      const PlanarChain c = make_chain(2, Vector2d(0.0, -gmag), seed);
      ChainWorkspace ws(c);
      const double m1 = c.links[0].mass, m2 = c.links[1].mass;
      const double l1 = c.links[0].length;
      const double a1 = c.links[0].com, a2 = c.links[1].com;
      const double I1 = c.links[0].inertia, I2 = c.links[1].inertia;
      for (int s = 0; s < kStates; ++s) {
        const VectorXd q = random_vector(rng, 2, -kPi, kPi);
        const VectorXd qd = random_vector(rng, 2, -3.0, 3.0);
        const double c2 = std::cos(q[1]), s2 = std::sin(q[1]);
        const double c1 = std::cos(q[0]), c12 = std::cos(q[0] + q[1]);
        Eigen::Matrix2d Mref;
        Mref(0, 0) = I1 + I2 + m1 * a1 * a1 + m2 * (l1 * l1 + a2 * a2 + 2.0 * l1 * a2 * c2);
        Mref(0, 1) = Mref(1, 0) = I2 + m2 * (a2 * a2 + l1 * a2 * c2);
        Mref(1, 1) = I2 + m2 * a2 * a2;
        Eigen::Vector2d href;
        href[0] = -m2 * l1 * a2 * s2 * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) + (m1 * a1 + m2 * l1) * gmag * c1 +
                  m2 * a2 * gmag * c12;
        href[1] = m2 * l1 * a2 * s2 * qd[0] * qd[0] + m2 * a2 * gmag * c12;
        const MatrixXd M = mass_matrix(c, q, ws);
        const VectorXd h = bias(c, q, qd, ws);
        EXPECT_LE(max_abs(M - Mref), 1e-12 * max_abs(Mref)) << "M\n" << M << "\nref\n" << Mref;
        EXPECT_LE(max_abs(h - href), 1e-12 * std::max(1.0, max_abs(href)))
            << "h " << h.transpose() << "\nref " << href.transpose();
      }
    }
  }
}

}  // namespace
