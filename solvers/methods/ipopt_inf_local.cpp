// ipopt-inf-local: the local infinity-norm problem (docs/methods.md, "Infinity-norm formulations") at
// every RK4 stage, solved by Ipopt through its adapter:
//   min_{q_ddot, t} t   s.t.  J q_ddot = b,  -t <= tau'_i <= t,  tau = M q_ddot + h.
// With tau' split by sign (tau / tau_max above zero, tau / |tau_min| below) the bounds are linear:
//   M_i q_ddot + h_i <= t tau_max_i  and  -(M_i q_ddot + h_i) <= t |tau_min_i|,
// so this is a linear programme in n + 1 unknowns; derivatives are exact and constant.
#include "solvers/backends/ipopt_adapter.hpp"
#include "solvers/backends/ipopt_options.hpp"
#include "solvers/kernels/inf_norm_lp.hpp"
#include "solvers/kernels/linalg.hpp"
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

// tol, max_iter (per stage) and linear_solver: IpoptOptions.
struct IpoptInfLocalOptions : IpoptOptions {
  IpoptInfLocalOptions() : IpoptOptions{1e-10, 200} {}
  bool warm_start = true;   // start each stage from the previous stage's primal-dual point
  double min_rcond = 1e-3;  // J counts as singular below this sigma_min / sigma_max
  // Null-space damping k (1/s), added to the LP's optimum and projected in the inertia metric
  // (docs/methods.md): the sum tracks exactly but its peak |tau'| is above the LP's.
  double damping = 0.0;

  static void declare(OptionBinder<IpoptInfLocalOptions>& b) {
    declare_ipopt_options(b, "Ipopt iteration cap per stage", 100000);
    b.boolean("warm_start", &IpoptInfLocalOptions::warm_start,
              "warm-start each stage from the previous stage's primal-dual point");
    b.real("min_rcond", &IpoptInfLocalOptions::min_rcond,
           "J counts as singular when sigma_min/sigma_max of J is below this", Range::open(0.0, 1.0));
    declare_damping(b, &IpoptInfLocalOptions::damping);
  }
};

class IpoptInfLocal final : public LocalMethod {
 public:
  using Options = IpoptInfLocalOptions;
  static constexpr MethodFamily kFamily = MethodFamily::optimisation;
  explicit IpoptInfLocal(const Options& o) : options_(o), solver_(settings(o)) {}

  void reset(const Problem& p) override {
    lp_ = InfNormLp(p.robot, p.task_dim());
    lq_.resize(p.robot.dof(), p.task_dim());
    damping_.resize(p.robot.dof(), p.task_dim());
    x0_.resize(p.robot.dof() + 1);
    qdd_.resize(p.robot.dof());
    iterations_ = 0;
    solves_ = 0;
    nlp_ = lp_.as_nlp();
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    const double rcond = lq_.factorise(s.J);
    if (!(rcond >= options_.min_rcond))
      return StepResult::failure(Status::singular,
                                 "J is singular (sigma_min/sigma_max = " + format_number(rcond) + ")");
    // A feasible start: the minimum-norm acceleration and its peak |tau'|.
    lq_.min_norm_solve(s.b, qdd_);
    x0_.head(qdd_.size()) = qdd_;
    x0_[qdd_.size()] = lp_.peak_of(s, qdd_);
    lp_.set_stage(s, nlp_);
    nlp_.x0 = x0_;
    const IpoptOutcome out = solver_.solve(nlp_);
    ++solves_;
    iterations_ += out.iterations;
    if (out.status != Status::ok) return StepResult::failure(out.status, "Ipopt: " + out.message);
    qdd = out.x.head(qdd.size());
    if (StepResult r = damping_.add(s, options_.damping, qdd); !r.ok()) return r;  // - k (I - J_M^+ J) q_dot
    tau.noalias() = s.M * qdd;
    tau += s.h;
    return {};
  }

  nlohmann::json counters() const override { return {{"solves", solves_}, {"ipopt_iterations", iterations_}}; }

 private:
  static IpoptSettings settings(const Options& o) {
    IpoptSettings st = ipopt_settings(o);
    st.warm_start = o.warm_start;
    // Ipopt loosens every bound by 1e-8 (relative) by default, which lets t sit up to ~1.5e-8 off
    // the LP's optimum whatever the tolerance; the LP's bounds are exact, so keep them so.
    st.bound_relax_factor = 0.0;
    return st;
  }

  Options options_;
  IpoptSolver solver_;
  InfNormLp lp_;
  NlpProblem nlp_;
  TaskLQ lq_;
  InertiaNullSpaceDamping damping_;
  VectorXd x0_, qdd_;
  long iterations_ = 0, solves_ = 0;
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(IpoptInfLocal, "ipopt-inf-local",
                          "Local infinity-norm torque minimisation (an LP in q_ddot and t) by Ipopt at each stage");

}  // namespace rrb
