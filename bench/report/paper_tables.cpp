// The paper's Tables 1 and 2 (Sadigh and Tahmasian) beside the paper's printed values, and Table 2
// as a figure. The one section that knows a method: TMA's modification events, whose data
// (eps_before, beta_before, eps_after, beta_after, iterations, converged) is TMA's own JSON.
#include <algorithm>
#include <cmath>
#include <iterator>
#include <optional>

#include "bench/paper/paper_values.hpp"
#include "bench/report/sections.hpp"

namespace rrb::report {
namespace {

using gnuplot::Figure;
using gnuplot::Panel;
using nlohmann::json;
using paper::kTable1;
using paper::kTable2;
constexpr const char* kPaperProblem = paper::kProblem;
constexpr const char* kMethod = "tma";

// A number of an event's method-defined data (NaN when missing or not a number).
double data_number(const Event& e, const char* key) {
  if (!e.data.is_object()) return kNaN;
  const auto it = e.data.find(key);
  return it != e.data.end() && it->is_number() ? it->get<double>() : kNaN;
}

bool data_converged(const Event& e) {
  if (!e.data.is_object()) return false;
  const auto it = e.data.find("converged");
  return it != e.data.end() && it->is_boolean() && it->get<bool>();
}

struct StartModification {
  double t = kNaN, iterations = kNaN, beta_after = kNaN;
  bool converged = false;
};

// The run's first "modification" event (for TMA: the loop at the start of the path).
std::optional<StartModification> first_modification(const Run& r) {
  for (const Event& e : r.record->events)
    if (e.type == "modification")
      return StartModification{e.t, data_number(e, "iterations"), data_number(e, "beta_after"), data_converged(e)};
  return std::nullopt;
}

// A run of TMA on the paper's problem whose events are at hand (they are beside the results file).
bool is_paper_tma(const Run& r) {
  return r.problem() == kPaperProblem && r.method() == kMethod && !r.optimised_start && r.record->measured &&
         r.has_events;
}

void table1(Report& rep, const Run& t1, double default_r) {
  auto& md = rep.md;
  md << "### Table 1: eps and beta before and after each TMA modification (" << cell_text(t1.label())
     << ", r = " << format_cell(default_r) << ")\n\n"
     << "Side by side by order, not by time: the suite's modifications happen at other times than the paper's "
        "(its torque limits are the suite's reading, README). Shown: every modification that reached the band and "
        "the first two that did not (at most 12).\n\n"
     << "| # | t (s) | eps before | beta before | eps after | beta after | loop steps | reached the band "
        "| paper t (s) | paper eps before | paper beta before | paper eps after | paper beta after |\n"
     << "|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
  int total = 0, unconverged = 0;
  std::size_t rows = 0;
  double first_unconverged = kNaN;
  for (const Event& e : t1.record->events) {
    if (e.type != "modification") continue;
    ++total;
    const bool conv = data_converged(e);
    if (!conv && ++unconverged == 1) first_unconverged = e.t;
    if (rows >= 12 || (!conv && unconverged > 2)) continue;
    md << "| " << rows + 1 << " | " << format_fixed(e.t) << " | " << format_fixed(data_number(e, "eps_before")) << " | "
       << format_fixed(data_number(e, "beta_before")) << " | " << format_fixed(data_number(e, "eps_after")) << " | "
       << format_fixed(data_number(e, "beta_after")) << " | " << format_cell(data_number(e, "iterations")) << " | "
       << (conv ? "yes" : "no") << " | ";
    if (rows < std::size(kTable1)) {
      const auto& p = kTable1[rows];
      md << format_fixed(p.t) << " | " << format_fixed(p.eps_before) << " | " << format_fixed(p.beta_before) << " | "
         << format_fixed(p.eps_after) << " | " << format_fixed(p.beta_after) << " |\n";
    } else {
      md << " | | | | |\n";
    }
    ++rows;
  }
  for (; rows < std::size(kTable1); ++rows) {
    const auto& p = kTable1[rows];
    md << "| " << rows + 1 << " | | | | | | | | " << format_fixed(p.t) << " | " << format_fixed(p.eps_before) << " | "
       << format_fixed(p.beta_before) << " | " << format_fixed(p.eps_after) << " | " << format_fixed(p.beta_after)
       << " |\n";
  }
  md << "\n" << total << " modifications in all, " << unconverged << " of which did not reach the band";
  if (std::isfinite(first_unconverged)) md << " (the first at t = " << format_fixed(first_unconverged) << " s)";
  md << "; run status " << cell_text(t1.status) << ". The paper has six, all reaching the band.\n\n";
}

// r against the loop's steps and beta after the first modification: the paper's Table 2 as a plot.
void table2_figure(Report& rep, const Sweep& s) {
  Figure f;
  f.name = rep.unique("table2-" + slug(s.problem) + "-" + slug(s.method) + "-" + slug(s.option));
  f.title = s.problem + ", " + s.method + ": the first modification (at the start) against the band half-width r";
  f.width = 1200;
  f.height = 520;
  f.cols = 2;
  Panel steps, beta;
  steps.title = "modification loop steps";
  steps.ylabel = "loop steps (iterations)";
  beta.title = "beta after the modification";
  beta.ylabel = "beta after (1)";
  for (Panel* p : {&steps, &beta}) {
    p->xlabel = "band half-width r (1)";
    p->settings = {"set yrange [0:*]"};
  }
  bool any_unconverged = false, not_at_start = false;
  std::size_t i = 0;
  for (const auto& line : s.lines) {
    std::vector<double> x, it, b, conv;
    for (const auto& [v, r] : line.points)
      if (const auto m = first_modification(*r)) {
        x.push_back(v);
        it.push_back(m->iterations);
        b.push_back(m->beta_after);
        conv.push_back(m->converged ? 1 : 0);
        any_unconverged = any_unconverged || !m->converged;
        not_at_start = not_at_start || !(m->t == 0);
      }
    if (x.empty()) {
      ++i;
      continue;
    }
    const std::string file = f.name + "-" + std::to_string(i) + ".dat";
    gnuplot::write_data(rep.data(file), {"r", "iterations", "beta_after", "converged"}, {x, it, b, conv});
    const std::string title = "suite: " + line_title(s, line);
    steps.lines.push_back({file, "1:2", "", title, line_style(i, "linespoints")});
    beta.lines.push_back({file, "1:3", "", title, line_style(i, "linespoints")});
    if (any_unconverged) {
      steps.lines.push_back({file, "1:($4 > 0 ? NaN : $2)", "", "", "points pt 6 ps 2 lc rgb 'black'"});
      beta.lines.push_back({file, "1:($4 > 0 ? NaN : $3)", "", "", "points pt 6 ps 2 lc rgb 'black'"});
    }
    ++i;
  }
  if (steps.lines.empty()) return;
  std::vector<double> r, st, b;
  for (const auto& p : kTable2) {
    r.push_back(p.r);
    st.push_back(p.steps);
    b.push_back(p.beta);
  }
  const std::string file = f.name + "-paper.dat";
  gnuplot::write_data(rep.data(file), {"r", "steps_paper", "beta_paper"}, {r, st, b});
  steps.lines.push_back({file, "1:2", "", "paper, Table 2", "linespoints lw 1.5 dt 2 pt 4 ps 1.2 lc rgb 'black'"});
  beta.lines.push_back({file, "1:3", "", "paper, Table 2", "linespoints lw 1.5 dt 2 pt 4 ps 1.2 lc rgb 'black'"});
  f.panels = {steps, beta};
  std::string look = "A wider band (larger r) should take fewer loop steps at a higher beta, as in the paper";
  if (any_unconverged) look += "; circled points: the loop did not reach the band";
  if (not_at_start) look += "; some first modifications are not at t = 0";
  rep.figure(f, look + ".");
}

void table2(Report& rep, const Sweep& t2, const SweepLine& line) {
  auto& md = rep.md;
  md << "### Table 2: band half-width r against loop steps and beta at the start\n\n"
     << "The first modification of each run ("
     << cell_text(line.fixed.empty() ? "the other options the same in every run" : line.fixed)
     << "); the r sweep itself is under Sweeps (" << cell_text(sweep_title(t2)) << ").\n\n"
     << "| r | loop steps (suite) | beta after (suite) | reached the band | t (s) | loop steps (paper) "
        "| beta (paper) |\n"
     << "|---:|---:|---:|---|---:|---:|---:|\n";
  std::set<double> rs;
  for (const auto& [v, r] : line.points) rs.insert(v);
  for (const auto& p : kTable2) rs.insert(p.r);
  for (double rv : rs) {
    md << "| " << format_cell(rv) << " | ";
    const auto it = std::find_if(line.points.begin(), line.points.end(),
                                 [&](const auto& p) { return std::abs(p.first - rv) < 1e-12; });
    const auto m = it != line.points.end() ? first_modification(*it->second) : std::nullopt;
    if (m)
      md << format_cell(m->iterations) << " | " << format_fixed(m->beta_after) << " | " << (m->converged ? "yes" : "no")
         << " | " << format_fixed(m->t) << " | ";
    else
      md << "- | - | - | - | ";
    const auto* p = std::find_if(std::begin(kTable2), std::end(kTable2),
                                 [&](const paper::Start& q) { return std::abs(q.r - rv) < 1e-12; });
    if (p != std::end(kTable2))
      md << p->steps << " | " << format_fixed(p->beta, 4) << " |\n";
    else
      md << "- | - |\n";
  }
  md << "\n";
  table2_figure(rep, t2);
}

}  // namespace

void section_paper_tables(Report& rep, const std::vector<Run>& runs, const std::vector<Sweep>& sweeps) {
  const json defaults = default_options(kMethod);
  const double default_r = defaults.contains("r") && defaults["r"].is_number() ? defaults["r"].get<double>() : 0.23;
  const auto r_of = [](const Run& r) {
    const auto it = r.options().find("r");
    return it != r.options().end() && it->is_number() ? it->get<double>() : kNaN;
  };
  // Table 1: the TMA run at the default r, preferring one with every option at its default.
  const Run* t1 = nullptr;
  for (const Run& r : runs)
    if (is_paper_tma(r) && r_of(r) == default_r && (!t1 || (r.options() == defaults && t1->options() != defaults)))
      t1 = &r;
  // Table 2: an r sweep of TMA on the paper's problem, preferring the line with the other options at defaults.
  const Sweep* t2 = nullptr;
  const SweepLine* t2_line = nullptr;
  json rest_defaults = defaults;
  rest_defaults.erase("r");
  for (const Sweep& s : sweeps)
    if (s.problem == kPaperProblem && s.method == kMethod && s.option == "r")
      for (const auto& line : s.lines) {
        if (!is_paper_tma(*line.points.front().second)) continue;
        if (!t2_line || line.rest == rest_defaults ||
            (t2_line->rest != rest_defaults && line.points.size() > t2_line->points.size())) {
          t2 = &s;
          t2_line = &line;
        }
      }
  const auto without_events = std::count_if(runs.begin(), runs.end(), [](const Run& r) {
    return r.problem() == kPaperProblem && r.method() == kMethod && !r.has_events;
  });
  if (!t1 && !t2 && !without_events) return;
  rep.md << "## The paper's tables (Sadigh and Tahmasian)\n\n";
  if (without_events)
    rep.md << count(static_cast<std::size_t>(without_events), "TMA run") << " on " << kPaperProblem
           << " left out: their events (the modifications the tables are made of) are stored beside the results "
              "file, in the folder F.events/ for F.json, and were not found there.\n\n";
  if (t1) table1(rep, *t1, default_r);
  if (t2) table2(rep, *t2, *t2_line);
}

}  // namespace rrb::report
