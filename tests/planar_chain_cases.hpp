// The planar chains the model's tests share (test_model*.cpp, test_mujoco.cpp): seeded random chains of 2 to 8 links
// under several gravities, random vectors, and the model's functions returning their results.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "problems/model/planar_chain.hpp"

namespace rrb::testing {

using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

constexpr double kPi = 3.14159265358979323846;

// A chain with non-uniform, seeded-random parameters.
inline PlanarChain make_chain(int n, const Vector2d& gravity, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> mass(0.4, 3.0), length(0.3, 1.3), frac(0.15, 0.85), inertia(0.005, 0.25);
  PlanarChain c;
  for (int i = 0; i < n; ++i) {
    rrb::Link L;
    L.mass = mass(rng);
    L.length = length(rng);
    L.com = frac(rng) * L.length;
    L.inertia = inertia(rng);
    c.links.push_back(L);
  }
  c.gravity = gravity;
  c.tau_max = VectorXd::Constant(n, 50.0);
  c.tau_min = -c.tau_max;
  return c;
}

struct ChainCase {
  std::string name;
  PlanarChain chain;
};

inline std::vector<ChainCase> test_chains() {
  const Vector2d g_down(0.0, -9.81), g_tilt(1.3, -9.2), g_zero(0.0, 0.0);
  std::vector<ChainCase> v;
  v.push_back({"n2_down", make_chain(2, g_down, 11)});
  v.push_back({"n2_zero", make_chain(2, g_zero, 12)});
  v.push_back({"n3_tilt", make_chain(3, g_tilt, 13)});
  v.push_back({"n3_zero", make_chain(3, g_zero, 14)});
  v.push_back({"n5_down", make_chain(5, g_down, 15)});
  v.push_back({"n5_zero", make_chain(5, g_zero, 16)});
  v.push_back({"n8_tilt", make_chain(8, g_tilt, 17)});
  v.push_back({"n8_down", make_chain(8, g_down, 18)});
  // One link without rotational inertia (allowed: inertia >= 0) and a COM at the joint.
  PlanarChain odd = make_chain(4, g_tilt, 19);
  odd.links[1].inertia = 0.0;
  odd.links[2].com = 0.0;
  v.push_back({"n4_tilt_degenerate_link", odd});
  return v;
}

inline VectorXd random_vector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

// Largest absolute entry; infinite when any entry is NaN or infinite, so that a comparison
// against a tolerance fails instead of silently ignoring a NaN.
inline double max_abs(const MatrixXd& a) {
  return a.allFinite() ? a.cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
}

inline MatrixXd mass_matrix(const PlanarChain& c, const VectorXd& q, ChainWorkspace& ws) {
  MatrixXd M(c.dof(), c.dof());
  rrb::mass_matrix(c, q, ws, M);
  return M;
}

inline VectorXd bias(const PlanarChain& c, const VectorXd& q, const VectorXd& qd, ChainWorkspace& ws) {
  VectorXd h(c.dof());
  rrb::bias_forces(c, q, qd, ws, h);
  return h;
}

inline VectorXd rnea(const PlanarChain& c, const VectorXd& q, const VectorXd& qd, const VectorXd& qdd, ChainWorkspace& ws) {
  VectorXd tau(c.dof());
  rrb::inverse_dynamics(c, q, qd, qdd, ws, tau);
  return tau;
}

inline Matrix2Xd jac(const PlanarChain& c, const VectorXd& q, ChainWorkspace& ws) {
  Matrix2Xd J(2, c.dof());
  rrb::jacobian(c, q, ws, J);
  return J;
}

constexpr int kStates = 12;  // random states per chain

}  // namespace rrb::testing
