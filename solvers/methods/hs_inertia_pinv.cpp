// hs-inertia-pinv: q_ddot = M^-1 J^T (J M^-1 J^T)^-1 b, the inertia-weighted pseudo-inverse
// (Hollerbach and Suh, 1987; docs/methods.md). It minimises q_ddot^T M q_ddot subject to J q_ddot = b.

#include "solvers/kernels/linalg.hpp"
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

struct HsInertiaPinvOptions {
  // J M^-1 J^T counts as singular when sqrt(lambda_min / lambda_max) of it is below this: the
  // sigma_min/sigma_max of J L^-T (M = L L^T), so it reduces to hs-pinv's test on J when M = I,
  // and shares its default for the same reason (the acceleration grows as 1/rcond).
  double min_rcond = 1e-3;
  double damping = 0.0;  // null-space damping k (1/s), projected in the inertia metric (docs/methods.md)

  static void declare(OptionBinder<HsInertiaPinvOptions>& b) {
    b.real("min_rcond", &HsInertiaPinvOptions::min_rcond,
           "J M^-1 J^T counts as singular when sqrt(lambda_min/lambda_max) of it is below this", Range::open(0.0, 1.0));
    declare_damping(b, &HsInertiaPinvOptions::damping);
  }
};

class HsInertiaPinv final : public LocalMethod {
 public:
  using Options = HsInertiaPinvOptions;
  static constexpr MethodFamily kFamily = MethodFamily::hollerbach_suh;
  explicit HsInertiaPinv(const Options& o) : options_(o) {}

  void reset(const Problem& p) override {
    const int n = p.robot.dof();
    llt_.resize(n);
    g_.resize(n, p.task_dim());
    jl_.resize(p.task_dim(), n);
    lq_.resize(n, p.task_dim());
    work_.resize(n);
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    if (!llt_.compute(s.M))  // M = L L^T
      return StepResult::failure(Status::singular, "M is not positive definite (Cholesky failed)");
    // With u = L^T q_ddot, min q_ddot^T M q_ddot s.t. J q_ddot = b is min |u|^2 s.t. (J L^-T) u = b,
    // and J M^-1 J^T = (J L^-T)(J L^-T)^T: its lambda ratio is the square of J L^-T's sigma ratio.
    g_ = s.J.transpose();
    for (int k = 0; k < s.m; ++k) llt_.matrixL().solveInPlace(g_.col(k));  // g = L^-1 J^T
    jl_ = g_.transpose();                                                  // J L^-T
    const double rcond = lq_.factorise(jl_);
    if (!(rcond >= options_.min_rcond))  // NaN counts as singular
      return StepResult::failure(Status::singular,
                                 "J M^-1 J^T is singular (sqrt(lambda_min/lambda_max) = " + format_number(rcond) + ")");
    // Hollerbach and Suh 1987, inertia-weighted pseudo-inverse: u = (J L^-T)^+ b, q_ddot = L^-T u,
    // which is M^-1 J^T (J M^-1 J^T)^-1 b.
    lq_.min_norm_solve(s.b, qdd);
    llt_.matrixU().solveInPlace(qdd);
    // -k (I - M^-1 J^T (J M^-1 J^T)^-1 J) q_dot, the projector of this method's own metric M.
    add_null_space_damping(llt_, lq_, s.qd, options_.damping, qdd, work_);
    tau.noalias() = s.M * qdd;  // eq. 8 with B = I
    tau += s.h;
    return {};
  }

 private:
  Options options_;
  Cholesky llt_;              // Cholesky factor of M
  MatrixXd g_;                // n x m, L^-1 J^T
  MatrixXd jl_;               // m x n, J L^-T
  TaskLQ lq_;                 // of J L^-T
  VectorXd work_;             // n, for the damping term
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(HsInertiaPinv, "hs-inertia-pinv",
                          "Inertia-weighted pseudo-inverse q_ddot = M^-1 J^T (J M^-1 J^T)^-1 b (Hollerbach-Suh)");

}  // namespace rrb
