// hs-min-torque-range: minimise sum_i ((tau_i - tau_mid_i) / tau_half_i)^2 subject to J q_ddot = b,
// the torque least squares weighted by the allowable range (Hollerbach and Suh, 1987; docs/methods.md).
// tau_mid = (tau_max + tau_min) / 2 and tau_half = (tau_max - tau_min) / 2, so asymmetric limits
// pull the optimum towards the middle of each joint's range rather than towards zero.
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/kernels/weighted_torque.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

struct HsMinTorqueRangeOptions {
  // J is singular when sigma_min / sigma_max falls below this; same meaning and default as
  // hs-pinv's (the particular solution J^+ b grows as 1/rcond).
  double min_rcond = 1e-3;
  double damping = 0.0;  // null-space damping k (1/s), added to the optimum in the inertia metric (docs/methods.md)

  static void declare(OptionBinder<HsMinTorqueRangeOptions>& b) {
    b.real("min_rcond", &HsMinTorqueRangeOptions::min_rcond,
           "J counts as singular when sigma_min/sigma_max of J is below this", Range::open(0.0, 1.0));
    declare_damping(b, &HsMinTorqueRangeOptions::damping);
  }
};

class HsMinTorqueRange final : public LocalMethod {
 public:
  using Options = HsMinTorqueRangeOptions;
  static constexpr MethodFamily kFamily = MethodFamily::hollerbach_suh;
  explicit HsMinTorqueRange(const Options& o) : options_(o) {}

  void reset(const Problem& p) override {
    solver_.resize(p.robot.dof(), p.task_dim());
    damping_.resize(p.robot.dof(), p.task_dim());
    // The loader guarantees tau_max > 0 > tau_min, so tau_half > 0 and W is positive.
    c_ = 0.5 * (p.robot.tau_max() + p.robot.tau_min());                   // tau_mid
    w_ = (0.5 * (p.robot.tau_max() - p.robot.tau_min())).cwiseInverse();  // 1 / tau_half
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    // Hollerbach and Suh 1987, range-weighted minimum torque: min |W (M q_ddot + h - tau_mid)|^2,
    // W = diag(1 / tau_half), s.t. J q_ddot = b.
    StepResult r = solver_.solve(s, w_, c_, options_.min_rcond, qdd);
    if (r.ok()) r = damping_.add(s, options_.damping, qdd);  // - k (I - J_M^+ J) q_dot
    if (!r.ok()) return r;
    tau.noalias() = s.M * qdd;  // eq. 8 with B = I
    tau += s.h;
    return {};
  }

 private:
  Options options_;
  WeightedTorqueSolver solver_;
  InertiaNullSpaceDamping damping_;
  VectorXd w_, c_;  // n, 1 / tau_half and tau_mid
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(HsMinTorqueRange, "hs-min-torque-range",
                          "Torque least squares weighted by the allowable range, about its middle (Hollerbach-Suh)");

}  // namespace rrb
