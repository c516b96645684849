// The one adapter to NLopt: a problem described with Eigen in, a status out. It only delegates
// (one nlopt::opt, configured once and reused while the problem keeps its shape); NLopt's headers
// stay in nlopt_adapter.cpp, so no public header of the suite includes them.
//
//   minimise f(x)  subject to  x_lo <= x <= x_hi,  c_eq(x) = 0,  c_in(x) <= 0
//
// in NLopt's conventions: equality rows are zero and inequality rows at most zero, each row within
// its own tolerance. Any NLopt algorithm by name: gradient-based ones ("LD_SLSQP") ask the callbacks
// for derivatives, derivative-free ones ("LN_COBYLA", "GN_DIRECT_L", "GN_CRS2_LM") never do, and a
// callback then gets an empty (size 0) gradient or Jacobian to leave alone. A bound-constrained
// global search needs only n, the bounds, x0 and f.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "solvers/status.hpp"

namespace rrb {

// NLopt's layout of a constraint Jacobian: row i holds dc_i/dx.
using RowMajorMatrixXd = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A block of constraint rows: c(x) (m values) and, when `jacobian` is not empty, dc/dx (m x n).
struct NloptConstraints {
  Eigen::VectorXd tol;  // one tolerance per row, >= 0; its size is the number of rows (0: none)
  std::function<void(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> c,
                     Eigen::Ref<RowMajorMatrixXd> jacobian)>
      c;
  int rows() const { return static_cast<int>(tol.size()); }
};

struct NloptProblem {
  int n = 0;                   // variables
  Eigen::VectorXd x_lo, x_hi;  // bounds (size n), +-infinity for none; empty: no bounds at all
  Eigen::VectorXd x0;          // starting point (size n)
  // f(x) and, when `grad` is not empty, df/dx into it.
  std::function<double(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> grad)> f;
  NloptConstraints equality;    // c_eq(x) = 0
  NloptConstraints inequality;  // c_in(x) <= 0
};

struct NloptSettings {
  std::string algorithm = "LD_SLSQP";  // NLopt's name without "NLOPT_": LD_SLSQP, LN_COBYLA, GN_DIRECT_L, ...
  std::string local_algorithm;         // subsidiary algorithm of AUGLAG, MLSL and the like; empty: none
  double xtol_rel = 1e-8;              // NLopt xtol_rel (0: not used)
  double xtol_abs = 0.0;               // NLopt xtol_abs, the same for every coordinate (0: not used)
  double ftol_rel = 1e-10;             // NLopt ftol_rel (0: not used)
  double ftol_abs = 0.0;               // NLopt ftol_abs (0: not used)
  double stopval = -std::numeric_limits<double>::infinity();  // NLopt stopval: stop once f <= this
  int maxeval = 1000;                                         // NLopt maxeval, objective evaluations (<= 0: no limit)
  double maxtime = 0.0;                                       // s, NLopt maxtime (0: no limit)
  unsigned population = 0;         // NLopt population of CRS2, ISRES, ESCH, MLSL (0: NLopt's default)
  long seed = -1;                  // >= 0: nlopt::srand(seed) before each solve, for a repeatable
                                   // stochastic algorithm (NLopt's generator is process-wide); < 0: leave it
  bool budget_is_success = false;  // MAXEVAL_REACHED and MAXTIME_REACHED count as ok (a search run
                                   // to its budget, e.g. GN_DIRECT_L); otherwise not_converged / time_limit
  // Polled at every objective and constraint evaluation: when it reads true, NLopt is forced to stop
  // at once (FORCED_STOP, status solver_error, `interrupted`). Not owned; nullptr: never.
  const std::atomic<bool>* stop = nullptr;
};

struct NloptOutcome {
  Status status = Status::solver_error;
  std::string message;                // "NLopt LD_SLSQP: XTOL_REACHED after 12 evaluations", or the failure
  std::string result;                 // NLopt's result name: XTOL_REACHED, ROUNDOFF_LIMITED, FORCED_STOP, ...
  int evaluations = 0;                // objective evaluations of this solve
  double objective = 0.0;             // f at x as NLopt reported it
  double equality_violation = 0.0;    // max |c_eq| at x (0 without equality rows)
  double inequality_violation = 0.0;  // max(0, c_in) at x (0 without inequality rows)
  Eigen::VectorXd x;                  // NLopt's final (best) point; also after a failure when NLopt left one
  bool interrupted = false;           // forced to stop because settings.stop read true
};

// One NLopt optimiser, configured once and reused for many solves of problems of the same shape
// (n, constraint rows and tolerances, bounds or none); a different shape rebuilds it.
class NloptSolver {
 public:
  explicit NloptSolver(const NloptSettings& settings);
  ~NloptSolver();
  NloptSolver(const NloptSolver&) = delete;
  NloptSolver& operator=(const NloptSolver&) = delete;

  // Solves `problem` from problem.x0. Never throws: every NLopt result and exception (and an
  // exception from a callback) becomes the outcome's status and message. The callbacks are called
  // only during this call.
  NloptOutcome solve(const NloptProblem& problem);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rrb
