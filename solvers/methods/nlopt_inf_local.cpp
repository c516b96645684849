// nlopt-inf-local: the local infinity-norm problem (docs/methods.md, "Infinity-norm formulations") at
// every RK4 stage, solved by NLopt through its adapter; the same LP as ipopt-inf-local (InfNormLp):
//   x = (q_ddot, t):  min t  s.t.  J q_ddot = b,
//                     M_i q_ddot - tau_max_i t <= -h_i,   -M_i q_ddot - |tau_min_i| t <= h_i,   t >= 0.
//
// The file exists to compare a second, derivative-based NLP library with Ipopt and the dense simplex
// on the same LP. The algorithm is LD_SLSQP: of NLopt's algorithms that accept equality constraints
// it is the one that uses the exact (constant) derivatives and keeps J q_ddot = b to rounding at
// every iterate, since its QP subproblem's linearised constraints are the LP's own. LN_COBYLA is
// offered for comparison only. Termination is NLopt's (xtol_rel, ftol_rel), without polishing, and
// the tolerances are tight on purpose. Why the other algorithms do not fit, and the measurements
// behind the defaults: docs/performance-inf-local.md.
#include <cmath>
#include <limits>

#include "solvers/backends/nlopt_adapter.hpp"
#include "solvers/kernels/inf_norm_lp.hpp"
#include "solvers/kernels/linalg.hpp"
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

enum class NloptAlgorithm { slsqp, cobyla };
const ChoiceTable<NloptAlgorithm> kNloptAlgorithms{{"LD_SLSQP", NloptAlgorithm::slsqp},
                                                   {"LN_COBYLA", NloptAlgorithm::cobyla}};

struct NloptInfLocalOptions {
  NloptAlgorithm algorithm = NloptAlgorithm::slsqp;  // NLopt algorithm (one that takes equality constraints)
  double xtol_rel = 1e-12;                           // NLopt xtol_rel (tight on purpose: docs/performance-inf-local.md)
  double ftol_rel = 1e-14;                           // NLopt ftol_rel
  int maxeval = 500;                                 // NLopt maxeval per stage (objective evaluations)
  bool warm_start = true;   // start from the previous stage's solution when it is the better start
  double min_rcond = 1e-3;  // J counts as singular below this sigma_min / sigma_max
  // Null-space damping k (1/s), added to the LP's optimum and projected in the inertia metric
  // (docs/methods.md): the sum tracks exactly but its peak |tau'| is above the LP's.
  double damping = 0.0;

  static void declare(OptionBinder<NloptInfLocalOptions>& b) {
    b.choice("algorithm", &NloptInfLocalOptions::algorithm,
             "NLopt algorithm that takes equality constraints; LN_COBYLA is for comparison and leaves the "
             "task within a fraction of a second (a not_converged status), see docs/performance-inf-local.md",
             kNloptAlgorithms);
    b.real("xtol_rel", &NloptInfLocalOptions::xtol_rel, "NLopt relative tolerance on x (xtol_rel)",
           Range::open(0.0, 1.0));
    b.real("ftol_rel", &NloptInfLocalOptions::ftol_rel, "NLopt relative tolerance on t (ftol_rel)",
           Range::open(0.0, 1.0));
    b.integer("maxeval", &NloptInfLocalOptions::maxeval, "NLopt evaluation cap per stage (maxeval)", 1, 1000000);
    b.boolean("warm_start", &NloptInfLocalOptions::warm_start,
              "start from the previous stage's solution, projected onto J q_ddot = b, when its peak is lower "
              "than the minimum-norm solution's");
    b.real("min_rcond", &NloptInfLocalOptions::min_rcond,
           "J counts as singular when sigma_min/sigma_max of J is below this", Range::open(0.0, 1.0));
    declare_damping(b, &NloptInfLocalOptions::damping);
  }
};

class NloptInfLocal final : public LocalMethod {
 public:
  using Options = NloptInfLocalOptions;
  static constexpr MethodFamily kFamily = MethodFamily::optimisation;
  explicit NloptInfLocal(const Options& o) : options_(o), solver_(settings(o)) {}

  void reset(const Problem& p) override {
    const int n = p.robot.dof();
    lp_ = InfNormLp(p.robot, p.task_dim());
    lq_.resize(n, p.task_dim());
    damping_.resize(n, p.task_dim());
    qdd_.resize(n);
    have_previous_ = false;
    previous_.resize(n + 1);
    solves_ = evaluations_ = warm_starts_ = 0;

    // The problem's callbacks read lp_'s current stage (C, hi; rows 0..m-1 the task, the rest the
    // torque bounds), each row scaled per stage so that one fixed tolerance is relative: the task
    // rows by 1 / (1 + |b|) (the suite's exact tracking is 1e-9 of that), the torque rows by
    // 1 / (limit (1 + t0)), t0 the start's peak (an upper bound on the optimum). A fixed absolute
    // tolerance would be below rounding once a run's accelerations grow large.
    nlp_ = {};
    nlp_.n = n + 1;
    nlp_.x_lo = VectorXd::Constant(n + 1, -std::numeric_limits<double>::infinity());
    nlp_.x_hi = VectorXd::Constant(n + 1, std::numeric_limits<double>::infinity());
    nlp_.x_lo[n] = 0.0;  // t >= 0
    nlp_.x0 = VectorXd::Zero(n + 1);
    nlp_.f = [n](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> grad) {
      if (grad.size() > 0) {
        grad.setZero();
        grad[n] = 1.0;
      }
      return x[n];
    };
    const int m = p.task_dim();
    nlp_.equality.tol = VectorXd::Constant(m, kTol);
    nlp_.equality.c = [this, m](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> c,
                                Eigen::Ref<RowMajorMatrixXd> jac) {
      c.noalias() = lp_.C().topRows(m) * x;
      c -= lp_.hi().head(m);
      c *= task_scale_;
      if (jac.size() > 0) jac = task_scale_ * lp_.C().topRows(m);
    };
    limit_.resize(2 * n);
    limit_ << p.robot.tau_max(), p.robot.tau_min().cwiseAbs();
    torque_scale_.resize(2 * n);
    nlp_.inequality.tol = VectorXd::Constant(2 * n, kTol);
    nlp_.inequality.c = [this, n](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd> c,
                                  Eigen::Ref<RowMajorMatrixXd> jac) {
      c.noalias() = lp_.C().bottomRows(2 * n) * x;
      c -= lp_.hi().tail(2 * n);
      c.array() *= torque_scale_.array();
      if (jac.size() > 0) jac.noalias() = torque_scale_.asDiagonal() * lp_.C().bottomRows(2 * n);
    };
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    const double rcond = lq_.factorise(s.J);
    if (!(rcond >= options_.min_rcond))
      return StepResult::failure(Status::singular,
                                 "J is singular (sigma_min/sigma_max = " + format_number(rcond) + ")");
    lp_.set_stage(s);
    const auto n = qdd_.size();
    // A feasible start: the minimum-norm acceleration and its peak |tau'| ...
    lq_.min_norm_solve(s.b, qdd_);
    nlp_.x0.head(n) = qdd_;
    nlp_.x0[n] = lp_.peak_of(s, qdd_);
    // ... or the previous stage's solution moved onto this stage's task (its nearest point on
    // J q_ddot = b) when that starts lower: a sensible start is feasible and no worse than the cold one.
    if (options_.warm_start && have_previous_) {
      TaskVector r = s.b;
      r.noalias() -= s.J * previous_.head(n);
      lq_.min_norm_solve(r, qdd_);
      qdd_ += previous_.head(n);
      const double t_warm = lp_.peak_of(s, qdd_);
      if (t_warm <= nlp_.x0[n]) {
        nlp_.x0.head(n) = qdd_;
        nlp_.x0[n] = t_warm;
        ++warm_starts_;
      }
    }
    have_previous_ = false;
    task_scale_ = 1.0 / (1.0 + s.b.norm());
    torque_scale_ = (limit_ * (1.0 + nlp_.x0[n])).cwiseInverse();
    const NloptOutcome out = solver_.solve(nlp_);
    ++solves_;
    evaluations_ += out.evaluations;
    if (out.status != Status::ok) return StepResult::failure(out.status, out.message);
    if (!(out.equality_violation <= kTol))
      return StepResult::failure(Status::not_converged, out.message + ", but off the task (|J q_ddot - b| = " +
                                                            format_number((s.J * out.x.head(n) - s.b).norm()) + ")");
    qdd = out.x.head(n);
    if (StepResult r = damping_.add(s, options_.damping, qdd); !r.ok()) return r;  // - k (I - J_M^+ J) q_dot
    tau.noalias() = s.M * qdd;
    tau += s.h;
    previous_ = out.x;  // the LP's own optimum (undamped): the next stage's warm start
    have_previous_ = true;
    return {};
  }

  nlohmann::json counters() const override {
    return {{"solves", solves_}, {"nlopt_evaluations", evaluations_}, {"warm_starts", warm_starts_}};
  }

 private:
  static NloptSettings settings(const Options& o) {
    NloptSettings st;
    st.algorithm = choice_name(kNloptAlgorithms, o.algorithm);
    st.xtol_rel = o.xtol_rel;
    st.ftol_rel = o.ftol_rel;
    st.maxeval = o.maxeval;
    return st;
  }

  static constexpr double kTol = 1e-10;  // NLopt's tolerance on every (scaled) constraint row

  Options options_;
  NloptSolver solver_;
  InfNormLp lp_;
  NloptProblem nlp_;
  TaskLQ lq_;
  InertiaNullSpaceDamping damping_;
  VectorXd qdd_, previous_;
  double task_scale_ = 1.0;
  VectorXd limit_, torque_scale_;  // limit_: tau_max then |tau_min| (2n)
  bool have_previous_ = false;
  long solves_ = 0, evaluations_ = 0, warm_starts_ = 0;
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(
    NloptInfLocal, "nlopt-inf-local",
    "Local infinity-norm torque minimisation (an LP in q_ddot and t) by NLopt (SLSQP) at each stage");

}  // namespace rrb
