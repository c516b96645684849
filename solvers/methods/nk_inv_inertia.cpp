// nk-inv-inertia: minimise tau^T M^-1 tau subject to J q_ddot = b (Nedungadi and Kazerounian,
// 1989: a local torque optimisation with global character, the kinetic-energy-like norm of the
// torque).

#include "solvers/kernels/linalg.hpp"
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

struct NkInvInertiaOptions {
  // J M^-1 J^T counts as singular when sqrt(lambda_min / lambda_max) of it is below this; the
  // same test and default as hs-inertia-pinv, whose task matrix this method shares.
  double min_rcond = 1e-3;
  double damping = 0.0;  // null-space damping k (1/s), projected in the inertia metric (docs/methods.md)

  static void declare(OptionBinder<NkInvInertiaOptions>& b) {
    b.real("min_rcond", &NkInvInertiaOptions::min_rcond,
           "J M^-1 J^T counts as singular when sqrt(lambda_min/lambda_max) of it is below this", Range::open(0.0, 1.0));
    declare_damping(b, &NkInvInertiaOptions::damping);
  }
};

class NkInvInertia final : public LocalMethod {
 public:
  using Options = NkInvInertiaOptions;
  static constexpr MethodFamily kFamily = MethodFamily::hollerbach_suh;
  explicit NkInvInertia(const Options& o) : options_(o) {}

  void reset(const Problem& p) override {
    const int n = p.robot.dof();
    llt_.resize(n);
    g_.resize(n, p.task_dim());
    jl_.resize(p.task_dim(), n);
    c_.resize(n);
    work_.resize(n);
    lq_.resize(n, p.task_dim());
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    if (!llt_.compute(s.M))  // M = L L^T
      return StepResult::failure(Status::singular, "M is not positive definite (Cholesky failed)");
    // With u = L^T q_ddot and c = L^-1 h: tau^T M^-1 tau = |L^-1 (M q_ddot + h)|^2 = |u + c|^2, and
    // J q_ddot = b is A u = b with A = J L^-T. The minimiser is u = A^+ (b + A c) - c.
    g_ = s.J.transpose();
    for (int k = 0; k < s.m; ++k) llt_.matrixL().solveInPlace(g_.col(k));  // L^-1 J^T
    jl_ = g_.transpose();                                                  // A = J L^-T
    const double rcond = lq_.factorise(jl_);
    if (!(rcond >= options_.min_rcond))
      return StepResult::failure(Status::singular,
                                 "J M^-1 J^T is singular (sqrt(lambda_min/lambda_max) = " + format_number(rcond) + ")");
    c_ = s.h;
    llt_.matrixL().solveInPlace(c_);
    TaskVector rhs = s.b;
    rhs.noalias() += jl_ * c_;
    lq_.min_norm_solve(rhs, qdd);
    qdd -= c_;
    llt_.matrixU().solveInPlace(qdd);  // q_ddot = L^-T u
    // -k (I - M^-1 J^T (J M^-1 J^T)^-1 J) q_dot: the objective's metric in q_ddot is M, so this is also
    // the minimiser of (tau + k M q_dot)^T M^-1 (tau + k M q_dot), the damping inside the optimisation.
    add_null_space_damping(llt_, lq_, s.qd, options_.damping, qdd, work_);
    tau.noalias() = s.M * qdd;
    tau += s.h;
    return {};
  }

 private:
  Options options_;
  Cholesky llt_;
  MatrixXd g_;
  MatrixXd jl_;
  VectorXd c_;
  VectorXd work_;  // n, for the damping term
  TaskLQ lq_;
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(NkInvInertia, "nk-inv-inertia",
                          "Minimum tau^T M^-1 tau under exact tracking (Nedungadi-Kazerounian)");

}  // namespace rrb
