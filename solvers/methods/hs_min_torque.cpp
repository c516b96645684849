// hs-min-torque: minimise |tau|^2 subject to J q_ddot = b, tau = M q_ddot + h (Hollerbach and Suh,
// 1987; docs/methods.md). The null-space least squares is shared with hs-min-torque-range.
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/kernels/weighted_torque.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

struct HsMinTorqueOptions {
  // J is singular when sigma_min / sigma_max falls below this; same meaning and default as
  // hs-pinv's (the particular solution J^+ b grows as 1/rcond).
  double min_rcond = 1e-3;
  double damping = 0.0;  // null-space damping k (1/s), added to the optimum in the inertia metric (docs/methods.md)

  static void declare(OptionBinder<HsMinTorqueOptions>& b) {
    b.real("min_rcond", &HsMinTorqueOptions::min_rcond,
           "J counts as singular when sigma_min/sigma_max of J is below this", Range::open(0.0, 1.0));
    declare_damping(b, &HsMinTorqueOptions::damping);
  }
};

class HsMinTorque final : public LocalMethod {
 public:
  using Options = HsMinTorqueOptions;
  static constexpr MethodFamily kFamily = MethodFamily::hollerbach_suh;
  explicit HsMinTorque(const Options& o) : options_(o) {}

  void reset(const Problem& p) override {
    const int n = p.robot.dof();
    solver_.resize(n, p.task_dim());
    damping_.resize(n, p.task_dim());
    w_ = VectorXd::Ones(n);  // W = I
    c_ = VectorXd::Zero(n);  // no offset
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    // Hollerbach and Suh 1987, minimum torque: min |M q_ddot + h|^2 s.t. J q_ddot = b.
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
  VectorXd w_, c_;  // n, the weights and offset of the shared solver
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(HsMinTorque, "hs-min-torque",
                          "Minimum torque norm |tau|^2 under exact tracking (Hollerbach-Suh)");

}  // namespace rrb
