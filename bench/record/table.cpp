#include "bench/record/table.hpp"

#include <algorithm>
#include <sstream>

#include "problems/io/text.hpp"

namespace rrb {
namespace {

// Nodes with a joint outside its range, and the largest excursion beyond it when there are any.
std::string range_cell(const RunSummary& s) {
  if (s.joint_limit_nodes == 0) return "0";
  return std::to_string(s.joint_limit_nodes) + " (" + format_cell(s.joint_limit_excursion_max, 3) + ")";
}

// The gaps to the problem's optima (peak / 2-norm), "-" for one there is none for.
std::string gap_cell(const OptimumGap& g) {
  if (g.empty()) return "-";
  const auto one = [](const std::optional<double>& v) { return v ? format_cell(*v, 3) : std::string("-"); };
  return one(g.peak) + " / " + one(g.sum_squares);
}

}  // namespace

std::string markdown_table(const std::vector<RunRecord>& runs) {
  // The orientation error has a column when some run is of a pose task (no other has one).
  const bool oriented =
      std::any_of(runs.begin(), runs.end(), [](const RunRecord& r) { return r.summary.orientation_error_max > 0.0; });
  std::ostringstream o;
  o << "| problem | method | status | eps mean | beta mean | peak abs(tau') | gap peak / sq | limit viol. "
       "| range viol. (max) | path err max (m) | "
    << (oriented ? "orient. err max (rad) | " : "") << "us/step median | us/step p95 | run (s) |\n"
    << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|" << (oriented ? "---:|" : "") << "---:|---:|---:|\n";
  for (const RunRecord& r : runs) {
    o << "| " << r.problem << " | " << (r.label.empty() ? r.method : r.label)
      << (r.kind == RunKind::whole_path ? " (whole path)" : "") << " | " << to_string(r.status) << " | ";
    if (!r.measured) {  // a suite cell that crashed or was killed measured nothing
      o << "- | - | - | - | - | - | - | - | - | - |" << (oriented ? " - |" : "") << "\n";
      continue;
    }
    const RunSummary& s = r.summary;
    o << format_cell(s.eps_mean) << " | " << format_cell(s.beta_mean) << " | " << format_cell(s.tau_norm_peak) << " | "
      << gap_cell(r.gap) << " | " << s.limit_violations << " | " << range_cell(s) << " | " << format_cell(s.path_error_max, 3) << " | ";
    if (oriented) o << format_cell(s.orientation_error_max, 3) << " | ";
    o << format_cell(s.time_per_step.median_us, 3) << " | " << format_cell(s.time_per_step.p95_us, 3) << " | "
      << format_cell(s.time_total_s, 3) << " |\n";
  }
  return o.str();
}

}  // namespace rrb
