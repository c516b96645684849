// Test helpers shared by the method tests: seeded random states away from singularities, and the
// peak |tau'| from its definition.
#pragma once

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>

#include "solvers/stage.hpp"

namespace rrb::testing {

// sigma_min / sigma_max of A.
inline double sigma_ratio(const MatrixXd& A) {
  const Eigen::JacobiSVD<MatrixXd> svd(A);
  const VectorXd& sv = svd.singularValues();
  return sv[sv.size() - 1] / sv[0];
}

// max_i |tau'_i|, from the definition: tau_i / tau_max_i above zero, tau_i / |tau_min_i| below.
inline double peak(const Robot& r, const VectorXd& tau) {
  double pk = 0;
  for (Eigen::Index i = 0; i < tau.size(); ++i)
    pk = std::max(pk, tau[i] >= 0 ? tau[i] / r.tau_max()[i] : -tau[i] / std::abs(r.tau_min()[i]));
  return pk;
}

// Seeded random states (q, q_dot uniform in [-1.5, 1.5], t = 0.3 on the first piece) with
// sigma_min/sigma_max of J at least 1e-2 (well inside the methods' min_rcond = 1e-3).
class RandomStates {
 public:
  RandomStates(const Problem& p, unsigned seed) : p_(p), ws_(p.robot), s_(p), rng_(seed) {}
  const StageData& next() {
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    const int n = p_.robot.dof();
    for (;;) {
      const VectorXd q = VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng_); });
      const VectorXd qd = VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng_); });
      evaluate_stage(p_, 0.3, 0, q, qd, ws_, s_);
      if (sigma_ratio(s_.J) >= 1e-2) return s_;
    }
  }
  std::mt19937& rng() { return rng_; }

 private:
  const Problem& p_;
  RobotWorkspace ws_;
  StageData s_;
  std::mt19937 rng_;
};

}  // namespace rrb::testing
