#include "bench/record/optimum_gap.hpp"

#include <map>
#include <utility>

#include "bench/record/run_record.hpp"

namespace rrb {
namespace {

std::string objective_of(const RunRecord& r) {
  const auto it = r.options.find("objective");
  return it != r.options.end() && it->is_string() ? it->get<std::string>() : "peak";
}

struct Reference {
  double value = 0.0;
  std::string label;
};

void keep_lowest(std::optional<Reference>& ref, double value, const std::string& label) {
  if (!(value > 0.0)) return;  // 0 (not measured, schema < 5) or NaN: no reference
  if (!ref || value < ref->value) ref = Reference{value, label};
}

}  // namespace

OptimumKind optimum_objective(const RunRecord& r) {
  if (r.method == "ipopt-l2-global") return OptimumKind::sum_squares;
  if (r.method == "ipopt-inf-global")
    return objective_of(r) == "sum-squares" ? OptimumKind::sum_squares : OptimumKind::peak;
  return OptimumKind::none;
}

OptimumKind optimum_kind(const RunRecord& r) {
  if (r.status != Status::ok || !r.measured) return OptimumKind::none;
  return optimum_objective(r);
}

void assign_optimum_gaps(std::vector<RunRecord>& runs) {
  struct Optima {
    std::optional<Reference> peak, sum_squares;
  };
  std::map<std::pair<std::string, std::string>, Optima> by_problem;
  for (const RunRecord& r : runs) {
    const std::string label = r.label.empty() ? r.method : r.label;
    Optima& o = by_problem[{r.problem, r.problem_sha256}];
    switch (optimum_kind(r)) {
      case OptimumKind::peak:
        keep_lowest(o.peak, r.summary.tau_norm_peak, label);
        break;
      case OptimumKind::sum_squares:
        keep_lowest(o.sum_squares, r.summary.tau_norm_sq_integral, label);
        break;
      case OptimumKind::none:
        break;
    }
  }
  for (RunRecord& r : runs) {
    r.gap = OptimumGap{};
    if (r.status != Status::ok || !r.measured) continue;
    const Optima& o = by_problem[{r.problem, r.problem_sha256}];
    if (o.peak) {
      r.gap.peak = r.summary.tau_norm_peak / o.peak->value;
      r.gap.peak_optimum = o.peak->label;
    }
    if (o.sum_squares && r.summary.tau_norm_sq_integral > 0.0) {
      r.gap.sum_squares = r.summary.tau_norm_sq_integral / o.sum_squares->value;
      r.gap.sum_squares_optimum = o.sum_squares->label;
    }
  }
}

}  // namespace rrb
