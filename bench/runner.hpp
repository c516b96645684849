// Making a method from its spec, running it on a problem (with repetitions), and the run's JSON.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bench/rollout.hpp"
#include "problems/problem.hpp"
#include "solvers/options.hpp"

namespace rrb {

struct MethodSpec {
  std::string label;    // as the user wrote it, e.g. "tma:r=0.3"
  std::string method;   // registered name
  OptionText options;   // name -> value text
};

// Parses "name[:k=v,...]"; an unknown method or bad option throws OptionError or std::out_of_range
// before anything runs (the method is made once to validate).
MethodSpec parse_method_spec(const std::string& text);

// A rollout's series as a trajectory (for initialising whole-path methods).
Trajectory trajectory_of(const Series& s);

// Runs one method on one problem `repeat` times. Results other than timings are those of the first
// repetition (runs are deterministic); timing statistics pool the steps of every repetition.
nlohmann::json execute_run(const Problem& p, const MethodSpec& spec, const RolloutOptions& options,
                           int repeat = 1);

}  // namespace rrb
