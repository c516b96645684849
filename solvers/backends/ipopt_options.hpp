// The Ipopt options the Ipopt methods share (tol, max_iter, linear_solver), declared once: a
// method's Options derives from IpoptOptions, sets its own defaults in its constructor, binds the
// three with declare_ipopt_options and turns them into IpoptSettings with ipopt_settings.
#pragma once

#include "solvers/backends/ipopt_adapter.hpp"
#include "solvers/options.hpp"

namespace rrb {

enum class IpoptLinearSolver { mumps, ma27, ma57, pardiso };
inline const ChoiceTable<IpoptLinearSolver> kIpoptLinearSolvers{{"mumps", IpoptLinearSolver::mumps},
                                                                {"ma27", IpoptLinearSolver::ma27},
                                                                {"ma57", IpoptLinearSolver::ma57},
                                                                {"pardiso", IpoptLinearSolver::pardiso}};

struct IpoptOptions {
  double tol = 1e-8;                                           // Ipopt tol (and constr_viol_tol)
  int max_iter = 3000;                                         // Ipopt max_iter
  IpoptLinearSolver linear_solver = IpoptLinearSolver::mumps;  // Ipopt linear_solver
};

// Binds tol, max_iter and linear_solver into O (which derives from IpoptOptions); `max_iter_doc`
// and `max_iter_hi` say what one iteration cap covers (a stage, a path).
template <class O>
void declare_ipopt_options(OptionBinder<O>& b, const char* max_iter_doc, int max_iter_hi) {
  b.real("tol", static_cast<double O::*>(&IpoptOptions::tol), "Ipopt convergence tolerance (tol, constr_viol_tol)",
         Range::open(0.0, 1.0));
  b.integer("max_iter", static_cast<int O::*>(&IpoptOptions::max_iter), max_iter_doc, 1, max_iter_hi);
  b.choice("linear_solver", static_cast<IpoptLinearSolver O::*>(&IpoptOptions::linear_solver),
           "Ipopt's linear solver (Debian's Ipopt is built with MUMPS)", kIpoptLinearSolvers);
}

// The adapter's settings for these options (the rest at the adapter's defaults).
inline IpoptSettings ipopt_settings(const IpoptOptions& o) {
  IpoptSettings st;
  st.tol = o.tol;
  st.constr_viol_tol = o.tol;
  st.max_iter = o.max_iter;
  st.linear_solver = choice_name(kIpoptLinearSolvers, o.linear_solver);
  return st;
}

}  // namespace rrb
