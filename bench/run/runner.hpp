// Running a method on a problem: making it from its spec, rolling it out (a local method) or solving
// and measuring its trajectory (a whole-path method), with repetitions, into a RunRecord.
#pragma once

#include <string>

#include "bench/record/run_record.hpp"
#include "bench/run/method_spec.hpp"
#include "bench/run/rollout.hpp"
#include "problems/problem.hpp"

namespace rrb {

// A rollout's series as a trajectory (for initialising whole-path methods).
Trajectory trajectory_of(const Series& s);

// Makes the local method of `spec`, resets it on p and rolls it out: the measurements only (who ran
// what is left empty). Throws std::invalid_argument if the spec names a whole-path method.
RunRecord run_local(const Problem& p, const MethodSpec& spec, const RolloutOptions& options = {});

// Runs one method on one problem `repeat` times into a complete record. Results other than timings
// are those of the first repetition (runs are deterministic); timing statistics pool the steps of
// every repetition.
RunRecord execute_run(const Problem& p, const MethodSpec& spec, const RolloutOptions& options, int repeat = 1);

// The record of a run of `spec` on `p` that measured nothing (killed, crashed): who ran what, how it
// ended and why.
RunRecord unmeasured_run(const Problem& p, const MethodSpec& spec, int repeat, Status status,
                         const std::string& message);

}  // namespace rrb
