#include "problems/load_measures.hpp"

#include <cmath>

namespace rrb {

double load_mean(const Eigen::Ref<const Eigen::VectorXd>& tau_norm) { return tau_norm.cwiseAbs().mean(); }

double load_deviation(const Eigen::Ref<const Eigen::VectorXd>& tau_norm) {
  // beta is scale-invariant: scaling by the largest magnitude first keeps huge torques from
  // overflowing the squares.
  const double peak = tau_norm.cwiseAbs().maxCoeff();
  if (!(peak > 0.0)) return 0.0;
  const auto a = tau_norm.cwiseAbs().array() / peak;  // an expression, not a temporary: no allocation
  return std::sqrt((a - a.mean()).square().sum() / a.square().sum());
}

bool in_band(const Eigen::Ref<const Eigen::VectorXd>& tau_norm, double r) {
  const double eps = load_mean(tau_norm);
  for (Eigen::Index i = 0; i < tau_norm.size(); ++i) {
    const double a = std::abs(tau_norm[i]);
    if (a < (1.0 - r) * eps || a > (1.0 + r) * eps) return false;
  }
  return true;
}

}  // namespace rrb
