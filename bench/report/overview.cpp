// The report's overview: provenance, statuses, every run in one table.
#include <map>
#include <set>

#include "bench/report/sections.hpp"

namespace rrb::report {
namespace {

using nlohmann::json;

// A provenance field as text ("?" when missing): provenance is free-form JSON written by
// bench/record/provenance.cpp, so a field may be absent in a file from another version.
std::string text_of(const json& p, const char* key) {
  if (!p.is_object()) return "?";
  const auto it = p.find(key);
  return it != p.end() && it->is_string() ? it->get<std::string>() : "?";
}

}  // namespace

void section_overview(Report& rep, const ResultsDocument& doc, const std::string& results_name,
                      const std::vector<Run>& runs) {
  auto& md = rep.md;
  md << "# Report: " << cell_text(results_name, 200) << "\n\n"
     << "Written by `rrbench report`. Plots are drawn by gnuplot: each PNG is shown, its SVG linked; the scripts and "
        "data are in `data/` (`gnuplot NAME.gp` in that folder draws one again). Failures are runs whose status is "
        "not `ok` (including `crash` and `time_limit` cells of a suite, whose summary may be missing).\n\n";
  if (const json& p = doc.provenance; p.is_object())
    md << "Provenance: " << cell_text(text_of(p, "program") == "?" ? "rrbench" : text_of(p, "program")) << " "
       << cell_text(text_of(p, "version")) << " (commit " << cell_text(text_of(p, "git_commit")) << "), "
       << cell_text(text_of(p, "date")) << ", " << cell_text(text_of(p, "compiler")) << ", "
       << cell_text(text_of(p, "build_type")) << ", CPU " << cell_text(text_of(p, "cpu_model")) << ".\n\n";
  std::set<std::string> machines;
  for (const Run& r : runs)
    if (const json& p = r.record->provenance; p.is_object())
      machines.insert(cell_text(text_of(p, "version") + " (commit " + text_of(p, "git_commit") + ") on " +
                                text_of(p, "cpu_model")));
  if (machines.size() > 1) {
    md << "The runs come from " << machines.size() << " builds or machines:";
    for (const auto& m : machines) md << " " << m << ";";
    md << " timings are comparable only within one.\n\n";
  }
  std::map<std::string, int> statuses;
  int not_comparable = 0;
  for (const Run& r : runs) {
    ++statuses[r.status];
    not_comparable += r.record->timing_comparable ? 0 : 1;
  }
  md << count(runs.size(), "run") << " on " << count(problems_of(runs).keys.size(), "problem") << "; statuses:";
  for (const auto& [s, n] : statuses) md << " " << s << " " << n << ";";
  md << "\n\n";
  if (not_comparable)
    md << "**" << not_comparable << " runs ran beside other cells (`timing_comparable: false`): their times per step "
       << "are not comparable with each other or with serial runs.**\n\n";
  md << "## Runs\n\n"
     << "| # | problem | dof | method | status | eps mean | beta mean | peak abs(tau') | gap peak / sq "
        "| path err max (m) | us/step median | series | message |\n"
        "|---:|---|---:|---|---|---:|---:|---:|---:|---:|---:|---|---|\n";
  for (const Run& r : runs) {
    md << "| " << r.index << " | " << cell_text(r.problem()) << " | " << (r.dof ? std::to_string(r.dof) : "-") << " | "
       << cell_text(r.display) << " | " << cell_text(r.status) << " | " << format_cell(r.eps_mean) << " | "
       << format_cell(r.beta_mean) << " | " << format_cell(r.peak) << " | " << gap_text(r) << " | " << format_cell(r.path_error_max, 3) << " | "
       << format_cell(r.time_us, 3) << " | " << (r.has_series ? "yes" : "no") << " | " << cell_text(r.record->message)
       << " |\n";
  }
  md << "\n";
}

}  // namespace rrb::report
