// Load-distribution measures (docs/methods.md): normalised torque, eps, beta, band test.
#pragma once

#include <Eigen/Core>

namespace rrb {

// eps = (1/n) sum |tau'_i|: the mean normalised load.
double load_mean(const Eigen::Ref<const Eigen::VectorXd>& tau_norm);

// beta = sqrt( sum (|tau'_i| - eps)^2 / sum tau'_i^2 ), eq. 18 with magnitudes (docs/methods.md); 0 is a
// perfect share. All torques zero is a perfect share too: beta = 0 there, never 0/0.
double load_deviation(const Eigen::Ref<const Eigen::VectorXd>& tau_norm);

// The acceptable band of eq. 12: (1 - r) eps <= |tau'_i| <= (1 + r) eps for every i.
bool in_band(const Eigen::Ref<const Eigen::VectorXd>& tau_norm, double r);

}  // namespace rrb
