#include "problems/load.hpp"

#include <cmath>

namespace rrb {

double load_mean(const Eigen::Ref<const Eigen::VectorXd>& tau_norm) {
  return tau_norm.cwiseAbs().mean();
}

double load_deviation(const Eigen::Ref<const Eigen::VectorXd>& tau_norm) {
  const double sq = tau_norm.squaredNorm();
  if (!(sq > 0.0)) return 0.0;
  const double mu = load_mean(tau_norm);
  return std::sqrt((tau_norm.cwiseAbs().array() - mu).square().sum() / sq);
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
