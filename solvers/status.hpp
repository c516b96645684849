// Outcome of a method or a run. Algorithmic failure is a status with a message, never an exception
// and never a NaN in the results.
#pragma once

#include <string>
#include <string_view>

namespace rrb {

enum class Status {
  ok,             // finished; every recorded value is finite
  not_converged,  // an iterative loop (e.g. TMA's modification loop) hit its bound
  singular,       // a linear system was singular to the method's threshold (kinematic or dynamic)
  infeasible,     // the method's constraints cannot be met at this state
  solver_error,   // an optimiser failed, or a step produced a non-finite value
  time_limit      // the run's wall-clock limit was reached
};

std::string_view to_string(Status s);

// A number for a message, in %.6g form ("1.5e-09", "0.447214").
std::string format_number(double v);

struct StepResult {
  Status status = Status::ok;
  std::string message;  // empty when ok
  bool ok() const { return status == Status::ok; }
  static StepResult failure(Status s, std::string message) { return {s, std::move(message)}; }
};

}  // namespace rrb
