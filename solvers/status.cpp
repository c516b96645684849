#include "solvers/status.hpp"

#include <cstdio>

namespace rrb {

std::string_view to_string(Status s) {
  switch (s) {
    case Status::ok:
      return "ok";
    case Status::not_converged:
      return "not_converged";
    case Status::singular:
      return "singular";
    case Status::infeasible:
      return "infeasible";
    case Status::solver_error:
      return "solver_error";
    case Status::diverged:
      return "diverged";
    case Status::time_limit:
      return "time_limit";
    case Status::crash:
      return "crash";
  }
  return "unknown";
}

namespace {
constexpr Status kAll[] = {Status::ok,           Status::not_converged, Status::singular,   Status::infeasible,
                           Status::solver_error, Status::diverged,      Status::time_limit, Status::crash};
}

std::optional<Status> status_from_string(std::string_view name) {
  for (Status s : kAll)
    if (to_string(s) == name) return s;
  return std::nullopt;
}

std::string status_names() {
  std::string r;
  for (Status s : kAll) r += (r.empty() ? "" : ", ") + std::string(to_string(s));
  return r;
}

}  // namespace rrb
