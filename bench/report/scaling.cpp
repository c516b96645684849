// Scaling: median time per step against the number of joints, a power law fitted on logs.
#include <cmath>

#include "bench/report/sections.hpp"

namespace rrb::report {
namespace {

struct PowerLaw {
  double c, exponent;  // y = c x^exponent
};

// Least squares on logs: ln y = ln c + p ln x (x at two or more distinct values, y > 0).
PowerLaw fit_power_law(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += std::log(x[k]) / n;
    my += std::log(y[k]) / n;
  }
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (std::log(x[k]) - mx) * (std::log(y[k]) - my);
    sxx += (std::log(x[k]) - mx) * (std::log(x[k]) - mx);
  }
  const double p = sxy / sxx;
  return {std::exp(my - p * mx), p};
}

}  // namespace

void section_scaling(Report& rep, const std::vector<Run>& runs) {
  // label -> dof -> times per step of the runs that took at least kScalingMinSteps steps. A run that
  // ended early (diverged, singular, at its time limit) still measured the cost of the steps it
  // took, which is what this section is about; such runs are counted in the table.
  constexpr double kScalingMinSteps = 10;
  std::map<std::string, std::map<int, std::vector<double>>> by_label;
  std::map<std::string, std::set<std::string>> problems;
  std::map<std::string, int> not_ok;
  for (const Run& r : runs)
    if (r.dof > 0 && std::isfinite(r.time_us) && r.time_us > 0 && r.record->kind != RunKind::whole_path &&
        std::isfinite(r.steps) && r.steps >= kScalingMinSteps) {
      by_label[r.label()][r.dof].push_back(r.time_us);
      problems[r.label()].insert(r.problem_key);
      if (!r.ok) ++not_ok[r.label()];
    }
  bool wanted = false;
  for (const auto& [label, dofs] : by_label) wanted = wanted || (dofs.size() >= 3 && problems[label].size() >= 3);
  if (!wanted) return;
  auto& md = rep.md;
  md << "## Scaling with the number of joints\n\n"
     << "Median time per step at each number of joints n (the median over problems of the same n), and the "
        "exponent p of a least-squares fit of ln t = ln c + p ln n. Every local run that took at least "
     << kScalingMinSteps
     << " steps counts, including runs that ended early (diverged, singular, at their time limit): the time per "
        "step they measured is the cost of the steps they took. Whole-path methods are left out (their time per "
        "step is a solve spread over a grid).\n\n"
     << "| method | joint counts | exponent p | us/step at smallest n | us/step at largest n | runs not ok |\n"
     << "|---|---:|---:|---:|---:|---:|\n";
  gnuplot::Figure f;
  f.name = rep.unique("scaling-time-per-step");
  f.width = 1100;
  f.height = 640;
  gnuplot::Panel p;
  p.title = "Time per step against the number of joints (points: measured, thin lines: fitted power law)";
  p.xlabel = "number of joints n";
  p.ylabel = "median time per step (us)";
  p.logx = 10;
  p.logy = 10;
  p.settings = {"set key outside right top"};
  std::set<double> all_dofs;
  for (const auto& [label, dofs] : by_label) {
    if (dofs.size() < 2) continue;
    std::vector<double> n, t;
    for (const auto& [dof, times] : dofs) {
      n.push_back(dof);
      t.push_back(median(times));
    }
    const PowerLaw law = fit_power_law(n, t);
    std::vector<double> fit;
    for (double v : n) fit.push_back(law.c * std::pow(v, law.exponent));
    md << "| " << cell_text(label) << " | " << n.size() << " | " << format_fixed(law.exponent, 2) << " | "
       << format_cell(t.front(), 3) << " | " << format_cell(t.back(), 3) << " | " << not_ok[label] << " |\n";
    const std::string file = f.name + "-" + std::to_string(p.lines.size()) + ".dat";
    gnuplot::write_data(rep.data(file), {"n", "median_us", "fitted_us"}, {n, t, fit});
    p.lines.push_back({file, "1:2", "", label + " (p = " + format_fixed(law.exponent, 2) + ")",
                       rep.styles.of(label, "points") + " ps 1"});
    p.lines.push_back({file, "1:3", "", "", "lines lw 1 lc rgb '" + rep.styles.colour_of(label) + "' dt 2"});
    all_dofs.insert(n.begin(), n.end());
  }
  md << "\n";
  std::string tics = "set xtics (";
  for (double d : all_dofs) tics += (tics.back() == '(' ? "" : ", ") + format_cell(d);
  p.settings.push_back(tics + ")");
  p.settings.push_back("set xrange [" + format_cell(*all_dofs.begin() / 1.2) + ":" +
                       format_cell(*all_dofs.rbegin() * 1.2) + "]");
  f.panels = {p};
  rep.figure(f,
             "The slope of each line is the method's cost exponent in the number of joints (p = 1: linear); "
             "vertical gaps are constant factors.");
}

}  // namespace rrb::report
