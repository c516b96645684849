// n = 3: the exactly tracking torques at a state lie on a line, tau(s) = M (J^+ b + s z) + h, z the
// null vector of J. A dense scan of it (800001 points, s in [-100, 100] rad/s^2) for the paper note.
#pragma once

#include <Eigen/Core>

#include "problems/problem.hpp"

namespace rrb::paper {

struct LineScan {
  // The smallest band excursion (max_i | |tau'_i| / eps - 1 | - r) among torques within the limits
  // (max |tau'| <= 1): positive when no exactly tracking torque within the limits meets the band.
  double best_excursion_within_limits = 1e300;
  double lowest_beta_in_band = 1e300;                // among torques meeting the band, at any load
  double lowest_beta_in_band_within_limits = 1e300;  // and among those within the limits
};

LineScan scan_tracking_line(const Problem& p, double t, const Eigen::Vector3d& q, const Eigen::Vector3d& qd, double r);

}  // namespace rrb::paper
