// The arms: per problem of a spatial arm (a position or pose task), every method's status, loads,
// joint-range violations, position and orientation error and time per step, with the reason of
// every failure; these are the figures a user choosing a method for a real arm reads first.
#include <algorithm>

#include "bench/report/sections.hpp"

namespace rrb::report {

bool on_arm(const Run& r) { return r.record->task == "position" || r.record->task == "pose"; }

void section_arms(Report& rep, const std::vector<Run>& runs) {
  if (std::none_of(runs.begin(), runs.end(), on_arm)) return;
  const ProblemList problems = problems_of(runs);
  auto& md = rep.md;
  md << "## The arms\n\n"
     << "Every run on a spatial arm (a position task, m = 3, or a pose task, m = 6). \"range viol.\" counts the "
        "nodes where some joint is outside its URDF range, with the largest excursion beyond it (rad): on the real "
        "arm such a motion is impossible, whatever its torques. The orientation error is the angle of "
        "R_des^T R (pose tasks only).\n\n"
     << "| problem | task | method | status | peak abs(tau') | beta mean | range viol. (max rad) | path err max (m) "
        "| orient. err max (rad) | us/step median | why it stopped |\n"
        "|---|---|---|---|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& key : problems.keys)
    for (const Run& r : runs) {
      if (r.problem_key != key || !on_arm(r)) continue;
      const RunRecord& rec = *r.record;
      const RunSummary& s = rec.summary;
      const std::string range = !rec.measured             ? "-"
                                : s.joint_limit_nodes == 0 ? "0"
                                                           : std::to_string(s.joint_limit_nodes) + " (" +
                                                                 format_cell(s.joint_limit_excursion_max, 3) + ")";
      md << "| " << cell_text(problems.names.at(key)) << " | " << cell_text(rec.task) << " | " << cell_text(r.display)
         << " | " << cell_text(r.status) << " | " << format_cell(r.peak) << " | " << format_cell(r.beta_mean) << " | "
         << range << " | " << format_cell(r.path_error_max, 3) << " | "
         << (rec.task == "pose" && rec.measured ? format_cell(s.orientation_error_max, 3) : std::string("-")) << " | "
         << format_cell(r.time_us, 3) << " | " << (r.ok ? std::string("") : cell_text(rec.message, 120)) << " |\n";
    }
  md << "\n";
}

}  // namespace rrb::report
