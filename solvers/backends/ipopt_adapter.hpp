// The one adapter to Ipopt: a nonlinear programme described with Eigen in, a status out. It only
// delegates (ifopt's IpoptAdapter is the model); Ipopt's headers stay in ipopt_adapter.cpp, so no
// public header of the suite includes them.
//
//   minimise f(x)  subject to  x_lo <= x <= x_hi,  g_lo <= g(x) <= g_hi
//
// The constraint Jacobian is sparse with its structure declared once; the Hessian of the
// Lagrangian is exact when `hessian_structure` is given and limited-memory quasi-Newton otherwise.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solvers/status.hpp"

namespace rrb {

struct NlpProblem {
  int n = 0;                                            // variables
  int m = 0;                                            // constraints
  Eigen::VectorXd x_lo, x_hi, g_lo, g_hi;               // use +-1e20 for no bound (Ipopt's convention)
  Eigen::VectorXd x0;                                   // starting point
  std::vector<std::pair<int, int>> jacobian_structure;  // (row, column) of each non-zero of dg/dx
  std::vector<std::pair<int, int>> hessian_structure;   // lower triangle (row >= column); empty: L-BFGS
  bool linear = false;  // f linear and g affine: constant derivatives and a zero (exact) Hessian

  std::function<double(const Eigen::VectorXd& x)> f;
  std::function<void(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> grad)> grad_f;
  std::function<void(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g)> g;
  // Values of dg/dx in the order of jacobian_structure.
  std::function<void(const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> values)> jacobian;
  // Values of obj_factor * d2f + sum lambda_i d2g_i in the order of hessian_structure.
  std::function<void(const Eigen::VectorXd& x, double obj_factor, const Eigen::VectorXd& lambda,
                     Eigen::Ref<Eigen::VectorXd> values)>
      hessian;
};

struct IpoptSettings {
  double tol = 1e-10;                   // Ipopt "tol"
  double constr_viol_tol = 1e-10;       // Ipopt "constr_viol_tol"
  int max_iter = 500;                   // Ipopt "max_iter"
  double max_cpu_time = 1e6;            // s, Ipopt "max_cpu_time"
  std::string linear_solver = "mumps";  // Ipopt "linear_solver" (Debian's Ipopt ships MUMPS)
  int print_level = 0;                  // Ipopt "print_level" (0: silent)
  bool warm_start = false;              // start from the previous solve's primal and dual point
  double bound_relax_factor = 1e-8;     // Ipopt "bound_relax_factor": bounds are loosened by this
                                        // (relative); 0 keeps them exact, as an LP's optimum needs
  std::string mu_strategy;              // Ipopt "mu_strategy" ("monotone", "adaptive"); empty: Ipopt's
                                        // default (adaptive with L-BFGS, monotone with an exact Hessian)
  // Checked at every Ipopt iteration (its intermediate callback), so a solve ends one iteration
  // after either: a wall-clock limit per solve (Ipopt 3.11 has no max_wall_time), status
  // time_limit; and a flag someone else sets (an interrupt), status solver_error, `interrupted`.
  double max_wall_time = 0.0;               // s (0: none)
  const std::atomic<bool>* stop = nullptr;  // not owned; nullptr: never
};

struct IpoptOutcome {
  Status status = Status::solver_error;
  std::string message;  // Ipopt's return status in words
  int iterations = 0;
  double objective = 0.0;
  double constraint_violation = 0.0;  // max |g - clamp(g, g_lo, g_hi)| at the solution
  Eigen::VectorXd x;                  // the final point
  bool interrupted = false;           // ended because settings.stop read true
  bool acceptable = false;            // ok at Ipopt's acceptable level (Solved_To_Acceptable_Level), not at tol
};

// Of two solves of one programme, whether `other` should replace the answer in hand: it is ok, and
// the one in hand is not, or is higher by more than `same` relative (closer objectives are one
// answer, and the one in hand is kept).
inline bool improves_on(const IpoptOutcome& other, const IpoptOutcome& in_hand, double same) {
  if (other.status != Status::ok) return false;
  if (in_hand.status != Status::ok) return true;
  return other.objective < in_hand.objective - same * std::abs(in_hand.objective);
}

// One Ipopt application, configured once and reused for many solves (per-step use needs that).
class IpoptSolver {
 public:
  explicit IpoptSolver(const IpoptSettings& settings);
  ~IpoptSolver();
  IpoptSolver(const IpoptSolver&) = delete;
  IpoptSolver& operator=(const IpoptSolver&) = delete;

  // Solves `problem`. With settings.warm_start and a previous solve of the same sizes, starts from
  // its primal-dual point instead of problem.x0.
  IpoptOutcome solve(const NlpProblem& problem);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rrb
