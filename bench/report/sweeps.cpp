// Sweeps: runs of one method on one problem that differ in exactly one numeric option, as a table
// and a plot of tracking, load sharing and peak load against the option. Generic: no method is
// named here.
#include <algorithm>
#include <cmath>

#include "bench/report/sections.hpp"

namespace rrb::report {
namespace {

using gnuplot::Figure;
using gnuplot::Panel;
using nlohmann::json;

// A logarithmic option axis when the values span a decade or more.
bool use_log_x(const Sweep& s) {
  double lo = kInf, hi = 0;
  for (const auto& l : s.lines)
    for (const auto& [v, r] : l.points) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return lo > 0 && hi / lo >= 10;
}

void sweep_figure(Report& rep, const Sweep& s) {
  Figure f;
  f.name = rep.unique("sweep-" + slug(s.problem) + "-" + slug(s.method) + "-" + slug(s.option));
  f.title = sweep_title(s) + " (ok runs)";
  f.width = 1500;
  f.height = 520;
  f.cols = 3;
  Panel err, beta, peak;
  err.title = "max path error";
  err.ylabel = "max |f(q) - X_des| (m)";
  err.logy = 10;
  beta.title = "mean deviation index beta";
  beta.ylabel = "mean beta (1)";
  peak.title = "peak abs(tau')";
  peak.ylabel = "max |tau'| over the path (1)";
  peak.logy = 10;
  peak.lines.push_back({"", "", "1", "", "lines lw 1 lc rgb '#888888' dt 2"});  // the torque limit
  bool clamped = false;
  for (Panel* p : {&err, &beta, &peak}) {
    p->xlabel = s.option + (use_log_x(s) ? " (log scale)" : "");
    p->logx = use_log_x(s) ? 10 : 0;
  }
  std::size_t i = 0;
  for (const auto& line : s.lines) {
    std::vector<double> x, e, b, pk;
    for (const auto& [v, r] : line.points)
      if (r->ok) {
        x.push_back(v);
        clamped = clamped || r->path_error_max <= 0;
        e.push_back(std::max(r->path_error_max, kPathErrorFloor));
        b.push_back(r->beta_mean);
        pk.push_back(r->peak);
      }
    if (x.empty()) {
      ++i;
      continue;
    }
    const std::string file = f.name + "-" + std::to_string(i) + ".dat";
    gnuplot::write_data(rep.data(file), {"option", "path_error_max_m", "beta_mean", "peak"}, {x, e, b, pk});
    err.lines.push_back({file, "1:2", "", line_title(s, line), line_style(i, "linespoints")});
    beta.lines.push_back({file, "1:3", "", line_title(s, line), line_style(i, "linespoints")});
    peak.lines.push_back({file, "1:4", "", line_title(s, line), line_style(i, "linespoints")});
    ++i;
  }
  if (err.lines.empty()) {
    rep.md << "No ok run in this sweep: nothing to plot.\n\n";
    return;
  }
  if (clamped) err.title += " (zeros drawn at " + format_cell(kPathErrorFloor) + " m)";
  f.panels = {err, beta, peak};
  rep.figure(f, "How tracking (left), load sharing (middle) and the peak load (right; the dashed line is the "
                "torque limit) change with " +
                    cell_text(s.option) + "; lower is better in every panel.");
}

}  // namespace

std::vector<Sweep> find_sweeps(const std::vector<Run>& runs) {
  // By problem and method (not kind: a crashed suite cell's kind is "unknown").
  std::map<std::string, std::vector<const Run*>> groups;
  std::vector<std::string> order;
  for (const Run& r : runs) {
    const std::string key = r.problem_key + "\n" + r.method();
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  std::vector<Sweep> sweeps;
  for (const auto& key : order) {
    const auto& group = groups[key];
    if (group.size() < 2) continue;
    std::set<std::string> names;
    for (const Run* r : group)
      for (const auto& [k, v] : r->options().items()) names.insert(k);
    for (const auto& option : names) {
      std::map<std::string, SweepLine> lines;  // by the other options
      std::vector<std::string> line_order;
      for (const Run* r : group) {
        const auto it = r->options().find(option);
        if (it == r->options().end() || !it->is_number()) continue;
        json rest = r->options();
        rest.erase(option);
        const std::string rk = rest.dump();
        if (!lines.count(rk)) {
          line_order.push_back(rk);
          lines[rk].rest = rest;
        }
        auto& pts = lines[rk].points;
        const double v = it->get<double>();
        if (std::none_of(pts.begin(), pts.end(), [&](const auto& p) { return p.first == v; })) pts.emplace_back(v, r);
      }
      Sweep s{group.front()->problem_key, group.front()->problem(), group.front()->method(), option, {}};
      for (const auto& rk : line_order)
        if (lines[rk].points.size() >= 2) {
          std::sort(lines[rk].points.begin(), lines[rk].points.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
          s.lines.push_back(std::move(lines[rk]));
        }
      if (s.lines.empty()) continue;
      // Name each line by the options in which the lines differ.
      for (auto& line : s.lines)
        for (const auto& [k, v] : line.rest.items()) {
          bool varies = false;
          for (const auto& other : s.lines) varies = varies || !other.rest.contains(k) || other.rest[k] != v;
          if (varies) line.fixed += (line.fixed.empty() ? "" : ", ") + k + "=" + option_text(v);
        }
      sweeps.push_back(std::move(s));
    }
  }
  return sweeps;
}

std::string sweep_title(const Sweep& s) { return s.problem + ", " + s.method + " over " + s.option; }

std::string gap_text(const Run& r) {
  if (!std::isfinite(r.gap_peak) && !std::isfinite(r.gap_sum_squares)) return "-";
  const auto one = [](double v) { return std::isfinite(v) ? format_cell(v, 3) : std::string("-"); };
  return one(r.gap_peak) + " / " + one(r.gap_sum_squares);
}

std::string line_title(const Sweep& s, const SweepLine& l) { return l.fixed.empty() ? s.method : l.fixed; }

void section_sweeps(Report& rep, const std::vector<Sweep>& sweeps) {
  if (sweeps.empty()) return;
  auto& md = rep.md;
  md << "## Sweeps\n\n"
     << "Runs of one method on one problem that differ in exactly one numeric option (every resolved option value "
        "compared). Plots use the ok runs; the tables list every run.\n\n";
  for (const Sweep& s : sweeps) {
    md << "### " << cell_text(sweep_title(s), 200) << "\n\n| " << cell_text(s.option)
       << " | other options | status | path err max (m) | mean beta | peak abs(tau') | gap peak / sq |\n"
       << "|---:|---|---|---:|---:|---:|---:|\n";
    for (const auto& line : s.lines)
      for (const auto& [v, r] : line.points)
        md << "| " << format_cell(v, 6) << " | " << cell_text(line.fixed.empty() ? "-" : line.fixed) << " | "
           << cell_text(r->status) << " | " << format_cell(r->path_error_max, 3) << " | " << format_cell(r->beta_mean)
           << " | " << format_cell(r->peak) << " | " << gap_text(*r) << " |\n";
    md << "\n";
    sweep_figure(rep, s);
  }
}

}  // namespace rrb::report
