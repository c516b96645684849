// The solvers that bench/micro/lp_peers.cpp compares on lp-inf-local's LP (issue #16): lp-inf-local
// itself, GLPK's primal and dual simplex and CLP's, behind one interface. GLPK and CLP are linked to
// rrb_micro alone. Each takes the LP of a stage with its rows divided by the torque limits:
//   x = (q_ddot, t):  min t  s.t.  J q_ddot = b,  (M_i q_ddot + h_i) / tau_max_i <= t,
//                     -(M_i q_ddot + h_i) / |tau_min_i| <= t,   every variable free.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "problems/problem.hpp"
#include "solvers/stage.hpp"

namespace rrb::lp_peers {

// The peers' primal and dual feasibility tolerances: their defaults (1e-7) stop early, CLP's dual
// at n = 32 with an "optimal" t far above the optimum.
constexpr double kPeerTol = 1e-12;

enum class Kind { lp, glpk_primal, glpk_dual, clp_primal, clp_dual };
// Every solver compared, lp-inf-local first, with the name the benchmarks and tables use.
extern const std::vector<std::pair<Kind, std::string>> kSolvers;

// One solver on one problem. solve(s, warm) returns the optimum t (NaN on failure); warm: from the
// previous solve's basis (if any since restart()).
class Solver {
 public:
  virtual ~Solver() = default;
  virtual double solve(const StageData& s, bool warm) = 0;
  virtual void restart() = 0;       // forget the previous basis: the next warm solve starts from scratch
  virtual long pivots() const = 0;  // since construction
  // q_ddot of the last solve where the solver returns it (lp-inf-local), else null.
  virtual const VectorXd* point() const { return nullptr; }
};

// Solver k on problem p (kept by reference: keep p alive).
std::unique_ptr<Solver> make_solver(Kind k, const Problem& p);

}  // namespace rrb::lp_peers
