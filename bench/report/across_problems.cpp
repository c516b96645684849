// Across problems: per method (label) success, load sharing, accuracy, time per step as a shifted
// geometric mean with failures penalised, and Dolan-More performance profiles.
#include <algorithm>
#include <cmath>
#include <iterator>

#include "bench/report/sections.hpp"

namespace rrb::report {
namespace {

using gnuplot::Figure;
using gnuplot::Panel;

constexpr double kTimeShiftUs = 10.0;    // shift of the geometric mean of times per step
constexpr double kPenaltyFactor = 10.0;  // a failure without a time limit costs this times the worst time
constexpr double kProfileTaus[] = {1, 2, 4, 8, 16};

// exp(mean(log(t + s))) - s: a geometric mean that small times cannot dominate.
double shifted_geometric_mean(const std::vector<double>& t, double shift) {
  if (t.empty()) return kNaN;
  double sum = 0;
  for (double v : t) sum += std::log(v + shift);
  return std::exp(sum / static_cast<double>(t.size())) - shift;
}

// One run of each (method, problem): the first in the document.
using RunTable = std::map<std::string, std::map<std::string, const Run*>>;  // label -> problem key -> run

RunTable run_table(const std::vector<Run>& runs) {
  RunTable t;
  for (const Run& r : runs) t[r.label()].emplace(r.problem_key, &r);
  return t;
}

// Steps of a full run of the problem: the most steps of an ok run of the same kind, else of any run.
double expected_steps(const Run& failed, const std::vector<Run>& runs) {
  double best = kNaN;
  for (int pass = 0; pass < 2 && !std::isfinite(best); ++pass)
    for (const Run& r : runs)
      if (r.problem_key == failed.problem_key && std::isfinite(r.steps) && r.steps > 0 &&
          (pass == 1 || (r.ok && r.record->kind == failed.record->kind)))
        best = std::isfinite(best) ? std::max(best, r.steps) : r.steps;
  return best;
}

// The time per step a failure counts as: its time limit spread over a full run's steps
// (limit / repeat / steps) when the run records a limit; otherwise kPenaltyFactor times the worst
// time per step of an ok run on that problem (on any problem if none). NaN when nothing was timed.
double failure_time_us(const Run& failed, const std::vector<Run>& runs) {
  if (std::isfinite(failed.time_limit_s)) {
    const double steps = expected_steps(failed, runs);
    if (std::isfinite(steps)) return failed.time_limit_s * 1e6 / failed.record->repeat / steps;
  }
  double worst = kNaN;
  for (int pass = 0; pass < 2 && !std::isfinite(worst); ++pass)
    for (const Run& r : runs)
      if (r.ok && std::isfinite(r.time_us) && (pass == 1 || r.problem_key == failed.problem_key))
        worst = std::isfinite(worst) ? std::max(worst, r.time_us) : r.time_us;
  return kPenaltyFactor * worst;
}

struct Profile {
  std::string metric, name;
  std::map<std::string, std::vector<double>> ratios;  // label -> ratio per problem (inf: not solved)
  double max_finite = 1;
};

// Dolan and More (2002): r_ps = m_ps / min_s m_ps over the methods that solved p; a failure, or
// no run of the method on p, is never solved (r = inf).
Profile performance_profile(const RunTable& table, const ProblemList& problems, double Run::*metric) {
  Profile pr;
  const auto usable = [&](const Run* r) { return r->ok && std::isfinite(r->*metric) && r->*metric >= 0; };
  for (const auto& key : problems.keys) {
    double best = kInf;
    for (const auto& [label, by_problem] : table)
      if (const auto it = by_problem.find(key); it != by_problem.end() && usable(it->second))
        best = std::min(best, it->second->*metric);
    for (const auto& [label, by_problem] : table) {
      const auto it = by_problem.find(key);
      double ratio = kInf;
      if (it != by_problem.end() && usable(it->second))
        ratio = best > 0 ? it->second->*metric / best : (it->second->*metric == 0 ? 1.0 : kInf);
      pr.ratios[label].push_back(ratio);
      if (std::isfinite(ratio)) pr.max_finite = std::max(pr.max_finite, ratio);
    }
  }
  return pr;
}

// rho(tau); tau = inf gives the fraction solved (a ratio of inf is never within any factor).
double profile_at(const std::vector<double>& ratios, double tau) {
  if (ratios.empty()) return kNaN;
  const auto n = std::count_if(ratios.begin(), ratios.end(), [&](double r) { return std::isfinite(r) && r <= tau; });
  return static_cast<double>(n) / static_cast<double>(ratios.size());
}

void draw_profile(Report& rep, const Profile& pr) {
  auto& md = rep.md;
  md << "### Performance profile: " << pr.metric << "\n\n"
     << "rho(tau): the fraction of the " << count(pr.ratios.begin()->second.size(), "problem")
     << " on which the method's " << pr.metric
     << " is within a factor tau of the best method's; a failure never counts as solved, so rho at "
        "the right end (solved) is the success rate.\n\n| method |";
  for (double tau : kProfileTaus) md << " rho(" << format_cell(tau) << ") |";
  md << " solved |\n|---|";
  for (std::size_t i = 0; i <= std::size(kProfileTaus); ++i) md << "---:|";
  md << "\n";
  for (const auto& [label, ratios] : pr.ratios) {
    md << "| " << cell_text(label) << " |";
    for (double tau : kProfileTaus) md << " " << format_fixed(profile_at(ratios, tau)) << " |";
    md << " " << format_fixed(profile_at(ratios, kInf)) << " |\n";
  }
  md << "\n";

  Figure f;
  f.name = rep.unique("profile-" + pr.name);
  f.width = 1100;
  f.height = 600;
  Panel p;
  p.title = "Performance profile: " + pr.metric;
  p.xlabel = "tau: within this factor of the best " + pr.metric + " (log2)";
  p.ylabel = "fraction of problems, rho(tau)";
  p.logx = 2;
  const double xmax = std::max(2.0, pr.max_finite * 1.5);
  p.settings = {"set xrange [1:" + format_cell(xmax, 6) + "]", "set yrange [0:1.05]", "set key outside right top"};
  // Methods with the same ratios on every problem have the same curve: drawn once, named together.
  std::vector<std::string> labels;
  std::vector<std::vector<double>> curves;
  for (const auto& [label, ratios] : pr.ratios) {
    labels.push_back(label);
    std::vector<double> c;
    for (double r : ratios) c.push_back(std::isfinite(r) ? r : -1.0);
    curves.push_back(c);
  }
  for (auto group : coinciding(curves)) {
    // A joint entry is drawn in the style of its first method, in the order of the report's styles.
    std::sort(group.begin(), group.end(),
              [&](std::size_t a, std::size_t b) { return rep.styles.index(labels[a]) < rep.styles.index(labels[b]); });
    const auto& ratios = pr.ratios.at(labels[group.front()]);
    std::vector<double> finite;
    for (double r : ratios)
      if (std::isfinite(r)) finite.push_back(r);
    std::sort(finite.begin(), finite.end());
    std::vector<double> x{1.0}, y{profile_at(ratios, 1.0)};
    for (double r : finite)
      if (r > 1.0) {
        x.push_back(r);
        y.push_back(profile_at(ratios, r));
      }
    x.push_back(xmax);
    y.push_back(y.back());
    const std::string file = f.name + "-" + std::to_string(p.lines.size()) + ".dat";
    gnuplot::write_data(rep.data(file), {"tau", "rho"}, {x, y});
    p.lines.push_back({file, "1:2", "", joint_title(labels, group), rep.styles.of(labels[group.front()], "steps")});
  }
  f.panels = {p};
  rep.figure(f,
             "Higher and further left is better; where a curve starts at tau = 1 is how often the method is the "
             "best, where it ends how often it succeeds. Methods whose curves coincide share one entry (a = b).");
}

void across_table(Report& rep, const RunTable& table, const std::vector<Run>& runs) {
  auto& md = rep.md;
  md << "## Across problems\n\n"
     << "One row per method as labelled in the runs (the first run of each method on each problem). Success: status "
        "`ok`. Diverged: runs the rollout stopped because they blew up (status `diverged`: the torques passed the "
        "divergence guard or the state ran away), a result of the method; solver error: runs a backend "
        "failed in (status `solver_error`), a fault. Mean beta (mean over the ok runs of each run's mean beta), peak "
        "abs(tau') and max path error (largest over the ok runs) use ok runs only. Time per step: the shifted "
        "geometric mean exp(mean(ln(t + s))) - s of the runs' median times per step, shift s = "
     << format_cell(kTimeShiftUs)
     << " us, over the problems each method ran on, with every failure counted at a penalty: "
     << "its time limit spread over a full run (limit / repeat / steps of an ok run of the same kind on that problem) "
        "when the run records a limit (a suite cell's `time_limit_s`), otherwise "
     << format_cell(kPenaltyFactor)
     << " times the worst time per step of an ok run on that problem (of any problem when "
        "none succeeded there). x fastest: that mean over the smallest of the column. Gap peak and gap sq: the "
        "geometric mean, over the problems with a whole-path optimum, of the ok runs' peak abs(tau') over the "
        "optimal peak (ipopt-inf-global) and integral of abs(tau')^2 over the optimal integral (ipopt-l2-global), "
        "with the number of problems in brackets; 1 is the optimum (section Gap to the optimum).\n\n";
  std::map<std::string, double> sgm;
  std::map<std::string, int> penalised;
  bool all_comparable = true;
  for (const auto& [label, by_problem] : table) {
    std::vector<double> times;
    for (const auto& [key, r] : by_problem) {
      all_comparable = all_comparable && r->record->timing_comparable;
      const double t = r->ok ? r->time_us : failure_time_us(*r, runs);
      if (!r->ok && std::isfinite(t)) ++penalised[label];
      if (std::isfinite(t)) times.push_back(t);
    }
    sgm[label] = shifted_geometric_mean(times, kTimeShiftUs);
  }
  double fastest = kInf;
  for (const auto& [label, v] : sgm)
    if (std::isfinite(v)) fastest = std::min(fastest, v);
  md << "| method | problems | ok | success | diverged | solver error | mean beta | peak abs(tau') | gap peak (GM) "
        "| gap sq (GM) | max path err (m) | time/step SGM (us) | x fastest | failures at penalty |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  // A geometric mean of gaps and the number of problems it is over ("-" for none).
  const auto gap_cell = [](const std::vector<double>& g) {
    return g.empty() ? std::string("-") : format_cell(geometric_mean(g), 3) + " (" + std::to_string(g.size()) + ")";
  };
  for (const auto& [label, by_problem] : table) {
    int ok = 0, beta_n = 0, diverged = 0, faults = 0;
    double beta_sum = 0, peak = kNaN, err = kNaN;
    std::vector<double> gap_peak, gap_sq;
    for (const auto& [key, r] : by_problem) {
      diverged += r->record->status == Status::diverged ? 1 : 0;
      faults += r->record->status == Status::solver_error ? 1 : 0;
      if (!r->ok) continue;
      ++ok;
      if (std::isfinite(r->beta_mean)) {
        beta_sum += r->beta_mean;
        ++beta_n;
      }
      if (std::isfinite(r->peak)) peak = std::isfinite(peak) ? std::max(peak, r->peak) : r->peak;
      if (std::isfinite(r->gap_peak)) gap_peak.push_back(r->gap_peak);
      if (std::isfinite(r->gap_sum_squares)) gap_sq.push_back(r->gap_sum_squares);
      if (std::isfinite(r->path_error_max))
        err = std::isfinite(err) ? std::max(err, r->path_error_max) : r->path_error_max;
    }
    const double n = static_cast<double>(by_problem.size());
    md << "| " << cell_text(label) << " | " << by_problem.size() << " | " << ok << " | "
       << format_fixed(100.0 * ok / n, 0) << "% | " << diverged << " | " << faults << " | "
       << format_cell(beta_n ? beta_sum / beta_n : kNaN) << " | " << format_cell(peak) << " | " << gap_cell(gap_peak)
       << " | " << gap_cell(gap_sq) << " | " << format_cell(err, 3)
       << " | " << format_cell(sgm[label]) << " | " << format_cell(sgm[label] / fastest, 3) << " | " << penalised[label]
       << " |\n";
  }
  md << "\n";
  if (!all_comparable)
    md << "Some of these runs ran in parallel with other cells (`timing_comparable: false`): the time columns are "
          "indicative only.\n\n";
}

// A profile compares methods attempted on the same problems: those of the most widely run method,
// and the methods run on all of them.
void profiles(Report& rep, const RunTable& table, const ProblemList& problems) {
  auto& md = rep.md;
  const auto widest = std::max_element(table.begin(), table.end(),
                                       [](const auto& a, const auto& b) { return a.second.size() < b.second.size(); });
  ProblemList common;
  for (const auto& key : problems.keys)
    if (widest->second.count(key)) common.keys.push_back(key);
  RunTable profiled;
  std::vector<std::string> left_out;
  for (const auto& entry : table) {  // (clang 14: a lambda cannot capture a structured binding)
    const auto& runs_of = entry.second;
    if (std::all_of(common.keys.begin(), common.keys.end(), [&](const auto& k) { return runs_of.count(k); }))
      profiled[entry.first] = runs_of;
    else
      left_out.push_back(entry.first);
  }
  if (profiled.size() < 2 || common.keys.size() < 2) return;
  md << "Performance profiles (Dolan and More, 2002) over the " << count(common.keys.size(), "problem")
     << " of the most widely run method, for the " << profiled.size() << " methods run on all of them";
  if (!left_out.empty()) {
    md << " (left out:";
    for (const auto& l : left_out) md << " " << cell_text(l) << (&l == &left_out.back() ? "" : ",");
    md << ")";
  }
  md << ".\n\n";
  Profile time = performance_profile(profiled, common, &Run::time_us);
  time.metric = "time per step";
  time.name = "time";
  draw_profile(rep, time);
  Profile peak = performance_profile(profiled, common, &Run::peak);
  peak.metric = "peak abs(tau')";
  peak.name = "peak";
  draw_profile(rep, peak);
}

}  // namespace

void section_across_problems(Report& rep, const std::vector<Run>& runs) {
  const RunTable table = run_table(runs);
  if (table.empty()) return;
  across_table(rep, table, runs);
  profiles(rep, table, problems_of(runs));
}

}  // namespace rrb::report
