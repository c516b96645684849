// Gap to the optimum: per problem with a whole-path optimum, every ok run's peak abs(tau') over the
// optimal peak and integral of abs(tau')^2 over the optimal integral (RunRecord::gap), as a table
// and as one figure of both gaps against the problem.
#include <algorithm>
#include <cmath>

#include "bench/report/sections.hpp"

namespace rrb::report {

namespace {

// A number of a mesh check record, or NaN where it has none.
double number_of(const nlohmann::json& check, const char* field) {
  const auto it = check.find(field);
  return it != check.end() && it->is_number() ? it->get<double>() : kNaN;
}

}  // namespace

std::string mesh_check_text(const nlohmann::json& check, bool peak) {
  const bool passed = check.value("passed", false);
  std::string text = passed ? "mesh check passed" : "mesh check FAILED";
  const double change = number_of(check, "change");
  const std::string at = option_text(check.value("intervals", nlohmann::json()));
  if (std::isfinite(change)) {
    text += ": change " + format_cell(change, 2) + " at " + at + " intervals";
  } else if (check.contains("status")) {
    text += ": the solve at " + at + " intervals ended " + cell_text(option_text(check.at("status")));
    return text;
  }
  if (passed) return text;
  // Why (the method's cause, from N's answer measured on the 2N grid): the measure of the motion, or
  // the optimum, moved.
  const std::string cause = check.value("cause", std::string());
  const std::string what = peak ? "a peak" : "an integral";
  const double value = number_of(check, "value"), resampled = number_of(check, "value_N_on_2N"),
               fine = number_of(check, "value_2N");
  if (cause == "coarse_grid" && std::isfinite(resampled))
    text += "; why: the grid is too coarse for the answer's motion: differenced on the finer grid, that motion has " +
            what + " of " + format_cell(resampled, 4) + " against " + format_cell(value, 4) +
            " on its own, and the finer grid's optimum is " + format_cell(fine, 4);
  else if (cause == "moved_optimum" && std::isfinite(resampled))
    text += "; why: another optimum: the finer grid's, " + format_cell(fine, 4) + " against " +
            format_cell(value, 4) + ", is not the answer's own motion, which has " + what + " of " +
            format_cell(resampled, 4) + " on the finer grid";
  return text;
}

void section_gaps(Report& rep, const std::vector<Run>& runs) {
  const bool any = std::any_of(runs.begin(), runs.end(), [](const Run& r) {
    return std::isfinite(r.gap_peak) || std::isfinite(r.gap_sum_squares);
  });
  // Optimum runs that did not finish ok: their problems have no gap of that kind, and why.
  std::vector<const Run*> failed_optima;
  for (const Run& r : runs)
    if (!r.ok && optimum_objective(*r.record) != OptimumKind::none) failed_optima.push_back(&r);
  if (!any && failed_optima.empty()) return;
  // The problems that have gaps, in the order of their first run, and the methods run on them.
  const ProblemList all = problems_of(runs);
  std::vector<std::string> keys;
  for (const std::string& key : all.keys)
    if (std::any_of(runs.begin(), runs.end(), [&](const Run& r) {
          return r.problem_key == key && (std::isfinite(r.gap_peak) || std::isfinite(r.gap_sum_squares));
        }))
      keys.push_back(key);
  std::vector<std::string> labels;
  for (const Run& r : runs)
    if (std::find(keys.begin(), keys.end(), r.problem_key) != keys.end() &&
        std::find(labels.begin(), labels.end(), r.label()) == labels.end())
      labels.push_back(r.label());
  const auto run_of = [&](const std::string& label, const std::string& key) -> const Run* {
    for (const Run& r : runs)
      if (r.label() == label && r.problem_key == key) return &r;
    return nullptr;
  };
  // The optimum each problem's gaps are relative to, with its mesh check (N against 2N intervals).
  const auto optimum_of = [&](const std::string& key, bool peak) {
    std::string label;
    for (const Run& r : runs)
      if (r.problem_key == key) {
        const std::string& o = peak ? r.record->gap.peak_optimum : r.record->gap.sum_squares_optimum;
        if (!o.empty()) {
          label = o;
          break;
        }
      }
    if (label.empty()) return std::string("none");
    std::string text = cell_text(label);
    if (const Run* r = run_of(label, key)) {
      const auto it = r->record->counters.find("mesh_check");
      if (it != r->record->counters.end() && it->is_object() && it->contains("passed"))
        text += " (" + mesh_check_text(*it, peak) + ")";
    }
    return text;
  };

  auto& md = rep.md;
  md << "## Gap to the optimum\n\n"
     << "How far each method is from the best possible on the problem: its peak abs(tau') over the optimal peak "
        "(the whole-path infinity-norm optimum, ipopt-inf-global) and its integral of abs(tau')^2 over the optimal "
        "integral (the whole-path 2-norm optimum, ipopt-l2-global), each cell `peak / sq`. 1 is the optimum; a "
        "local method can fall a little below 1, since an optimum constrains its torques at its own nodes only, "
        "and a method far below 1 shows an optimum that stopped at a poorer local solution. A run that did not "
        "finish shows its status; a dash: no run, or no optimum of that kind on the problem. The mesh check of an optimum solves it again "
        "at twice the intervals and passes when the minimised measure changes by at most 1e-3 (relative for the "
        "integral); a failed check says why: the grid is too coarse (the answer's own motion, interpolated and "
        "differenced on the finer grid, already moves the measure that way), or the finer grid found another "
        "optimum.\n\n";
  if (!keys.empty()) {
    md << "| method |";
    for (std::size_t i = 0; i < keys.size(); ++i) md << " " << i + 1 << ": " << cell_text(all.names.at(keys[i]), 40) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < keys.size(); ++i) md << "---:|";
    md << "\n";
    for (const std::string& label : labels) {
      md << "| " << cell_text(label) << " |";
      for (const std::string& key : keys) {
        const Run* r = run_of(label, key);
        md << " " << (!r ? std::string("-") : r->ok ? gap_text(*r) : cell_text(r->status)) << " |";
      }
      md << "\n";
    }
    md << "\nThe optima: ";
    for (std::size_t i = 0; i < keys.size(); ++i)
      md << (i ? "; " : "") << i + 1 << ": peak " << optimum_of(keys[i], true) << ", sq " << optimum_of(keys[i], false);
    md << ".\n\n";
  }
  if (!failed_optima.empty()) {
    md << "Optimum runs that did not finish, so that their problems have no gap of that kind:\n\n"
       << "| problem | optimum | status | why |\n|---|---|---|---|\n";
    for (const Run* r : failed_optima)
      md << "| " << cell_text(r->problem()) << " | " << cell_text(r->label()) << " | " << cell_text(r->status) << " | "
         << cell_text(r->record->message, 200) << " |\n";
    md << "\n";
  }
  if (keys.empty()) return;

  gnuplot::Figure f;
  f.name = rep.unique("gaps");
  f.title = "Gap to the optimum, by problem";
  f.width = 1200;
  f.height = 560;
  f.cols = 2;
  const double right = static_cast<double>(keys.size()) + 0.5;
  for (const bool peak : {true, false}) {
    gnuplot::Panel p;
    p.title = peak ? "peak abs(tau') / optimal peak" : "integral of abs(tau')^2 / optimal integral";
    p.xlabel = "problem (numbered as in the table)";
    p.ylabel = peak ? "gap in peak" : "gap in integral of squares";
    p.logy = 10;
    p.settings = {"set xrange [0.5:" + format_cell(right, 6) + "]", "set xtics 1", "set key outside right top"};
    for (const std::string& label : labels) {
      std::vector<double> x, y;
      for (std::size_t i = 0; i < keys.size(); ++i) {
        const Run* r = run_of(label, keys[i]);
        x.push_back(static_cast<double>(i + 1));
        y.push_back(r ? (peak ? r->gap_peak : r->gap_sum_squares) : kNaN);
      }
      if (std::none_of(y.begin(), y.end(), [](double v) { return std::isfinite(v); })) continue;
      const std::string file = f.name + "-" + (peak ? "peak-" : "sq-") + std::to_string(p.lines.size()) + ".dat";
      gnuplot::write_data(rep.data(file), {"problem", "gap"}, {x, y});
      p.lines.push_back({file, "1:2", "", peak ? label : "", rep.styles.of(label, "linespoints")});
    }
    p.lines.push_back({"", "", "1", "", "lines lw 1 lc rgb '#777777' dt 2"});  // the optimum
    f.panels.push_back(p);
  }
  rep.figure(f,
             "Each method's gaps on every problem with an optimum (log scale; the dashed line is the optimum). Lower "
             "is better; a point missing is a run that did not finish.");
}

}  // namespace rrb::report
