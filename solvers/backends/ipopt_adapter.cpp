#include "solvers/backends/ipopt_adapter.hpp"

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

namespace rrb {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt's TNLP over an NlpProblem; keeps the last primal-dual point for warm starts.
class Tnlp final : public Ipopt::TNLP {
 public:
  using Clock = std::chrono::steady_clock;
  const NlpProblem* p = nullptr;
  bool warm = false;
  // Per solve: when to give up, and why Ipopt was asked to stop.
  const std::atomic<bool>* stop = nullptr;
  std::optional<Clock::time_point> deadline;
  bool stopped = false, timed_out = false;
  // Last solution (also the warm start).
  Eigen::VectorXd x, z_l, z_u, lambda;
  double objective = 0.0, violation = 0.0;
  bool have_solution = false;

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p->n;
    m = p->m;
    nnz_jac = static_cast<Index>(p->jacobian_structure.size());
    nnz_h = static_cast<Index>(p->hessian_structure.size());
    style = TNLP::C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    Eigen::Map<Eigen::VectorXd>(x_l, n) = p->x_lo;
    Eigen::Map<Eigen::VectorXd>(x_u, n) = p->x_hi;
    Eigen::Map<Eigen::VectorXd>(g_l, m) = p->g_lo;
    Eigen::Map<Eigen::VectorXd>(g_u, m) = p->g_hi;
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x0, bool init_z, Number* zl, Number* zu, Index m,
                          bool init_lambda, Number* lam) override {
    const bool reuse = warm && have_solution && x.size() == n && lambda.size() == m;
    if (init_x) Eigen::Map<Eigen::VectorXd>(x0, n) = reuse ? x : p->x0;
    if (init_z) {
      if (!reuse) return false;  // Ipopt asks for multipliers only with warm_start_init_point
      Eigen::Map<Eigen::VectorXd>(zl, n) = z_l;
      Eigen::Map<Eigen::VectorXd>(zu, n) = z_u;
    }
    if (init_lambda) {
      if (!reuse) return false;
      Eigen::Map<Eigen::VectorXd>(lam, m) = lambda;
    }
    return true;
  }
  bool eval_f(Index n, const Number* xx, bool, Number& f) override {
    f = p->f(Eigen::Map<const Eigen::VectorXd>(xx, n));
    return std::isfinite(f);
  }
  bool eval_grad_f(Index n, const Number* xx, bool, Number* grad) override {
    p->grad_f(Eigen::Map<const Eigen::VectorXd>(xx, n), Eigen::Map<Eigen::VectorXd>(grad, n));
    return true;
  }
  bool eval_g(Index n, const Number* xx, bool, Index m, Number* g) override {
    if (m == 0) return true;
    p->g(Eigen::Map<const Eigen::VectorXd>(xx, n), Eigen::Map<Eigen::VectorXd>(g, m));
    return true;
  }
  bool eval_jac_g(Index n, const Number* xx, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        rows[k] = p->jacobian_structure[static_cast<std::size_t>(k)].first;
        cols[k] = p->jacobian_structure[static_cast<std::size_t>(k)].second;
      }
      return true;
    }
    p->jacobian(Eigen::Map<const Eigen::VectorXd>(xx, n), Eigen::Map<Eigen::VectorXd>(values, nele));
    return true;
  }
  bool eval_h(Index n, const Number* xx, bool, Number obj_factor, Index m, const Number* lam, bool, Index nele,
              Index* rows, Index* cols, Number* values) override {
    if (p->hessian_structure.empty()) return p->linear;  // a linear programme's Hessian is zero
    if (values == nullptr) {
      for (Index k = 0; k < nele; ++k) {
        rows[k] = p->hessian_structure[static_cast<std::size_t>(k)].first;
        cols[k] = p->hessian_structure[static_cast<std::size_t>(k)].second;
      }
      return true;
    }
    const Eigen::VectorXd l = Eigen::Map<const Eigen::VectorXd>(lam, m);
    p->hessian(Eigen::Map<const Eigen::VectorXd>(xx, n), obj_factor, l, Eigen::Map<Eigen::VectorXd>(values, nele));
    return true;
  }
  // Once per iteration: false makes Ipopt end the solve with User_Requested_Stop.
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number, Number,
                             Number, Index, const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    if (stop && stop->load(std::memory_order_relaxed)) stopped = true;
    if (deadline && Clock::now() > *deadline) timed_out = true;
    return !(stopped || timed_out);
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* xx, const Number* zl, const Number* zu, Index m,
                         const Number* g, const Number* lam, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x = Eigen::Map<const Eigen::VectorXd>(xx, n);
    z_l = Eigen::Map<const Eigen::VectorXd>(zl, n);
    z_u = Eigen::Map<const Eigen::VectorXd>(zu, n);
    lambda = Eigen::Map<const Eigen::VectorXd>(lam, m);
    objective = obj;
    violation = 0.0;
    for (Index i = 0; i < m; ++i) violation = std::max({violation, p->g_lo[i] - g[i], g[i] - p->g_hi[i]});
    have_solution = true;
  }
};

std::pair<Status, std::string> map_status(Ipopt::ApplicationReturnStatus s) {
  using A = Ipopt::ApplicationReturnStatus;
  switch (s) {
    case A::Solve_Succeeded:
      return {Status::ok, "Solve_Succeeded"};
    case A::Solved_To_Acceptable_Level:
      return {Status::ok, "Solved_To_Acceptable_Level"};
    case A::Infeasible_Problem_Detected:
      return {Status::infeasible, "Infeasible_Problem_Detected"};
    case A::Maximum_Iterations_Exceeded:
      return {Status::not_converged, "Maximum_Iterations_Exceeded"};
    case A::Maximum_CpuTime_Exceeded:
      return {Status::time_limit, "Maximum_CpuTime_Exceeded"};
    case A::Search_Direction_Becomes_Too_Small:
      return {Status::not_converged, "Search_Direction_Becomes_Too_Small"};
    case A::Diverging_Iterates:
      return {Status::solver_error, "Diverging_Iterates"};
    case A::Restoration_Failed:
      return {Status::solver_error, "Restoration_Failed"};
    case A::Error_In_Step_Computation:
      return {Status::solver_error, "Error_In_Step_Computation"};
    case A::Invalid_Number_Detected:
      return {Status::solver_error, "Invalid_Number_Detected"};
    case A::Not_Enough_Degrees_Of_Freedom:
      return {Status::infeasible, "Not_Enough_Degrees_Of_Freedom"};
    case A::Invalid_Problem_Definition:
      return {Status::solver_error, "Invalid_Problem_Definition"};
    case A::Invalid_Option:
      return {Status::solver_error, "Invalid_Option"};
    case A::Insufficient_Memory:
      return {Status::solver_error, "Insufficient_Memory"};
    default:
      return {Status::solver_error, "Ipopt status " + std::to_string(static_cast<int>(s))};
  }
}

}  // namespace

struct IpoptSolver::Impl {
  IpoptSettings settings;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
  Ipopt::SmartPtr<Tnlp> tnlp;
  bool initialised = false;
  std::string init_error;
};

IpoptSolver::IpoptSolver(const IpoptSettings& settings) : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
  impl_->app = IpoptApplicationFactory();
  impl_->tnlp = new Tnlp();
  auto opts = impl_->app->Options();
  opts->SetStringValue("sb", "yes");  // no banner
  opts->SetIntegerValue("print_level", settings.print_level);
  opts->SetNumericValue("tol", settings.tol);
  opts->SetNumericValue("constr_viol_tol", settings.constr_viol_tol);
  opts->SetIntegerValue("max_iter", settings.max_iter);
  opts->SetNumericValue("max_cpu_time", settings.max_cpu_time);
  opts->SetStringValue("linear_solver", settings.linear_solver);
  opts->SetNumericValue("bound_relax_factor", settings.bound_relax_factor);
  if (!settings.mu_strategy.empty()) opts->SetStringValue("mu_strategy", settings.mu_strategy);
  if (settings.warm_start) {
    opts->SetNumericValue("warm_start_bound_push", 1e-9);
    opts->SetNumericValue("warm_start_bound_frac", 1e-9);
    opts->SetNumericValue("warm_start_slack_bound_push", 1e-9);
    opts->SetNumericValue("warm_start_slack_bound_frac", 1e-9);
    opts->SetNumericValue("warm_start_mult_bound_push", 1e-9);
    opts->SetNumericValue("mu_init", 1e-6);
  }
  const Ipopt::ApplicationReturnStatus s = impl_->app->Initialize();
  impl_->initialised = s == Ipopt::Solve_Succeeded;
  if (!impl_->initialised) impl_->init_error = "Ipopt could not be initialised (" + map_status(s).second + ")";
}

IpoptSolver::~IpoptSolver() = default;

IpoptOutcome IpoptSolver::solve(const NlpProblem& problem) {
  IpoptOutcome out;
  if (!impl_->initialised) {
    out.message = impl_->init_error;
    return out;
  }
  Tnlp& t = *impl_->tnlp;
  t.p = &problem;
  t.stop = impl_->settings.stop;
  t.deadline.reset();
  if (impl_->settings.max_wall_time > 0.0)
    t.deadline = Tnlp::Clock::now() + std::chrono::duration_cast<Tnlp::Clock::duration>(
                                          std::chrono::duration<double>(impl_->settings.max_wall_time));
  t.stopped = t.timed_out = false;
  const bool reuse =
      impl_->settings.warm_start && t.have_solution && t.x.size() == problem.n && t.lambda.size() == problem.m;
  t.warm = reuse;
  auto opts = impl_->app->Options();
  opts->SetStringValue("warm_start_init_point", reuse ? "yes" : "no");
  const bool quasi_newton = problem.hessian_structure.empty() && !problem.linear;
  opts->SetStringValue("hessian_approximation", quasi_newton ? "limited-memory" : "exact");
  const char* constant = problem.linear ? "yes" : "no";
  opts->SetStringValue("jac_c_constant", constant);
  opts->SetStringValue("jac_d_constant", constant);
  opts->SetStringValue("hessian_constant", constant);
  Ipopt::ApplicationReturnStatus s;
  try {
    s = impl_->app->OptimizeTNLP(impl_->tnlp);
  } catch (const std::exception& e) {
    out.message = std::string("Ipopt threw: ") + e.what();
    return out;
  } catch (...) {
    out.message = "Ipopt threw an exception";
    return out;
  }
  const auto [status, words] = map_status(s);
  out.status = status;
  out.message = words;
  out.acceptable = s == Ipopt::Solved_To_Acceptable_Level;
  if (s == Ipopt::User_Requested_Stop && t.stopped) {
    out.status = Status::solver_error;
    out.message = "interrupted (User_Requested_Stop)";
    out.interrupted = true;
  } else if (s == Ipopt::User_Requested_Stop && t.timed_out) {
    out.status = Status::time_limit;
    out.message = "the wall-clock limit of " + format_number(impl_->settings.max_wall_time) +
                  " s was reached (User_Requested_Stop)";
  }
  if (auto stats = impl_->app->Statistics(); Ipopt::IsValid(stats)) out.iterations = stats->IterationCount();
  if (t.have_solution) {
    out.x = t.x;
    out.objective = t.objective;
    out.constraint_violation = t.violation;
  }
  if (out.status == Status::ok && !(out.x.size() == problem.n && out.x.allFinite())) {
    out.status = Status::solver_error;
    out.message += " but the solution is not finite";
  }
  return out;
}

}  // namespace rrb
