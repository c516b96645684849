// Outcome of a method or a run. Algorithmic failure is a status with a message, never an exception
// and never a NaN in the results.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "problems/io/text.hpp"

namespace rrb {

enum class Status {
  ok,             // finished; every recorded value is finite
  not_converged,  // an iterative loop (e.g. TMA's modification loop) hit its bound
  singular,       // a linear system was singular to the method's threshold (kinematic or dynamic)
  infeasible,     // the method's constraints cannot be met at this state
  solver_error,   // a backend failed: an optimiser's error, or a method returned a non-finite value
  diverged,       // the run blew up: its torques passed the rollout's divergence guard, or its state
                  // ran away (the model overflowed, or q, q_dot became non-finite): a method's
                  // instability, a result and not a fault
  time_limit,     // the run's wall-clock limit was reached
  crash           // the run's process died (a signal, or it exited without a result): a suite cell
};

std::string_view to_string(Status s);
// The status of a name as to_string writes it; nullopt for any other text.
std::optional<Status> status_from_string(std::string_view name);
// Every status name, for messages ("ok, not_converged, ...").
std::string status_names();

struct StepResult {
  Status status = Status::ok;
  std::string message;  // empty when ok
  bool ok() const { return status == Status::ok; }
  static StepResult failure(Status s, std::string message) { return {s, std::move(message)}; }
};

}  // namespace rrb
