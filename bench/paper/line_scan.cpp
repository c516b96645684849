#include "bench/paper/line_scan.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "problems/load_measures.hpp"
#include "solvers/stage.hpp"

namespace rrb::paper {

LineScan scan_tracking_line(const Problem& p, double t, const Eigen::Vector3d& q, const Eigen::Vector3d& qd, double r) {
  RobotWorkspace ws(p.robot);
  StageData s(p);
  evaluate_stage(p, t, p.path->piece_at(t), q, qd, ws, s);
  const Eigen::Vector3d z =
      Eigen::Vector3d(s.J.row(0).transpose()).cross(Eigen::Vector3d(s.J.row(1).transpose())).normalized();
  const Eigen::Matrix2d JJt = s.J * s.J.transpose();
  const Eigen::Vector3d qp = s.J.transpose() * JJt.ldlt().solve(s.b);
  LineScan out;
  Eigen::VectorXd tau(3), tn(3);
  const auto at = [&](double x) {
    tau = s.M * (qp + x * z) + s.h;
    normalised_torque(p.robot, tau, tn);
  };
  const auto take_beta = [&] {
    const double beta = load_deviation(tn);
    out.lowest_beta_in_band = std::min(out.lowest_beta_in_band, beta);
    if (tn.cwiseAbs().maxCoeff() <= 1.0)
      out.lowest_beta_in_band_within_limits = std::min(out.lowest_beta_in_band_within_limits, beta);
  };
  bool was_in = false;
  for (int i = -400000; i <= 400000; ++i) {
    const double x = i * 2.5e-4;
    at(x);
    const double eps = load_mean(tn);
    if (!(eps > 0)) continue;
    const bool in = in_band(tn, r);
    if (tn.cwiseAbs().maxCoeff() <= 1.0)
      out.best_excursion_within_limits =
          std::min(out.best_excursion_within_limits, (tn.cwiseAbs().array() / eps - 1.0).abs().maxCoeff() - r);
    if (in) take_beta();
    if (i > -400000 && in != was_in) {
      // The band's edge between the last two points, by bisection: its beta, from the inside.
      double a = x - 2.5e-4, b = x;  // in band at a iff was_in
      for (int k = 0; k < 60; ++k) {
        const double m = 0.5 * (a + b);
        at(m);
        (in_band(tn, r) == was_in ? a : b) = m;
      }
      at(was_in ? a : b);
      if (in_band(tn, r)) take_beta();
    }
    was_in = in;
  }
  return out;
}

}  // namespace rrb::paper
