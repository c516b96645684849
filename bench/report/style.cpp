// Styles of the report's curves: a palette of distinct colours, each with its own dash and marker,
// so that eleven methods and more stay apart; one style per method label for the whole report; and
// curves that coincide found from the data, to draw them once.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "bench/report/sections.hpp"

namespace rrb::report {
namespace {

// Colours chosen to stay apart on white (and from the black and grey of axes and reference lines):
// Tableau's ten, then darker or stronger variants. A style is a colour with a dash type (SVG) and a
// point type (the PNG terminal draws no dashes, so the markers tell curves of close colours apart).
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                                "#e377c2", "#17becf", "#bcbd22", "#7f7f7f", "#08306b", "#a50f15",
                                "#00441b", "#b35806", "#3f007d", "#f781bf", "#006d6d", "#6b6b00"};
constexpr int kDashes[] = {1, 2, 4, 5, 3};  // solid, dashed, dash-dot, dash-dot-dot, dotted
constexpr int kPoints[] = {7, 5, 9, 11, 13, 6, 4, 8, 10, 12, 1, 2, 3};

}  // namespace

std::size_t palette_size() { return std::size(kColours); }

std::string colour(std::size_t i) { return kColours[i % std::size(kColours)]; }

std::string line_style(std::size_t i, const std::string& with, std::size_t marker_every) {
  const std::string dash = std::to_string(kDashes[i % std::size(kDashes)]);
  const std::string point = std::to_string(kPoints[i % std::size(kPoints)]);
  const std::string c = " lw 1.5 lc rgb '" + colour(i) + "'";
  if (with == "points") return "points" + c + " pt " + point;
  if (with == "linespoints") return "linespoints" + c + " dt " + dash + " pt " + point;
  if (with == "lines" && marker_every > 0)
    return "linespoints" + c + " dt " + dash + " pt " + point + " ps 0.8 pi " + std::to_string(marker_every);
  return with + c + " dt " + dash;
}

Styles::Styles(const std::vector<Run>& runs) {
  for (const Run& r : runs) index_.emplace(r.label(), index_.size());
}

std::string Styles::of(const std::string& label, const std::string& with, std::size_t marker_every) const {
  return line_style(index(label), with, marker_every);
}

std::string Styles::colour_of(const std::string& label) const { return colour(index(label)); }

std::size_t Styles::index(const std::string& label) const {
  const auto it = index_.find(label);
  return it == index_.end() ? 0 : it->second;
}

std::vector<std::vector<std::size_t>> coinciding(const std::vector<std::vector<double>>& curves) {
  const auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return false;
    double scale = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
      for (double v : {a[k], b[k]})
        if (std::isfinite(v)) scale = std::max(scale, std::abs(v));
    for (std::size_t k = 0; k < a.size(); ++k) {
      if (std::isnan(a[k]) || std::isnan(b[k])) {
        if (std::isnan(a[k]) != std::isnan(b[k])) return false;
        continue;
      }
      if (std::isinf(a[k]) || std::isinf(b[k])) {
        if (a[k] != b[k]) return false;
        continue;
      }
      if (std::abs(a[k] - b[k]) > kCoincideRtol * scale) return false;
    }
    return true;
  };
  std::vector<std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    const auto g = std::find_if(groups.begin(), groups.end(),
                                [&](const auto& grp) { return same(curves[grp.front()], curves[i]); });
    if (g == groups.end())
      groups.push_back({i});
    else
      g->push_back(i);
  }
  return groups;
}

std::string joint_title(const std::vector<std::string>& titles, const std::vector<std::size_t>& group) {
  std::string t;
  for (std::size_t i : group) t += (t.empty() ? "" : " = ") + titles[i];
  return t;
}

}  // namespace rrb::report
