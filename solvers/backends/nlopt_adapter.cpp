#include "solvers/backends/nlopt_adapter.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <new>
#include <nlopt.hpp>
#include <stdexcept>
#include <vector>

namespace rrb {
namespace {

// NLopt's name of a result, "XTOL_REACHED" (nlopt_result_to_string), or its number.
std::string result_name(nlopt::result r) {
  const char* s = nlopt_result_to_string(static_cast<nlopt_result>(r));
  return s ? std::string(s) : "result " + std::to_string(static_cast<int>(r));
}

std::vector<double> to_std(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

}  // namespace

struct NloptSolver::Impl {
  NloptSettings settings;
  std::unique_ptr<nlopt::opt> opt;  // on the heap and never copied: NLopt's C++ callbacks hold its address

  // The shape opt was built for.
  int n = -1;
  Eigen::VectorXd eq_tol, in_tol;
  bool bounded = false;

  // Per solve.
  const NloptProblem* problem = nullptr;
  int evaluations = 0;
  std::string callback_error;  // what a callback threw or returned that stopped NLopt
  bool interrupted = false;    // settings.stop read true
  std::vector<double> x, lb, ub;
  Eigen::VectorXd c_eq, c_in;

  bool built_for(const NloptProblem& p) const {
    const auto same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return a.size() == b.size() && a == b; };
    return opt && n == p.n && same(eq_tol, p.equality.tol) && same(in_tol, p.inequality.tol) &&
           bounded == (p.x_lo.size() > 0 || p.x_hi.size() > 0);
  }

  void build(const NloptProblem& p) {
    opt.reset();
    n = -1;
    const auto un = static_cast<unsigned>(p.n);
    auto o = std::make_unique<nlopt::opt>(settings.algorithm.c_str(), un);  // invalid_argument for a bad name
    if (!settings.local_algorithm.empty()) {
      nlopt::opt local(settings.local_algorithm.c_str(), un);
      local.set_xtol_rel(settings.xtol_rel);
      local.set_ftol_rel(settings.ftol_rel);
      local.set_xtol_abs(settings.xtol_abs);
      local.set_ftol_abs(settings.ftol_abs);
      o->set_local_optimizer(local);  // NLopt copies it
    }
    o->set_min_objective(&Impl::objective, this);
    // An algorithm without constraint support refuses these (invalid_argument).
    if (p.equality.rows() > 0) o->add_equality_mconstraint(&Impl::equality, this, to_std(p.equality.tol));
    if (p.inequality.rows() > 0) o->add_inequality_mconstraint(&Impl::inequality, this, to_std(p.inequality.tol));
    o->set_xtol_rel(settings.xtol_rel);
    o->set_xtol_abs(settings.xtol_abs);
    o->set_ftol_rel(settings.ftol_rel);
    o->set_ftol_abs(settings.ftol_abs);
    o->set_stopval(settings.stopval);
    o->set_maxeval(settings.maxeval);
    o->set_maxtime(settings.maxtime);
    if (settings.population > 0) o->set_population(settings.population);
    opt = std::move(o);
    n = p.n;
    eq_tol = p.equality.tol;
    in_tol = p.inequality.tol;
    bounded = p.x_lo.size() > 0 || p.x_hi.size() > 0;
    x.resize(un);
    lb.assign(un, -HUGE_VAL);
    ub.assign(un, HUGE_VAL);
    c_eq.resize(p.equality.rows());
    c_in.resize(p.inequality.rows());
  }

  // NLopt callbacks. An exception leaves through NLopt's C++ wrapper, which stops the run and makes
  // optimize() throw the matching NLopt exception; the words stay in callback_error.
  // An interrupt: NLopt stops at once (nlopt_force_stop, through the wrapper's exception).
  void poll_stop() {
    if (settings.stop && settings.stop->load(std::memory_order_relaxed)) {
      interrupted = true;
      callback_error = "interrupted";
      throw nlopt::forced_stop();
    }
  }
  static double objective(unsigned nx, const double* xx, double* grad, void* data) {
    Impl& im = *static_cast<Impl*>(data);
    im.poll_stop();
    ++im.evaluations;
    const Eigen::Map<const Eigen::VectorXd> xm(xx, static_cast<Eigen::Index>(nx));
    Eigen::Map<Eigen::VectorXd> g(grad, grad ? static_cast<Eigen::Index>(nx) : 0);
    double f = 0.0;
    try {
      f = im.problem->f(xm, g);
    } catch (const std::exception& e) {
      im.callback_error = std::string("the objective threw: ") + e.what();
      throw;
    } catch (...) {
      im.callback_error = "the objective threw";
      throw;
    }
    if (std::isnan(f)) {
      im.callback_error = "the objective is NaN";
      throw nlopt::forced_stop();
    }
    return f;
  }
  static void rows(const NloptConstraints& k, const char* what, Impl& im, unsigned m, double* result, unsigned nx,
                   const double* xx, double* grad) {
    const Eigen::Map<const Eigen::VectorXd> xm(xx, static_cast<Eigen::Index>(nx));
    Eigen::Map<Eigen::VectorXd> c(result, static_cast<Eigen::Index>(m));
    Eigen::Map<RowMajorMatrixXd> jac(grad, grad ? static_cast<Eigen::Index>(m) : 0,
                                     grad ? static_cast<Eigen::Index>(nx) : 0);
    try {
      k.c(xm, c, jac);
    } catch (const std::exception& e) {
      im.callback_error = std::string("the ") + what + " constraints threw: " + e.what();
      throw;
    } catch (...) {
      im.callback_error = std::string("the ") + what + " constraints threw";
      throw;
    }
    if (c.hasNaN()) {
      im.callback_error = std::string("the ") + what + " constraints gave NaN";
      throw nlopt::forced_stop();
    }
  }
  static void equality(unsigned m, double* result, unsigned nx, const double* xx, double* grad, void* data) {
    Impl& im = *static_cast<Impl*>(data);
    im.poll_stop();
    rows(im.problem->equality, "equality", im, m, result, nx, xx, grad);
  }
  static void inequality(unsigned m, double* result, unsigned nx, const double* xx, double* grad, void* data) {
    Impl& im = *static_cast<Impl*>(data);
    im.poll_stop();
    rows(im.problem->inequality, "inequality", im, m, result, nx, xx, grad);
  }
};

NloptSolver::NloptSolver(const NloptSettings& settings) : impl_(std::make_unique<Impl>()) {
  impl_->settings = settings;
}

NloptSolver::~NloptSolver() = default;

NloptOutcome NloptSolver::solve(const NloptProblem& p) {
  Impl& im = *impl_;
  NloptOutcome out;
  const std::string head = "NLopt " + im.settings.algorithm + ": ";

  // A malformed problem is the caller's error, said plainly rather than through NLopt.
  std::string bad;
  if (p.n <= 0)
    bad = "n must be positive";
  else if (p.x0.size() != p.n)
    bad = "x0 has " + std::to_string(p.x0.size()) + " values for n = " + std::to_string(p.n);
  else if (!p.f)
    bad = "no objective";
  else if ((p.x_lo.size() > 0 || p.x_hi.size() > 0) && (p.x_lo.size() != p.n || p.x_hi.size() != p.n))
    bad = "bounds must both have n values (or both be empty)";
  else if (p.equality.rows() > 0 && !p.equality.c)
    bad = "equality tolerances without a function";
  else if (p.inequality.rows() > 0 && !p.inequality.c)
    bad = "inequality tolerances without a function";
  if (!bad.empty()) {
    out.result = "INVALID_ARGS";
    out.message = head + "INVALID_ARGS (" + bad + ")";
    return out;
  }

  im.problem = &p;
  im.evaluations = 0;
  im.callback_error.clear();
  im.interrupted = false;
  double f = HUGE_VAL;
  bool building = false, ran = false;
  std::string detail;
  try {
    if (!im.built_for(p)) {
      building = true;
      im.build(p);
      building = false;
    }
    if (im.bounded) {
      std::copy(p.x_lo.data(), p.x_lo.data() + p.n, im.lb.begin());
      std::copy(p.x_hi.data(), p.x_hi.data() + p.n, im.ub.begin());
      im.opt->set_lower_bounds(im.lb);
      im.opt->set_upper_bounds(im.ub);
    }
    std::copy(p.x0.data(), p.x0.data() + p.n, im.x.begin());
    if (im.settings.seed >= 0) nlopt::srand(static_cast<unsigned long>(im.settings.seed));
    im.opt->set_force_stop(0);
    ran = true;
    const nlopt::result r = im.opt->optimize(im.x, f);
    out.result = result_name(r);
    switch (r) {
      case nlopt::SUCCESS:
      case nlopt::STOPVAL_REACHED:
      case nlopt::FTOL_REACHED:
      case nlopt::XTOL_REACHED:
        out.status = Status::ok;
        break;
      case nlopt::MAXEVAL_REACHED:
        out.status = im.settings.budget_is_success ? Status::ok : Status::not_converged;
        break;
      case nlopt::MAXTIME_REACHED:
        out.status = im.settings.budget_is_success ? Status::ok : Status::time_limit;
        break;
      default:
        out.status = Status::solver_error;
        break;
    }
  } catch (const nlopt::roundoff_limited&) {
    // NLopt: "the result is often still useful"; the point is in out.x for the caller to judge.
    out.status = Status::not_converged;
    out.result = "ROUNDOFF_LIMITED";
  } catch (const nlopt::forced_stop&) {
    out.status = Status::solver_error;
    out.result = "FORCED_STOP";
  } catch (const std::bad_alloc&) {
    out.status = Status::solver_error;
    out.result = "OUT_OF_MEMORY";
  } catch (const std::invalid_argument& e) {
    out.status = Status::solver_error;
    out.result = "INVALID_ARGS";
    detail = e.what();
  } catch (const std::runtime_error& e) {
    out.status = Status::solver_error;
    out.result = "FAILURE";
    detail = e.what();
  } catch (const std::exception& e) {
    out.status = Status::solver_error;
    out.result = "FAILURE";
    detail = e.what();
  } catch (...) {
    out.status = Status::solver_error;
    out.result = "FAILURE";
    detail = "an unknown exception";
  }
  if (building) im.opt.reset();  // half built: the next solve builds again
  if (!im.callback_error.empty()) detail = im.callback_error;
  out.evaluations = im.evaluations;
  out.interrupted = im.interrupted;

  if (ran) {
    out.x = Eigen::Map<const Eigen::VectorXd>(im.x.data(), p.n);
    out.objective = f;
    if (out.x.allFinite()) {
      // Violations at the final point, for the caller's acceptance test.
      try {
        Eigen::Map<RowMajorMatrixXd> none(nullptr, 0, 0);
        if (p.equality.rows() > 0) {
          p.equality.c(out.x, im.c_eq, none);
          out.equality_violation = im.c_eq.cwiseAbs().maxCoeff();
        }
        if (p.inequality.rows() > 0) {
          p.inequality.c(out.x, im.c_in, none);
          out.inequality_violation = std::max(0.0, im.c_in.maxCoeff());
        }
      } catch (const std::exception& e) {
        out.status = Status::solver_error;
        detail = std::string("the constraints threw at the final point: ") + e.what();
      } catch (...) {
        out.status = Status::solver_error;
        detail = "the constraints threw at the final point";
      }
    }
  }
  out.message = head + out.result;
  if (!detail.empty()) out.message += " (" + detail + ")";
  out.message += " after " + std::to_string(out.evaluations) + " evaluations";
  if (out.status == Status::ok && !(ran && out.x.allFinite() && std::isfinite(out.objective) &&
                                    std::isfinite(out.equality_violation) && std::isfinite(out.inequality_violation))) {
    out.status = Status::solver_error;
    out.message += ", but the solution is not finite";
  }
  im.problem = nullptr;
  return out;
}

}  // namespace rrb
