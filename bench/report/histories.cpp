// Histories: per run a 2x2 figure (torques, load sharing, path error, joint angles or, on an arm
// with joint ranges, positions within the ranges), and per
// problem the methods against each other (one overlay per quantity). Curves that coincide are drawn
// once with a joint legend entry; more than kPanelMethods curves are split into panels by family.
#include <algorithm>
#include <cmath>
#include <numbers>

#include "bench/report/sections.hpp"
#include "solvers/method.hpp"

namespace rrb::report {
namespace {

using gnuplot::Figure;
using gnuplot::Line;
using gnuplot::Panel;

constexpr std::size_t kPanelMethods = 6;  // more curves than this in one overlay: one panel per family
// An overlay's legend margin: this many pixels a character of its longest entry, plus the line sample
// and gaps (gnuplot's sans at 10-11 points); its plot areas' left edge and the gap between a plot
// and its legend (fractions of the width).
constexpr double kKeyCharPixels = 7.0, kKeySamplePixels = 120.0, kPlotLeft = 0.08, kKeyGap = 0.01;

// Columns of a run's history file (1-based, gnuplot's numbering), for a run with n joints.
struct HistoryColumns {
  int n;
  int t() const { return 1; }
  int tau(int i) const { return 2 + i; }  // joint i, 0-based
  int eps() const { return n + 2; }
  int beta() const { return n + 3; }
  int path_error() const { return n + 4; }
  int peak() const { return n + 5; }
  int q(int i) const { return n + 6 + i; }
  int orientation_error() const { return 2 * n + 6; }  // NaN for a task without an orientation
  int range_excursion() const { return 2 * n + 7; }    // rad: largest q_i beyond its range (0 inside; NaN: no ranges)
  int q_in_range(int i) const { return 2 * n + 8 + i; }  // (q_i - q_min) / (q_max - q_min); NaN: no range
  int count() const { return 3 * n + 7; }
};

bool oriented(const Run& r) { return !r.record->series.orientation_error.empty(); }
bool ranged(const Run& r) { return r.record->series.q_min.size() == r.joints; }

std::string using_cols(int x, int y) { return std::to_string(x) + ":" + std::to_string(y); }

// The file of run r's history: named by the run's index, never by its (input) names.
std::string history_file(const Run& r) { return "run-" + std::to_string(r.index) + "-history.dat"; }

// The history's columns; `floored` counts the nodes whose path error is at or below the floor (drawn there).
std::vector<std::vector<double>> history_columns(const Run& r, std::size_t* floored = nullptr) {
  const Series& s = r.record->series;
  const std::size_t nodes = s.t.size();
  const int n = r.joints;
  const HistoryColumns c{n};
  std::vector<std::vector<double>> cols(static_cast<std::size_t>(c.count()), std::vector<double>(nodes));
  const bool has_ranges = ranged(r), has_orientation = oriented(r);
  auto col = [&](int one_based) -> std::vector<double>& { return cols[static_cast<std::size_t>(one_based - 1)]; };
  if (floored) *floored = 0;
  for (std::size_t k = 0; k < nodes; ++k) {
    const auto kk = static_cast<Eigen::Index>(k);
    col(c.t())[k] = s.t[k];
    double peak = kNaN;
    for (int i = 0; i < n; ++i) {
      const double tn = s.tau_norm(i, kk);
      col(c.tau(i))[k] = tn;
      if (std::isfinite(tn)) peak = std::isfinite(peak) ? std::max(peak, std::abs(tn)) : std::abs(tn);
      col(c.q(i))[k] = s.q(i, kk) * 180.0 / std::numbers::pi;
    }
    col(c.eps())[k] = s.eps[k];
    col(c.beta())[k] = s.beta[k];
    const double e = s.path_error[k];
    if (floored && e <= kPathErrorFloor) ++*floored;
    col(c.path_error())[k] = std::isfinite(e) ? std::max(e, kPathErrorFloor) : e;
    col(c.peak())[k] = peak;
    // Zeros on the logarithmic axis at the path error's floor (its own count is not kept).
    col(c.orientation_error())[k] = has_orientation ? std::max(s.orientation_error[k], kPathErrorFloor) : kNaN;
    double excursion = has_ranges ? 0.0 : kNaN;
    for (int i = 0; i < n; ++i) {
      double in_range = kNaN;
      if (has_ranges) {
        const double q = s.q(i, kk), lo = s.q_min[i], hi = s.q_max[i];
        excursion = std::max({excursion, lo - q, q - hi});
        if (std::isfinite(lo) && std::isfinite(hi) && hi > lo) in_range = (q - lo) / (hi - lo);
      }
      col(c.q_in_range(i))[k] = in_range;
    }
    col(c.range_excursion())[k] = excursion;
  }
  return cols;
}

std::size_t write_history(Report& rep, const Run& r) {
  std::vector<std::string> header{"t_s"};
  for (int i = 0; i < r.joints; ++i) header.push_back("tau_norm_" + std::to_string(i + 1));
  for (const char* h : {"eps", "beta", "path_error_m_floored", "peak_abs_tau_norm"}) header.push_back(h);
  for (int i = 0; i < r.joints; ++i) header.push_back("q_" + std::to_string(i + 1) + "_deg");
  header.push_back("orientation_error_rad");
  header.push_back("range_excursion_rad");
  for (int i = 0; i < r.joints; ++i) header.push_back("q_" + std::to_string(i + 1) + "_in_range");
  std::size_t floored = 0;
  gnuplot::write_data(rep.data(history_file(r)), header, history_columns(r, &floored));
  return floored;
}

// The run's modification events (t, beta before, beta after); the file name, empty when there are none.
std::string write_modifications(Report& rep, const Run& r) {
  std::vector<double> t, before, after;
  const auto number = [](const Event& e, const char* key) {
    const auto it = e.data.is_object() ? e.data.find(key) : e.data.end();
    return e.data.is_object() && it != e.data.end() && it->is_number() ? it->get<double>() : kNaN;
  };
  for (const Event& e : r.record->events)
    if (e.type == "modification") {
      t.push_back(e.t);
      before.push_back(number(e, "beta_before"));
      after.push_back(number(e, "beta_after"));
    }
  if (t.empty()) return "";
  const std::string file = "run-" + std::to_string(r.index) + "-modifications.dat";
  gnuplot::write_data(rep.data(file), {"t_s", "beta_before", "beta_after"}, {t, before, after});
  return file;
}

void history_figure(Report& rep, const Run& r, std::size_t floored) {
  const HistoryColumns c{r.joints};
  const std::string file = history_file(r);
  Figure f;
  f.name = rep.unique("history-" + r.stem);
  f.title = r.problem() + " / " + r.display + " (status " + r.status + ")";
  f.width = 1200;
  f.height = 860;
  f.rows = 2;
  f.cols = 2;
  Panel tau, load, err, q;
  tau.title = "normalised torques (grey: the limits, +-1)";
  tau.ylabel = "tau'_i = tau_i / tau_max,i (1)";
  for (int i = 0; i < r.joints; ++i)
    tau.lines.push_back({file, using_cols(c.t(), c.tau(i)), "", "joint " + std::to_string(i + 1),
                         line_style(static_cast<std::size_t>(i))});
  tau.settings = {"set offsets 0, 0, graph 0.05, graph 0.05"};  // the limit lines off the border
  tau.lines.push_back({"", "", "1", "", "lines lw 1 lc rgb '#888888' dt 2"});
  tau.lines.push_back({"", "", "-1", "", "lines lw 1 lc rgb '#888888' dt 2"});
  load.title = "mean load eps and deviation index beta";
  load.ylabel = "eps, beta (1)";
  load.settings = {"set yrange [0:*]"};
  load.lines = {{file, using_cols(c.t(), c.eps()), "", "eps", line_style(0)},
                {file, using_cols(c.t(), c.beta()), "", "beta", line_style(1)}};
  if (const std::string mods = write_modifications(rep, r); !mods.empty())
    load.lines.push_back(
        {mods, "1:3", "", "beta after a modification", "points pt 7 ps 0.4 lc rgb '" + colour(2) + "'"});
  err.title = "path error" + std::string(floored ? " (" + count(floored, "node") + " at or below " +
                                                       format_cell(kPathErrorFloor) + " m drawn there)"
                                                 : "");
  err.ylabel = "|f(q) - X_des| (m)";
  err.logy = 10;
  err.lines = {{file, using_cols(c.t(), c.path_error()), "", oriented(r) ? "position (m)" : "", line_style(0)}};
  if (oriented(r)) {
    err.title = "path error: position and orientation" + err.title.substr(std::string("path error").size());
    err.ylabel = "|f(q) - X_des| (m), angle of R_des^T R (rad)";
    err.lines.push_back({file, using_cols(c.t(), c.orientation_error()), "", "orientation (rad)", line_style(1)});
  }
  if (ranged(r)) {
    // On an arm with joint ranges: where each joint is within its range (outside [0, 1]: out of range).
    q.title = "joint positions within their ranges (grey: the range's ends)";
    q.ylabel = "(q_i - q_min,i) / (q_max,i - q_min,i) (1)";
    q.settings = {"set offsets 0, 0, graph 0.05, graph 0.05"};
    for (int i = 0; i < r.joints; ++i)
      q.lines.push_back({file, using_cols(c.t(), c.q_in_range(i)), "", "joint " + std::to_string(i + 1),
                         line_style(static_cast<std::size_t>(i))});
    q.lines.push_back({"", "", "0", "", "lines lw 1 lc rgb '#888888' dt 2"});
    q.lines.push_back({"", "", "1", "", "lines lw 1 lc rgb '#888888' dt 2"});
  } else {
    q.title = "joint angles";
    q.ylabel = "q_i (deg)";
    for (int i = 0; i < r.joints; ++i)
      q.lines.push_back({file, using_cols(c.t(), c.q(i)), "", "joint " + std::to_string(i + 1),
                         line_style(static_cast<std::size_t>(i))});
  }
  for (Panel* p : {&tau, &load, &err, &q}) p->xlabel = "t (s)";
  f.panels = {tau, load, err, q};
  rep.figure(f,
             "Torques against their limits (top left), how evenly they are shared (top right: beta = 0 is an even "
             "share), tracking (bottom left) and the motion (bottom right)" +
                 std::string(floored ? "; path error zeros are drawn at " + format_cell(kPathErrorFloor) + " m" : "") +
                 ".");
}

struct Overlay {
  std::string name, title, ylabel, look_at;
  int (HistoryColumns::*column)() const;
  bool log;
};

// Panels in the registry's order of families; a family not known here comes after them.
std::vector<std::string> family_order(const std::vector<const Run*>& runs) {
  std::vector<std::string> order;
  for (MethodFamily f :
       {MethodFamily::paper, MethodFamily::hollerbach_suh, MethodFamily::optimisation, MethodFamily::other})
    order.emplace_back(to_string(f));
  for (const Run* r : runs)
    if (std::find(order.begin(), order.end(), r->family) == order.end()) order.push_back(r->family);
  return order;
}

void overlay_figure(Report& rep, const std::string& problem, const std::vector<const Run*>& runs, const Overlay& o,
                    bool floored) {
  // The plotted column of each run, to find curves that coincide (same nodes, same values).
  std::vector<std::vector<double>> curves;
  std::vector<std::string> titles;
  for (const Run* r : runs) {
    const HistoryColumns c{r->joints};
    const auto cols = history_columns(*r);
    curves.push_back(cols[static_cast<std::size_t>((c.*o.column)() - 1)]);
    titles.push_back(r->display);
  }
  // Coinciding values on different time grids are different curves: split such groups by grid.
  std::vector<std::vector<std::size_t>> groups;
  for (const auto& g : coinciding(curves))
    for (std::size_t i : g) {
      const auto same_grid = [&](const std::vector<std::size_t>& h) {
        return runs[h.front()]->record->series.t == runs[i]->record->series.t;
      };
      const auto at = std::find_if(groups.begin(), groups.end(), [&](const auto& h) {
        return std::find(g.begin(), g.end(), h.front()) != g.end() && same_grid(h);
      });
      if (at == groups.end())
        groups.push_back({i});
      else
        at->push_back(i);
    }
  // A joint entry is drawn in the style of its first method, in the order of the report's styles.
  for (auto& g : groups)
    std::sort(g.begin(), g.end(), [&](std::size_t a, std::size_t b) {
      return rep.styles.index(runs[a]->label()) < rep.styles.index(runs[b]->label());
    });
  // One panel, or one per family when there are too many curves for one legend.
  std::vector<std::pair<std::string, std::vector<std::size_t>>> panels;  // family ("" for all) -> groups
  if (groups.size() <= kPanelMethods) {
    panels.push_back({"", {}});
    for (std::size_t g = 0; g < groups.size(); ++g) panels[0].second.push_back(g);
  } else {
    for (const std::string& fam : family_order(runs)) {
      std::vector<std::size_t> in;
      for (std::size_t g = 0; g < groups.size(); ++g)
        if (runs[groups[g].front()]->family == fam) in.push_back(g);
      if (!in.empty()) panels.push_back({fam, in});
    }
  }
  Figure f;
  f.name = rep.unique("overlay-" + slug(problem) + "-" + o.name);
  const std::string what = o.title + (o.column == &HistoryColumns::path_error && floored
                                          ? " (zeros drawn at " + format_cell(kPathErrorFloor) + " m)"
                                          : "");
  f.title = problem + ": " + what + " by method family";
  // Panels stacked in one column, each as wide as the figure, with the legend to the right of the
  // plot in a margin of one width for every panel: the plot areas are the same size and share
  // their time axis, however long a panel's legend entries are.
  std::size_t longest = 0;
  for (const auto& [family, in] : panels)
    for (std::size_t g : in) longest = std::max(longest, joint_title(titles, groups[g]).size());
  f.width = 1400;
  f.rows = static_cast<int>(panels.size());
  f.height = panels.size() > 1 ? 60 + 400 * f.rows : 600;
  const double plot_right =
      1.0 - std::clamp((kKeyCharPixels * static_cast<double>(longest) + kKeySamplePixels) / f.width, 0.12, 0.45);
  for (const auto& [family, in] : panels) {
    Panel p;
    p.title = family.empty() ? problem + ": " + what + " for every method" : "family: " + family;
    p.xlabel = "t (s)";
    p.ylabel = o.ylabel;
    p.logy = o.log ? 10 : 0;
    p.settings = {"set lmargin at screen " + format_number(kPlotLeft, 3),
                  "set rmargin at screen " + format_number(plot_right, 3),
                  "set key at screen " + format_number(plot_right + kKeyGap, 3) + ", graph 1 left top Left reverse"};
    if (!o.log) p.settings.push_back("set yrange [0:*]");
    for (std::size_t g : in) {
      const Run& r = *runs[groups[g].front()];
      const HistoryColumns c{r.joints};
      const std::size_t nodes = r.record->series.t.size();
      p.lines.push_back({history_file(r), using_cols(c.t(), (c.*o.column)()), "", joint_title(titles, groups[g]),
                         rep.styles.of(r.label(), "lines", std::max<std::size_t>(1, nodes / 12))});
    }
    f.panels.push_back(std::move(p));
  }
  rep.figure(f, o.look_at + " Curves equal to within a relative " + format_cell(kCoincideRtol) +
                    " are drawn once, named together (a = b).");
}

void overlay_figures(Report& rep, const std::string& problem, const std::vector<const Run*>& runs, bool floored) {
  const Overlay overlays[] = {
      {"beta", "deviation index beta", "beta (1)",
       "Lower is a more even load share; compare the methods' levels over the path.", &HistoryColumns::beta, false},
      {"eps", "mean load eps", "eps (1)", "The mean normalised load each method carries for the same motion.",
       &HistoryColumns::eps, false},
      {"peak", "peak normalised torque max_i |tau'_i|", "max_i |tau'_i| (1, log scale)",
       "Above 1 a torque exceeds its limit; growth over time is a method losing control of the load.",
       &HistoryColumns::peak, true},
      {"path-error", "path error", "|f(q) - X_des| (m, log scale)",
       "Exact methods sit at rounding level; approximate ones show their tracking error.", &HistoryColumns::path_error,
       true}};
  for (const Overlay& o : overlays) overlay_figure(rep, problem, runs, o, floored);
  // A pose task's orientation error; an arm's joint ranges.
  if (std::all_of(runs.begin(), runs.end(), [](const Run* r) { return oriented(*r); }))
    overlay_figure(rep, problem, runs,
                   {"orientation-error", "orientation error", "angle of R_des^T R (rad, log scale)",
                    "The pose task's rotation rows: exact methods sit at rounding level.",
                    &HistoryColumns::orientation_error, true},
                   false);
  if (std::all_of(runs.begin(), runs.end(), [](const Run* r) { return ranged(*r); }))
    overlay_figure(rep, problem, runs,
                   {"range-excursion", "joint-range excursion", "largest q_i beyond its range (rad)",
                    "Zero while every joint is within its range; a method above zero drives a joint where the real "
                    "arm cannot go, whatever its torques.",
                    &HistoryColumns::range_excursion, false},
                   false);
}

// Of each method's runs, the one at its default options, else the first.
std::vector<const Run*> one_per_method(const std::vector<const Run*>& runs) {
  std::vector<const Run*> out;
  std::map<std::string, std::size_t> at;
  for (const Run* r : runs) {
    const auto it = at.find(r->method());
    if (it == at.end()) {
      at.emplace(r->method(), out.size());
      out.push_back(r);
    } else if (out[it->second]->options() != default_options(r->method()) &&
               r->options() == default_options(r->method())) {
      out[it->second] = r;
    }
  }
  return out;
}

}  // namespace

void section_histories(Report& rep, const std::vector<Run>& runs) {
  const ProblemList problems = problems_of(runs);
  if (std::none_of(runs.begin(), runs.end(), [](const Run& r) { return r.has_series; })) return;
  auto& md = rep.md;
  md << "## Histories\n\n"
     << "Runs recorded with series (`--series`), per problem: first the methods against each other, then each run. "
        "Path errors are drawn on logarithmic axes, with exact zeros drawn at "
     << format_cell(kPathErrorFloor) << " m.\n\n";
  for (const auto& key : problems.keys) {
    std::vector<const Run*> with_series;
    for (const Run& r : runs)
      if (r.problem_key == key && r.has_series) with_series.push_back(&r);
    if (with_series.empty()) continue;
    md << "### " << cell_text(problems.names.at(key), 200) << "\n\n";
    std::vector<std::size_t> floored;
    for (const Run* r : with_series) floored.push_back(write_history(rep, *r));
    if (const auto methods = one_per_method(with_series); methods.size() >= 2) {
      md << "#### Methods against each other\n\n"
         << "One run per method: the one at the method's default options, else its first (option sweeps are "
            "compared under Sweeps, and every run has its own histories below).\n\n";
      overlay_figures(rep, problems.names.at(key), methods,
                      std::any_of(floored.begin(), floored.end(), [](std::size_t v) { return v > 0; }));
    }
    for (std::size_t i = 0; i < with_series.size(); ++i) {
      md << "#### " << cell_text(with_series[i]->display, 200) << "\n\n";
      history_figure(rep, *with_series[i], floored[i]);
    }
  }
  const auto without = std::count_if(runs.begin(), runs.end(), [](const Run& r) { return !r.has_series; });
  if (without) md << without << " runs have no (usable) series and appear in the tables only.\n\n";
}

}  // namespace rrb::report
