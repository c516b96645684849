// How far a run is from the best possible on its problem: its gap to the whole-path optima.
//
// A problem has a peak optimum when an ok run of ipopt-inf-global (objective peak) is among the runs,
// and a 2-norm optimum when an ok run of ipopt-l2-global (or its old spelling,
// ipopt-inf-global:objective=sum-squares) is. Every ok run on that problem then gets
//   gap.peak        = its peak |tau'| / the peak optimum's peak |tau'|
//   gap.sum_squares = its integral of |tau'|^2 / the 2-norm optimum's integral
// both measured by the same node meter (bench/run/rollout.hpp). 1 is the optimum; a local method's
// gap may fall a little below 1, since the optimum constrains its torques at its own nodes only.
// Where several runs of the same optimum are present (other grids, other starts), the lowest value
// is the reference.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace rrb {

struct RunRecord;

struct OptimumGap {
  std::optional<double> peak, sum_squares;
  std::string peak_optimum, sum_squares_optimum;  // the label of the run each is relative to
  bool empty() const { return !peak && !sum_squares; }
};

enum class OptimumKind { none, peak, sum_squares };

// Which optimum a run's method computes, by its method and options, whatever its status (none for
// every other method): the one place that knows the optima by name.
OptimumKind optimum_objective(const RunRecord& r);
// The same for an ok, measured run; none for any other.
OptimumKind optimum_kind(const RunRecord& r);

// Sets every run's gap from the runs on the same problem (same name and file hash); clears the gap
// of a run that has none.
void assign_optimum_gaps(std::vector<RunRecord>& runs);

}  // namespace rrb
