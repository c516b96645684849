// Test helpers for the spatial model: the two arms of problems/robots/ read from URDF, seeded
// random states, and the largest-entry norm used by every comparison.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "problems/model/urdf.hpp"

namespace rrb::testing {

struct Arm {
  std::string name, file, base, tip;
};

// Gravity along -z; the tip point is the flange origin.
inline const Arm kPanda{"panda", std::string(RRB_SOURCE_DIR) + "/problems/robots/panda.urdf", "panda_link0",
                        "panda_link8"};
inline const Arm kIiwa{"iiwa14", std::string(RRB_SOURCE_DIR) + "/problems/robots/iiwa14.urdf", "base", "iiwa_link_ee"};
inline const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

inline SpatialChain load_arm(const Arm& a, const Eigen::Vector3d& tip_offset = Eigen::Vector3d::Zero(),
                             const Eigen::Vector3d& gravity = kGravity) {
  return read_urdf_chain(a.file, a.base, a.tip, tip_offset, gravity);
}

// Uniform in [lo, hi] per entry.
inline Eigen::VectorXd random_vector(std::mt19937& rng, Eigen::Index n, double lo, double hi) {
  std::uniform_real_distribution<double> d(lo, hi);
  return Eigen::VectorXd::NullaryExpr(n, [&](Eigen::Index) { return d(rng); });
}

// Largest absolute entry; infinite when any entry is NaN or infinite, so that a comparison with a
// tolerance fails instead of passing on a NaN.
template <class Derived>
double max_abs(const Eigen::MatrixBase<Derived>& a) {
  return a.allFinite() ? a.cwiseAbs().maxCoeff() : std::numeric_limits<double>::infinity();
}

}  // namespace rrb::testing
