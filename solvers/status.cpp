#include "solvers/status.hpp"

#include <cstdio>

namespace rrb {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::ok: return "ok";
    case Status::not_converged: return "not_converged";
    case Status::singular: return "singular";
    case Status::infeasible: return "infeasible";
    case Status::solver_error: return "solver_error";
    case Status::time_limit: return "time_limit";
  }
  return "unknown";
}

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace rrb
