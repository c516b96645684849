// hs-pinv: q_ddot = J^+ b, the unweighted pseudo-inverse (Hollerbach and Suh, 1987; docs/methods.md).
#include "solvers/kernels/linalg.hpp"
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

struct HsPinvOptions {
  // J is singular when sigma_min / sigma_max falls below this. Below 1e-3 the minimum-norm
  // acceleration grows as 1/rcond and RK4 at a millisecond step diverges within a few steps
  // (measured on a path that pulls the arm straight: tests/test_rollout.cpp).
  double min_rcond = 1e-3;
  double damping = 0.0;  // null-space damping k (1/s), projected in the Euclidean metric of J^+ (docs/methods.md)

  static void declare(OptionBinder<HsPinvOptions>& b) {
    b.real("min_rcond", &HsPinvOptions::min_rcond, "J counts as singular when sigma_min/sigma_max of J is below this",
           Range::open(0.0, 1.0));
    declare_damping(b, &HsPinvOptions::damping);
  }
};

class HsPinv final : public LocalMethod {
 public:
  using Options = HsPinvOptions;
  static constexpr MethodFamily kFamily = MethodFamily::hollerbach_suh;
  explicit HsPinv(const Options& o) : options_(o) {}

  void reset(const Problem& p) override { lq_.resize(p.robot.dof(), p.task_dim()); }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    const double rcond = lq_.factorise(s.J);
    if (!(rcond >= options_.min_rcond))  // NaN counts as singular
      return StepResult::failure(Status::singular,
                                 "J is singular (sigma_min/sigma_max = " + format_number(rcond) + ")");
    lq_.min_norm_solve(s.b, qdd);  // eq. 4 solved in the least-norm sense
    add_null_space_damping(lq_, s.qd, options_.damping, qdd);  // -k (I - J^+ J) q_dot
    tau.noalias() = s.M * qdd;     // eq. 8 with B = I
    tau += s.h;
    return {};
  }

 private:
  Options options_;
  TaskLQ lq_;
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(HsPinv, "hs-pinv", "Unweighted pseudo-inverse q_ddot = J^+ b (Hollerbach-Suh baseline)");

}  // namespace rrb
