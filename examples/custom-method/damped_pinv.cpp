// example-damped-pinv: damped least squares, q_ddot = J^T (J J^T + lambda^2 I)^-1 b. Written only
// from docs/adding-a-method.md, against the installed headers.
#include <Eigen/LU>

#include "solvers/method.hpp"

namespace rrb {
namespace {

struct DampedPinvOptions {
  double lambda = 0.05;  // damping: trades tracking for bounded accelerations near singularities

  static void declare(OptionBinder<DampedPinvOptions>& b) {
    b.real("lambda", &DampedPinvOptions::lambda, "damping of the task-space inverse", Range::at_least(0.0));
  }
};

class DampedPinv final : public LocalMethod {
 public:
  using Options = DampedPinvOptions;
  static constexpr bool kExactTracking = false;  // the damping gives up exact tracking
  explicit DampedPinv(const Options& o) : options_(o) {}

  void reset(const Problem&) override {}

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    // m x m with m = s.m <= 6 task rows (2 in the plane, 3 for an arm's tip point): fixed capacity.
    using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
    Small A = options_.lambda * options_.lambda * Small::Identity(s.m, s.m);
    A.noalias() += s.J * s.J.transpose();
    const Eigen::FullPivLU<Small> lu(A);
    if (!lu.isInvertible()) return StepResult::failure(Status::singular, "J J^T + lambda^2 I is singular");
    qdd = s.J.transpose() * lu.solve(s.b);
    tau = s.M * qdd + s.h;
    return {};
  }

 private:
  Options options_;
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(DampedPinv, "example-damped-pinv", "Damped least squares (an out-of-tree example)");

}  // namespace rrb
