#include "bench/report/report.hpp"

#include "bench/paper/paper_values.hpp"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>

#include "bench/report/gnuplot.hpp"
#include "bench/paper/paper_values.hpp"
#include "bench/record/atomic_file.hpp"
#include "bench/record/results_io.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;
using gnuplot::Figure;
using gnuplot::Line;
using gnuplot::Panel;
using nlohmann::json;

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();
constexpr double kPathErrorFloor = 1e-16;  // m: exact zeros are drawn here on logarithmic axes
constexpr double kTimeShiftUs = 10.0;      // shift of the geometric mean of times per step
constexpr double kPenaltyFactor = 10.0;    // a failure without a time limit costs this times the worst time
constexpr double kProfileTaus[] = {1, 2, 4, 8, 16};

using paper::kTable1;
using paper::kTable2;
constexpr const char* kPaperProblem = paper::kProblem;

// ---------------------------------------------------------------------------------------------
// Reading runs that may be partial (a crashed or killed suite cell has no summary).

const json* member(const json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  const auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

double number(const json* v) { return v && v->is_number() ? v->get<double>() : kNaN; }

double number_at(const json& j, std::initializer_list<const char*> path) {
  const json* p = &j;
  for (const char* k : path)
    if (!(p = member(*p, k))) return kNaN;
  return number(p);
}

std::string text_at(const json& j, const char* key, const std::string& fallback = "") {
  const json* p = member(j, key);
  return p && p->is_string() ? p->get<std::string>() : fallback;
}

struct Run {
  std::size_t index = 0;  // position in the document's runs
  const json* doc = nullptr;
  std::string problem, problem_key, solver, label, status, message, kind, name;  // name: file stem
  int dof = 0, repeat = 1;
  bool ok = false, timing_comparable = true, optimised_start = false;
  double eps_mean = kNaN, beta_mean = kNaN, peak = kNaN, path_error_max = kNaN, time_us = kNaN, steps = kNaN;
  double time_limit_s = kNaN;  // the cell's (or run's) wall-clock limit, when recorded
  json options = json::object();
  const json* series = nullptr;  // set only when every per-node array has one entry a node
  int joints = 0;                // rows of the series' matrices
  std::string display() const { return kind == "whole_path" ? label + " (whole path)" : label; }
};

// A series is used only when it is consistent: t, eps, beta, path_error of one length N, tau_norm
// and q N columns of n values each.
bool check_series(const json& s, int& joints) {
  const json* t = member(s, "t");
  if (!t || !t->is_array() || t->empty()) return false;
  const std::size_t n_nodes = t->size();
  for (const char* k : {"eps", "beta", "path_error"}) {
    const json* a = member(s, k);
    if (!a || !a->is_array() || a->size() != n_nodes) return false;
  }
  std::size_t n = 0;
  for (const char* k : {"tau_norm", "q"}) {
    const json* a = member(s, k);
    if (!a || !a->is_array() || a->size() != n_nodes) return false;
    for (const json& col : *a) {
      if (!col.is_array() || col.empty()) return false;
      if (n == 0) n = col.size();
      if (col.size() != n) return false;
    }
  }
  joints = static_cast<int>(n);
  return true;
}

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return o.empty() ? "_" : o;
}

std::vector<Run> read_runs(const json& runs, std::size_t& skipped) {
  std::vector<Run> out;
  skipped = 0;
  std::set<std::string> names;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const json& j = runs[i];
    if (!j.is_object()) {
      ++skipped;
      continue;
    }
    Run r;
    r.index = i;
    r.doc = &j;
    r.problem = text_at(j, "problem", "(unnamed problem)");
    r.problem_key = text_at(j, "problem_sha256", r.problem);
    r.solver = text_at(j, "method", text_at(j, "solver", "(unnamed method)"));
    r.label = text_at(j, "label", r.solver);
    r.status = text_at(j, "status", "unknown");
    r.message = text_at(j, "message");
    r.kind = text_at(j, "kind", "local");
    r.ok = r.status == "ok";
    const double dof = number_at(j, {"dof"}), repeat = number_at(j, {"repeat"});
    r.dof = dof >= 1 && dof <= 1e6 ? static_cast<int>(dof) : 0;  // (NaN fails both)
    r.repeat = repeat >= 1 && repeat <= 1e9 ? static_cast<int>(repeat) : 1;
    if (const json* tc = member(j, "timing_comparable"); tc && tc->is_boolean()) r.timing_comparable = tc->get<bool>();
    r.optimised_start = member(j, "start_optimisation") != nullptr;
    if (const json* o = member(j, "options"); o && o->is_object()) r.options = *o;
    r.eps_mean = number_at(j, {"summary", "eps_mean"});
    r.beta_mean = number_at(j, {"summary", "beta_mean"});
    r.peak = number_at(j, {"summary", "tau_norm_peak"});
    r.path_error_max = number_at(j, {"summary", "path_error_max"});
    r.time_us = number_at(j, {"summary", "time_per_step_us", "median"});
    r.steps = number_at(j, {"summary", "steps"});
    for (double limit : {number_at(j, {"cell", "time_limit_s"}), number_at(j, {"time_limit_s"}),
                         number_at(j, {"options", "time_limit_s"})})
      if (std::isfinite(limit) && limit > 0) {
        r.time_limit_s = limit;
        break;
      }
    if (const json* s = member(j, "series"); s && check_series(*s, r.joints)) r.series = s;
    if (r.dof == 0) r.dof = r.joints;
    std::string name = slug(r.problem) + "-" + slug(r.label);
    for (int k = 2; names.count(name); ++k) name = slug(r.problem) + "-" + slug(r.label) + "-" + std::to_string(k);
    names.insert(name);
    r.name = name;
    out.push_back(std::move(r));
  }
  return out;
}

// Every option value of a method with its defaults, from the registry; empty when unknown.
json default_options(const std::string& method) {
  try {
    return method_registry().make(method, {}).options;
  } catch (const std::exception&) {
    return json::object();
  }
}

// ---------------------------------------------------------------------------------------------
// Formatting.

std::string fmt(double v, int digits = 4) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string fixed(double v, int digits = 3) {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string cell_text(std::string s, std::size_t max = 90) {
  if (s.size() > max) s = s.substr(0, max - 3) + "...";
  std::string o;
  for (char c : s) {
    if (c == '|')
      o += "\\|";
    else if (c == '\n')
      o += ' ';
    else
      o += c;
  }
  return o;
}

// "1 problem", "3 problems".
std::string count(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string option_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string color(std::size_t i) {
  static const char* palette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                  "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  return palette[i % 10];
}

// Line i: one of ten colours; after the first ten, dashed (SVG) and, given marker_every, with a
// marker every that many points (libgd's PNG terminal draws no dashes).
std::string line_style(std::size_t i, const std::string& with = "lines", std::size_t marker_every = 0) {
  const std::string c = " lw 1.5 lc rgb '" + color(i) + "' dt " + std::to_string(1 + i / 10);
  if (i < 10 || marker_every == 0 || with != "lines") return with + c;
  return "linespoints" + c + " pt " + std::to_string(2 * (i / 10) + 2) + " ps 1 pi " + std::to_string(marker_every);
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

// exp(mean(log(t + s))) - s: a geometric mean that small times cannot dominate.
double shifted_geometric_mean(const std::vector<double>& t, double shift) {
  if (t.empty()) return kNaN;
  double sum = 0;
  for (double v : t) sum += std::log(v + shift);
  return std::exp(sum / static_cast<double>(t.size())) - shift;
}

// ---------------------------------------------------------------------------------------------
// The report: index.md being written and the figures linked from it.

class Report {
 public:
  explicit Report(const fs::path& out) : out_(out), data_(out / "data") { fs::create_directories(data_); }

  std::ostringstream md;

  fs::path data(const std::string& file) const { return data_ / file; }

  // A file stem not used yet by this report.
  std::string unique(const std::string& stem) {
    std::string s = stem;
    for (int k = 2; used_.count(s); ++k) s = stem + "-" + std::to_string(k);
    used_.insert(s);
    return s;
  }

  // Draws the figure and links it: the PNG inline, one line on what to look at, the SVG beside it.
  void figure(const Figure& f, const std::string& look_at) {
    gnuplot::render(f, data_);
    const std::string alt = f.panels.size() == 1 ? f.panels[0].title : f.title;
    md << "![" << cell_text(alt, 200) << "](" << f.name << ".png)\n\n" << look_at << " [SVG](" << f.name << ".svg)\n\n";
  }

  void write_index() const { write_file_atomically((out_ / "index.md").string(), md.str()); }

 private:
  fs::path out_, data_;
  std::set<std::string> used_;
};

// Problems in the order of their first run, with a unique display name.
struct ProblemList {
  std::vector<std::string> keys;
  std::map<std::string, std::string> names;
};

ProblemList problems_of(const std::vector<Run>& runs) {
  ProblemList p;
  std::map<std::string, int> name_count;
  for (const Run& r : runs)
    if (!p.names.count(r.problem_key)) {
      p.keys.push_back(r.problem_key);
      p.names[r.problem_key] = r.problem;
      ++name_count[r.problem];
    }
  for (auto& [key, name] : p.names)  // one name, several contents: tell them apart by hash
    if (name_count[name] > 1 && key != name) name += " (" + key.substr(0, 8) + ")";
  return p;
}

// ---------------------------------------------------------------------------------------------
// Overview: provenance, statuses, every run in one table.

void section_overview(Report& rep, const json& doc, const std::string& results_name, const std::vector<Run>& runs,
                      std::size_t skipped) {
  auto& md = rep.md;
  md << "# Report: " << results_name << "\n\n"
     << "Written by `rrbench report`. Plots are drawn by gnuplot: each PNG is shown, its SVG linked; the scripts and "
        "data are in `data/` (`gnuplot NAME.gp` in that folder draws one again). Failures are runs whose status is "
        "not `ok` (including `crash` and `time_limit` cells of a suite, whose summary may be missing).\n\n";
  if (const json* p = member(doc, "provenance"); p && p->is_object())
    md << "Provenance: " << text_at(*p, "program", "rrbench") << " " << text_at(*p, "version", "?") << " (commit "
       << text_at(*p, "git_commit", "?") << "), " << text_at(*p, "date", "?") << ", " << text_at(*p, "compiler", "?")
       << ", " << text_at(*p, "build_type", "?") << ", CPU " << text_at(*p, "cpu_model", "?") << ".\n\n";
  std::set<std::string> machines;
  for (const Run& r : runs)
    if (const json* p = member(*r.doc, "provenance"))
      machines.insert(text_at(*p, "version", "?") + " (commit " + text_at(*p, "git_commit", "?") + ") on " +
                      text_at(*p, "cpu_model", "?"));
  if (machines.size() > 1) {
    md << "The runs come from " << machines.size() << " builds or machines:";
    for (const auto& m : machines) md << " " << m << ";";
    md << " timings are comparable only within one.\n\n";
  }
  std::map<std::string, int> statuses;
  int not_comparable = 0;
  for (const Run& r : runs) {
    ++statuses[r.status];
    not_comparable += r.timing_comparable ? 0 : 1;
  }
  md << count(runs.size(), "run") << " on " << count(problems_of(runs).keys.size(), "problem") << "; statuses:";
  for (const auto& [s, n] : statuses) md << " " << s << " " << n << ";";
  md << "\n\n";
  if (skipped == 1)
    md << "1 entry of `runs` is not an object and is left out.\n\n";
  else if (skipped)
    md << skipped << " entries of `runs` are not objects and are left out.\n\n";
  if (not_comparable)
    md << "**" << not_comparable << " runs ran beside other cells (`timing_comparable: false`): their times per step "
       << "are not comparable with each other or with serial runs.**\n\n";
  md << "## Runs\n\n"
     << "| # | problem | dof | method | status | eps mean | beta mean | peak abs(tau') | path err max (m) "
        "| us/step median | series | message |\n|---:|---|---:|---|---|---:|---:|---:|---:|---:|---|---|\n";
  for (const Run& r : runs)
    md << "| " << r.index << " | " << cell_text(r.problem) << " | " << (r.dof ? std::to_string(r.dof) : "-") << " | "
       << cell_text(r.display()) << " | " << cell_text(r.status) << " | " << fmt(r.eps_mean) << " | "
       << fmt(r.beta_mean) << " | " << fmt(r.peak) << " | " << fmt(r.path_error_max, 3) << " | " << fmt(r.time_us, 3)
       << " | " << (r.series ? "yes" : "no") << " | " << cell_text(r.message) << " |\n";
  md << "\n";
}

// ---------------------------------------------------------------------------------------------
// Across problems: per method (label) success, load sharing, accuracy, time per step as a shifted
// geometric mean with failures penalised, and Dolan-More performance profiles.

// One run of each (method, problem): the first in the document.
using RunTable = std::map<std::string, std::map<std::string, const Run*>>;  // label -> problem key -> run

RunTable run_table(const std::vector<Run>& runs) {
  RunTable t;
  for (const Run& r : runs) t[r.label].emplace(r.problem_key, &r);
  return t;
}

// Steps of a full run of the problem: the most steps of an ok run of the same kind, else of any run.
double expected_steps(const Run& failed, const std::vector<Run>& runs) {
  double best = kNaN;
  for (int pass = 0; pass < 2 && !std::isfinite(best); ++pass)
    for (const Run& r : runs)
      if (r.problem_key == failed.problem_key && std::isfinite(r.steps) && r.steps > 0 &&
          (pass == 1 || (r.ok && r.kind == failed.kind)))
        best = std::isfinite(best) ? std::max(best, r.steps) : r.steps;
  return best;
}

// The time per step a failure counts as: its time limit spread over a full run's steps
// (limit / repeat / steps) when the run records a limit; otherwise kPenaltyFactor times the worst
// time per step of an ok run on that problem (on any problem if none). NaN when nothing was timed.
double failure_time_us(const Run& failed, const std::vector<Run>& runs) {
  if (std::isfinite(failed.time_limit_s)) {
    const double steps = expected_steps(failed, runs);
    if (std::isfinite(steps)) return failed.time_limit_s * 1e6 / failed.repeat / steps;
  }
  double worst = kNaN;
  for (int pass = 0; pass < 2 && !std::isfinite(worst); ++pass)
    for (const Run& r : runs)
      if (r.ok && std::isfinite(r.time_us) && (pass == 1 || r.problem_key == failed.problem_key))
        worst = std::isfinite(worst) ? std::max(worst, r.time_us) : r.time_us;
  return kPenaltyFactor * worst;
}

struct Profile {
  std::string metric, unit, name;
  std::map<std::string, std::vector<double>> ratios;  // label -> ratio per problem (inf: not solved)
  double max_finite = 1;
};

// Dolan and More (2002): r_ps = m_ps / min_s m_ps over the methods that solved p; a failure, or
// no run of the method on p, is never solved (r = inf). Problems: every problem with a run.
Profile performance_profile(const RunTable& table, const ProblemList& problems, double Run::*metric) {
  Profile pr;
  for (const auto& key : problems.keys) {
    double best = kInf;
    for (const auto& [label, by_problem] : table) {
      const auto it = by_problem.find(key);
      if (it != by_problem.end() && it->second->ok && std::isfinite(it->second->*metric) && it->second->*metric >= 0)
        best = std::min(best, it->second->*metric);
    }
    for (const auto& [label, by_problem] : table) {
      const auto it = by_problem.find(key);
      double ratio = kInf;
      if (it != by_problem.end() && it->second->ok && std::isfinite(it->second->*metric) && it->second->*metric >= 0)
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
  for (double tau : kProfileTaus) md << " rho(" << fmt(tau) << ") |";
  md << " solved |\n|---|";
  for (std::size_t i = 0; i <= std::size(kProfileTaus); ++i) md << "---:|";
  md << "\n";
  for (const auto& [label, ratios] : pr.ratios) {
    md << "| " << cell_text(label) << " |";
    for (double tau : kProfileTaus) md << " " << fixed(profile_at(ratios, tau)) << " |";
    md << " " << fixed(profile_at(ratios, kInf)) << " |\n";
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
  p.settings = {"set xrange [1:" + fmt(xmax, 6) + "]", "set yrange [0:1.05]", "set key outside right top"};
  std::size_t i = 0;
  for (const auto& [label, ratios] : pr.ratios) {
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
    const std::string file = f.name + "-" + slug(label) + ".dat";
    gnuplot::write_data(rep.data(file), {"tau", "rho"}, {x, y});
    p.lines.push_back({file, "1:2", "", label, line_style(i++, "steps")});
  }
  f.panels = {p};
  rep.figure(f,
             "Higher and further left is better; where a curve starts at tau = 1 is how often the method is the "
             "best, where it ends how often it succeeds.");
}

void across_table(Report& rep, const RunTable& table, const std::vector<Run>& runs) {
  auto& md = rep.md;
  md << "## Across problems\n\n"
     << "One row per method as labelled in the runs (the first run of each method on each problem). Success: status "
        "`ok`. Mean beta (mean over the ok runs of each run's mean beta), peak abs(tau') and max path error (largest "
        "over the ok runs) use ok runs only. Time per step: the shifted geometric mean exp(mean(ln(t + s))) - s of "
        "the runs' median times per step, shift s = "
     << fmt(kTimeShiftUs) << " us, over the problems each method ran on, with every failure counted at a penalty: "
     << "its time limit spread over a full run (limit / repeat / steps of an ok run of the same kind on that problem) "
        "when the run records a limit (a suite cell's `time_limit_s`), otherwise "
     << fmt(kPenaltyFactor)
     << " times the worst time per step of an ok run on that problem (of any problem when "
        "none succeeded there). x fastest: that mean over the smallest of the column.\n\n";
  std::map<std::string, double> sgm;
  std::map<std::string, int> penalised;
  bool all_comparable = true;
  for (const auto& [label, by_problem] : table) {
    std::vector<double> times;
    for (const auto& [key, r] : by_problem) {
      all_comparable = all_comparable && r->timing_comparable;
      double t = r->ok ? r->time_us : failure_time_us(*r, runs);
      if (!r->ok && std::isfinite(t)) ++penalised[label];
      if (std::isfinite(t)) times.push_back(t);
    }
    sgm[label] = shifted_geometric_mean(times, kTimeShiftUs);
  }
  double fastest = kInf;
  for (const auto& [label, v] : sgm)
    if (std::isfinite(v)) fastest = std::min(fastest, v);
  md << "| method | problems | ok | success | mean beta | peak abs(tau') | max path err (m) | time/step SGM (us) "
        "| x fastest | failures at penalty |\n|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& [label, by_problem] : table) {
    int ok = 0;
    double beta_sum = 0, peak = kNaN, err = kNaN;
    int beta_n = 0;
    for (const auto& [key, r] : by_problem) {
      if (!r->ok) continue;
      ++ok;
      if (std::isfinite(r->beta_mean)) {
        beta_sum += r->beta_mean;
        ++beta_n;
      }
      if (std::isfinite(r->peak)) peak = std::isfinite(peak) ? std::max(peak, r->peak) : r->peak;
      if (std::isfinite(r->path_error_max))
        err = std::isfinite(err) ? std::max(err, r->path_error_max) : r->path_error_max;
    }
    const double n = static_cast<double>(by_problem.size());
    md << "| " << cell_text(label) << " | " << by_problem.size() << " | " << ok << " | " << fixed(100.0 * ok / n, 0)
       << "% | " << fmt(beta_n ? beta_sum / beta_n : kNaN) << " | " << fmt(peak) << " | " << fmt(err, 3) << " | "
       << fmt(sgm[label]) << " | " << fmt(sgm[label] / fastest, 3) << " | " << penalised[label] << " |\n";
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
    const bool all =
        std::all_of(common.keys.begin(), common.keys.end(), [&](const auto& k) { return runs_of.count(k); });
    if (all)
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

void section_across_problems(Report& rep, const std::vector<Run>& runs) {
  const RunTable table = run_table(runs);
  if (table.empty()) return;
  across_table(rep, table, runs);
  profiles(rep, table, problems_of(runs));
}

// ---------------------------------------------------------------------------------------------
// Scaling: median time per step against the number of joints, a power law fitted on logs.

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

void section_scaling(Report& rep, const std::vector<Run>& runs) {
  // label -> dof -> times per step of the runs that took at least kScalingMinSteps steps. A run that
  // ended early (diverged, singular, at its time limit) still measured the cost of the steps it
  // took, which is what this section is about; such runs are counted in the table.
  constexpr double kScalingMinSteps = 10;
  std::map<std::string, std::map<int, std::vector<double>>> by_label;
  std::map<std::string, std::set<std::string>> problems;
  std::map<std::string, int> not_ok;
  for (const Run& r : runs)
    if (r.dof > 0 && std::isfinite(r.time_us) && r.time_us > 0 && r.kind != "whole_path" &&
        std::isfinite(r.steps) && r.steps >= kScalingMinSteps) {
      by_label[r.label][r.dof].push_back(r.time_us);
      problems[r.label].insert(r.problem_key);
      if (!r.ok) ++not_ok[r.label];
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
  Figure f;
  f.name = rep.unique("scaling-time-per-step");
  f.width = 1100;
  f.height = 640;
  Panel p;
  p.title = "Time per step against the number of joints (points: measured, thin lines: fitted power law)";
  p.xlabel = "number of joints n";
  p.ylabel = "median time per step (us)";
  p.logx = 10;
  p.logy = 10;
  p.settings = {"set key outside right top"};
  std::size_t i = 0;
  std::set<double> all_dofs;
  for (const auto& [label, dofs] : by_label) {
    if (dofs.size() < 2) continue;
    std::vector<double> n, t;
    for (const auto& [dof, times] : dofs) {
      n.push_back(dof);
      t.push_back(median(times));
    }
    const PowerLaw law = fit_power_law(n, t);
    const double exponent = law.exponent;
    std::vector<double> fit;
    for (double v : n) fit.push_back(law.c * std::pow(v, exponent));
    md << "| " << cell_text(label) << " | " << n.size() << " | " << fixed(exponent, 2) << " | " << fmt(t.front(), 3)
       << " | " << fmt(t.back(), 3) << " | " << not_ok[label] << " |\n";
    const std::string file = f.name + "-" + slug(label) + ".dat";
    gnuplot::write_data(rep.data(file), {"n", "median_us", "fitted_us"}, {n, t, fit});
    p.lines.push_back(
        {file, "1:2", "", label + " (p = " + fixed(exponent, 2) + ")", line_style(i, "points") + " pt 7 ps 1"});
    p.lines.push_back({file, "1:3", "", "", "lines lw 1 lc rgb '" + color(i) + "' dt 2"});
    all_dofs.insert(n.begin(), n.end());
    ++i;
  }
  md << "\n";
  std::string tics = "set xtics (";
  for (double d : all_dofs) tics += (tics.back() == '(' ? "" : ", ") + fmt(d);
  p.settings.push_back(tics + ")");
  p.settings.push_back("set xrange [" + fmt(*all_dofs.begin() / 1.2) + ":" + fmt(*all_dofs.rbegin() * 1.2) + "]");
  f.panels = {p};
  rep.figure(f,
             "The slope of each line is the method's cost exponent in the number of joints (p = 1: linear); "
             "vertical gaps are constant factors.");
}

// ---------------------------------------------------------------------------------------------
// Sweeps: runs of one method on one problem that differ in exactly one numeric option.

struct SweepLine {
  std::string fixed;                                  // the other options where lines differ, "k=0.9"
  json rest;                                          // every other option value
  std::vector<std::pair<double, const Run*>> points;  // by option value
};

struct Sweep {
  std::string problem_key, problem, solver, option;
  std::vector<SweepLine> lines;
};

std::vector<Sweep> find_sweeps(const std::vector<Run>& runs) {
  // By problem and method (not kind: a crashed suite cell's kind is "unknown").
  std::map<std::string, std::vector<const Run*>> groups;
  std::vector<std::string> order;
  for (const Run& r : runs) {
    const std::string key = r.problem_key + "\n" + r.solver;
    if (!groups.count(key)) order.push_back(key);
    groups[key].push_back(&r);
  }
  std::vector<Sweep> sweeps;
  for (const auto& key : order) {
    const auto& group = groups[key];
    if (group.size() < 2) continue;
    std::set<std::string> names;
    for (const Run* r : group)
      for (const auto& [k, v] : r->options.items()) names.insert(k);
    for (const auto& option : names) {
      std::map<std::string, SweepLine> lines;  // by the other options
      std::vector<std::string> line_order;
      for (const Run* r : group) {
        const auto it = r->options.find(option);
        if (it == r->options.end() || !it->is_number()) continue;
        json rest = r->options;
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
      Sweep s{group.front()->problem_key, group.front()->problem, group.front()->solver, option, {}};
      for (const auto& rk : line_order)
        if (lines[rk].points.size() >= 2) {
          std::sort(lines[rk].points.begin(), lines[rk].points.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
          s.lines.push_back(std::move(lines[rk]));
        }
      if (s.lines.empty()) continue;
      // Name each line by the options in which the lines differ.
      for (auto& line : s.lines) {
        for (const auto& [k, v] : line.rest.items()) {
          bool varies = false;
          for (const auto& other : s.lines) varies = varies || !other.rest.contains(k) || other.rest[k] != v;
          if (varies) line.fixed += (line.fixed.empty() ? "" : ", ") + k + "=" + option_text(v);
        }
      }
      sweeps.push_back(std::move(s));
    }
  }
  return sweeps;
}

struct StartModification {
  double t = kNaN, iterations = kNaN, beta_after = kNaN;
  bool converged = false;
};

// The run's first "modification" event (for TMA: the loop at the start of the path).
std::optional<StartModification> first_modification(const Run& r) {
  const json* events = member(*r.doc, "events");
  if (!events || !events->is_array()) return std::nullopt;
  for (const json& e : *events)
    if (text_at(e, "type") == "modification") {
      StartModification m;
      m.t = number_at(e, {"t"});
      m.iterations = number_at(e, {"data", "iterations"});
      m.beta_after = number_at(e, {"data", "beta_after"});
      const json* c = member(e, "data") ? member(e["data"], "converged") : nullptr;
      m.converged = c && c->is_boolean() && c->get<bool>();
      return m;
    }
  return std::nullopt;
}

std::string sweep_title(const Sweep& s) { return s.problem + ", " + s.solver + " over " + s.option; }

bool use_log_x(const Sweep& s) {
  if (s.solver == "weighted-pinv" && s.option == "w") return true;
  double lo = kInf, hi = 0;
  for (const auto& l : s.lines)
    for (const auto& [v, r] : l.points) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return lo > 0 && hi / lo >= 10;
}

std::string line_title(const Sweep& s, const SweepLine& l) { return l.fixed.empty() ? s.solver : l.fixed; }

void sweep_figure(Report& rep, const Sweep& s) {
  Figure f;
  f.name = rep.unique("sweep-" + slug(s.problem) + "-" + slug(s.solver) + "-" + slug(s.option));
  f.title = sweep_title(s) + " (ok runs)";
  f.width = 1200;
  f.height = 520;
  f.cols = 2;
  Panel err, beta;
  err.title = "max path error";
  err.ylabel = "max |f(q) - X_des| (m)";
  err.logy = 10;
  beta.title = "mean deviation index beta";
  beta.ylabel = "mean beta (1)";
  bool clamped = false;
  for (Panel* p : {&err, &beta}) {
    p->xlabel = s.option + (use_log_x(s) ? " (log scale)" : "");
    p->logx = use_log_x(s) ? 10 : 0;
  }
  std::size_t i = 0;
  for (const auto& line : s.lines) {
    std::vector<double> x, e, b;
    for (const auto& [v, r] : line.points)
      if (r->ok) {
        x.push_back(v);
        clamped = clamped || r->path_error_max <= 0;
        e.push_back(std::max(r->path_error_max, kPathErrorFloor));
        b.push_back(r->beta_mean);
      }
    if (x.empty()) {
      ++i;
      continue;
    }
    const std::string file = f.name + "-" + std::to_string(i) + ".dat";
    gnuplot::write_data(rep.data(file), {s.option, "path_error_max_m", "beta_mean"}, {x, e, b});
    err.lines.push_back({file, "1:2", "", line_title(s, line), line_style(i, "linespoints") + " pt 7"});
    beta.lines.push_back({file, "1:3", "", line_title(s, line), line_style(i, "linespoints") + " pt 7"});
    ++i;
  }
  if (err.lines.empty()) {
    rep.md << "No ok run in this sweep: nothing to plot.\n\n";
    return;
  }
  if (clamped) err.title += " (zeros drawn at " + fmt(kPathErrorFloor) + " m)";
  f.panels = {err, beta};
  rep.figure(f, "How tracking (left) and load sharing (right) trade off as " + s.option +
                    " changes; lower is better in both panels.");
}

// r against the loop's steps and beta after the first modification: the paper's Table 2 as a plot.
void table2_figure(Report& rep, const Sweep& s) {
  Figure f;
  f.name = rep.unique("table2-" + slug(s.problem) + "-" + slug(s.solver) + "-" + slug(s.option));
  f.title = s.problem + ", " + s.solver + ": the first modification (at the start) against the band half-width r";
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
    steps.lines.push_back({file, "1:2", "", title, line_style(i, "linespoints") + " pt 7"});
    beta.lines.push_back({file, "1:3", "", title, line_style(i, "linespoints") + " pt 7"});
    if (any_unconverged) {
      steps.lines.push_back({file, "1:($4 > 0 ? NaN : $2)", "", "", "points pt 6 ps 2 lc rgb 'black'"});
      beta.lines.push_back({file, "1:($4 > 0 ? NaN : $3)", "", "", "points pt 6 ps 2 lc rgb 'black'"});
    }
    ++i;
  }
  if (steps.lines.empty()) return;
  if (s.problem == kPaperProblem) {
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
  }
  f.panels = {steps, beta};
  std::string look = "A wider band (larger r) should take fewer loop steps at a higher beta, as in the paper";
  if (any_unconverged) look += "; circled points: the loop did not reach the band";
  if (not_at_start) look += "; some first modifications are not at t = 0";
  rep.figure(f, look + ".");
}

void section_sweeps(Report& rep, const std::vector<Sweep>& sweeps) {
  if (sweeps.empty()) return;
  auto& md = rep.md;
  md << "## Sweeps\n\n"
     << "Runs of one method on one problem that differ in exactly one numeric option (every resolved option value "
        "compared). Plots use the ok runs; the tables list every run.\n\n";
  for (const Sweep& s : sweeps) {
    md << "### " << cell_text(sweep_title(s), 200) << "\n\n| " << cell_text(s.option)
       << " | other options | status | path err max (m) | mean beta | peak abs(tau') |\n"
       << "|---:|---|---|---:|---:|---:|\n";
    for (const auto& line : s.lines)
      for (const auto& [v, r] : line.points)
        md << "| " << fmt(v, 6) << " | " << cell_text(line.fixed.empty() ? "-" : line.fixed) << " | "
           << cell_text(r->status) << " | " << fmt(r->path_error_max, 3) << " | " << fmt(r->beta_mean) << " | "
           << fmt(r->peak) << " |\n";
    md << "\n";
    sweep_figure(rep, s);
    if (s.solver == "tma" && s.option == "r") table2_figure(rep, s);
  }
}

// ---------------------------------------------------------------------------------------------
// The paper's Tables 1 and 2 beside the paper's printed values.

bool is_paper_tma(const Run& r) {
  return r.problem == kPaperProblem && r.solver == "tma" && !r.optimised_start && member(*r.doc, "events");
}

void section_paper_tables(Report& rep, const std::vector<Run>& runs, const std::vector<Sweep>& sweeps) {
  const json defaults = default_options("tma");
  const double default_r = defaults.contains("r") && defaults["r"].is_number() ? defaults["r"].get<double>() : 0.23;
  // Table 1: the TMA run at the default r, preferring one with every option at its default.
  const Run* t1 = nullptr;
  for (const Run& r : runs)
    if (is_paper_tma(r) && number(member(r.options, "r")) == default_r &&
        (!t1 || (r.options == defaults && t1->options != defaults)))
      t1 = &r;
  // Table 2: an r sweep of TMA on the paper's problem, preferring the line with the other options at defaults.
  const Sweep* t2 = nullptr;
  const SweepLine* t2_line = nullptr;
  json rest_defaults = defaults;
  rest_defaults.erase("r");
  for (const Sweep& s : sweeps)
    if (s.problem == kPaperProblem && s.solver == "tma" && s.option == "r")
      for (const auto& line : s.lines) {
        if (!is_paper_tma(*line.points.front().second)) continue;
        if (!t2_line || line.rest == rest_defaults ||
            (t2_line->rest != rest_defaults && line.points.size() > t2_line->points.size())) {
          t2 = &s;
          t2_line = &line;
        }
      }
  if (!t1 && !t2) return;
  auto& md = rep.md;
  md << "## The paper's tables (Sadigh and Tahmasian)\n\n";
  if (t1) {
    md << "### Table 1: eps and beta before and after each TMA modification (" << cell_text(t1->label)
       << ", r = " << fmt(default_r) << ")\n\n"
       << "Side by side by order, not by time: the suite's modifications happen at other times than the paper's "
          "(its torque limits are the suite's reading, README). Shown: every modification that reached the band and "
          "the first two that did not (at most 12).\n\n"
       << "| # | t (s) | eps before | beta before | eps after | beta after | loop steps | reached the band "
          "| paper t (s) | paper eps before | paper beta before | paper eps after | paper beta after |\n"
       << "|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n";
    int total = 0, unconverged = 0;
    std::size_t rows = 0;
    double first_unconverged = kNaN;
    for (const json& e : (*t1->doc)["events"]) {
      if (text_at(e, "type") != "modification") continue;
      ++total;
      const json* c = member(e, "data") ? member(e["data"], "converged") : nullptr;
      const bool conv = c && c->is_boolean() && c->get<bool>();
      if (!conv && ++unconverged == 1) first_unconverged = number_at(e, {"t"});
      if (rows >= 12 || (!conv && unconverged > 2)) continue;
      md << "| " << rows + 1 << " | " << fixed(number_at(e, {"t"})) << " | "
         << fixed(number_at(e, {"data", "eps_before"})) << " | " << fixed(number_at(e, {"data", "beta_before"}))
         << " | " << fixed(number_at(e, {"data", "eps_after"})) << " | " << fixed(number_at(e, {"data", "beta_after"}))
         << " | " << fmt(number_at(e, {"data", "iterations"})) << " | " << (conv ? "yes" : "no") << " | ";
      if (rows < std::size(kTable1)) {
        const auto& p = kTable1[rows];
        md << fixed(p.t) << " | " << fixed(p.eps_before) << " | " << fixed(p.beta_before) << " | " << fixed(p.eps_after)
           << " | " << fixed(p.beta_after) << " |\n";
      } else {
        md << " | | | | |\n";
      }
      ++rows;
    }
    for (; rows < std::size(kTable1); ++rows) {
      const auto& p = kTable1[rows];
      md << "| " << rows + 1 << " | | | | | | | | " << fixed(p.t) << " | " << fixed(p.eps_before) << " | "
         << fixed(p.beta_before) << " | " << fixed(p.eps_after) << " | " << fixed(p.beta_after) << " |\n";
    }
    md << "\n" << total << " modifications in all, " << unconverged << " of which did not reach the band";
    if (std::isfinite(first_unconverged)) md << " (the first at t = " << fixed(first_unconverged) << " s)";
    md << "; run status " << cell_text(t1->status) << ". The paper has six, all reaching the band.\n\n";
  }
  if (t2) {
    md << "### Table 2: band half-width r against loop steps and beta at the start\n\n"
       << "The first modification of each run ("
       << cell_text(t2_line->fixed.empty() ? "the other options the same in every run" : t2_line->fixed)
       << "); plotted under Sweeps (" << cell_text(sweep_title(*t2)) << ").\n\n"
       << "| r | loop steps (suite) | beta after (suite) | reached the band | t (s) | loop steps (paper) "
          "| beta (paper) |\n"
       << "|---:|---:|---:|---|---:|---:|---:|\n";
    std::set<double> rs;
    for (const auto& [v, r] : t2_line->points) rs.insert(v);
    for (const auto& p : kTable2) rs.insert(p.r);
    for (double rv : rs) {
      md << "| " << fmt(rv) << " | ";
      const auto it = std::find_if(t2_line->points.begin(), t2_line->points.end(),
                                   [&](const auto& p) { return std::abs(p.first - rv) < 1e-12; });
      const auto m = it != t2_line->points.end() ? first_modification(*it->second) : std::nullopt;
      if (m)
        md << fmt(m->iterations) << " | " << fixed(m->beta_after) << " | " << (m->converged ? "yes" : "no") << " | "
           << fixed(m->t) << " | ";
      else
        md << "- | - | - | - | ";
      const auto* p = std::find_if(std::begin(kTable2), std::end(kTable2),
                                   [&](const paper::Start& q) { return std::abs(q.r - rv) < 1e-12; });
      if (p != std::end(kTable2))
        md << p->steps << " | " << fixed(p->beta, 4) << " |\n";
      else
        md << "- | - |\n";
    }
    md << "\n";
  }
}

// ---------------------------------------------------------------------------------------------
// Histories: per run, and the methods against each other per problem.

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
};

std::string using_cols(int x, int y) { return std::to_string(x) + ":" + std::to_string(y); }

// Writes data/history-NAME.dat; returns how many nodes had a path error at or below the floor (drawn there).
std::size_t write_history(Report& rep, const Run& r) {
  const json& s = *r.series;
  const std::size_t nodes = s["t"].size();
  const int n = r.joints;
  std::vector<std::vector<double>> cols(static_cast<std::size_t>(2 * n + 5), std::vector<double>(nodes));
  std::vector<std::string> header{"t_s"};
  for (int i = 0; i < n; ++i) header.push_back("tau_norm_" + std::to_string(i + 1));
  for (const char* h : {"eps", "beta", "path_error_m_floored", "peak_abs_tau_norm"}) header.push_back(h);
  for (int i = 0; i < n; ++i) header.push_back("q_" + std::to_string(i + 1) + "_deg");
  const HistoryColumns c{n};
  std::size_t floored = 0;
  auto col = [&](int one_based) -> std::vector<double>& { return cols[static_cast<std::size_t>(one_based - 1)]; };
  for (std::size_t k = 0; k < nodes; ++k) {
    col(c.t())[k] = number(&s["t"][k]);
    double peak = kNaN;
    for (int i = 0; i < n; ++i) {
      const double tn = number(&s["tau_norm"][k][static_cast<std::size_t>(i)]);
      col(c.tau(i))[k] = tn;
      if (std::isfinite(tn)) peak = std::isfinite(peak) ? std::max(peak, std::abs(tn)) : std::abs(tn);
      col(c.q(i))[k] = number(&s["q"][k][static_cast<std::size_t>(i)]) * 180.0 / std::numbers::pi;
    }
    col(c.eps())[k] = number(&s["eps"][k]);
    col(c.beta())[k] = number(&s["beta"][k]);
    const double e = number(&s["path_error"][k]);
    if (e <= kPathErrorFloor) ++floored;
    col(c.path_error())[k] = std::isfinite(e) ? std::max(e, kPathErrorFloor) : e;
    col(c.peak())[k] = peak;
  }
  gnuplot::write_data(rep.data("history-" + r.name + ".dat"), header, cols);
  return floored;
}

// The run's modification events (t, beta before, beta after); false when there are none.
bool write_modifications(Report& rep, const Run& r) {
  const json* events = member(*r.doc, "events");
  if (!events || !events->is_array()) return false;
  std::vector<double> t, before, after;
  for (const json& e : *events)
    if (text_at(e, "type") == "modification") {
      t.push_back(number_at(e, {"t"}));
      before.push_back(number_at(e, {"data", "beta_before"}));
      after.push_back(number_at(e, {"data", "beta_after"}));
    }
  if (t.empty()) return false;
  gnuplot::write_data(rep.data("history-" + r.name + "-modifications.dat"), {"t_s", "beta_before", "beta_after"},
                      {t, before, after});
  return true;
}

std::string floor_note(std::size_t floored) {
  return floored ? " (" + count(floored, "node") + " at or below " + fmt(kPathErrorFloor) + " m drawn there)" : "";
}

void history_figure(Report& rep, const Run& r, std::size_t floored) {
  const HistoryColumns c{r.joints};
  const std::string file = "history-" + r.name + ".dat";
  Figure f;
  f.name = rep.unique("history-" + r.name);
  f.title = r.problem + " / " + r.display() + " (status " + r.status + ")";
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
  if (write_modifications(rep, r))
    load.lines.push_back({"history-" + r.name + "-modifications.dat", "1:3", "", "beta after a modification",
                          "points pt 7 ps 0.4 lc rgb '" + color(2) + "'"});
  err.title = "path error" + floor_note(floored);
  err.ylabel = "|f(q) - X_des| (m)";
  err.logy = 10;
  err.lines = {{file, using_cols(c.t(), c.path_error()), "", "", line_style(0)}};
  q.title = "joint angles";
  q.ylabel = "q_i (deg)";
  for (int i = 0; i < r.joints; ++i)
    q.lines.push_back({file, using_cols(c.t(), c.q(i)), "", "joint " + std::to_string(i + 1),
                       line_style(static_cast<std::size_t>(i))});
  for (Panel* p : {&tau, &load, &err, &q}) p->xlabel = "t (s)";
  f.panels = {tau, load, err, q};
  rep.figure(f,
             "Torques against their limits (top left), how evenly they are shared (top right: beta = 0 is an even "
             "share), tracking (bottom left) and the motion (bottom right)" +
                 std::string(floored ? "; path error zeros are drawn at " + fmt(kPathErrorFloor) + " m" : "") + ".");
}

struct Overlay {
  std::string name, title, ylabel, look_at;
  int (HistoryColumns::*column)() const;
  bool log;
};

void overlay_figures(Report& rep, const std::string& problem, const std::vector<const Run*>& runs, bool floored) {
  const Overlay overlays[] = {
      {"beta", "deviation index beta", "beta (1)",
       "Lower is a more even load share; compare the methods' levels over the path.", &HistoryColumns::beta, false},
      {"eps", "mean load eps", "eps (1)", "The mean normalised load each method carries for the same motion.",
       &HistoryColumns::eps, false},
      {"peak", "peak normalised torque max_i |tau'_i|", "max_i |tau'_i| (1, log scale)",
       "Above 1 a torque exceeds its limit; growth over time is the Hollerbach-Suh whiplash.", &HistoryColumns::peak,
       true},
      {"path-error", "path error", "|f(q) - X_des| (m, log scale)",
       "Exact methods sit at rounding level; approximate ones (weighted-pinv) show their tracking error.",
       &HistoryColumns::path_error, true}};
  for (const Overlay& o : overlays) {
    Figure f;
    f.name = rep.unique("overlay-" + slug(problem) + "-" + o.name);
    f.width = 1100;
    f.height = 600;
    Panel p;
    p.title =
        problem + ": " + o.title + " for every method" +
        (o.column == &HistoryColumns::path_error && floored ? " (zeros drawn at " + fmt(kPathErrorFloor) + " m)" : "");
    p.xlabel = "t (s)";
    p.ylabel = o.ylabel;
    p.logy = o.log ? 10 : 0;
    p.settings = {"set key outside right top"};
    if (!o.log) p.settings.push_back("set yrange [0:*]");
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const HistoryColumns c{runs[i]->joints};
      const std::size_t nodes = (*runs[i]->series)["t"].size();
      p.lines.push_back({"history-" + runs[i]->name + ".dat", using_cols(c.t(), (c.*o.column)()), "",
                         runs[i]->display(), line_style(i, "lines", std::max<std::size_t>(1, nodes / 12))});
    }
    f.panels = {p};
    rep.figure(f, o.look_at);
  }
}

// Of each method's runs, the one at its default options, else the first.
std::vector<const Run*> one_per_method(const std::vector<const Run*>& runs) {
  std::vector<const Run*> out;
  std::map<std::string, std::size_t> at;
  for (const Run* r : runs) {
    const auto it = at.find(r->solver);
    if (it == at.end()) {
      at.emplace(r->solver, out.size());
      out.push_back(r);
    } else if (out[it->second]->options != default_options(r->solver) && r->options == default_options(r->solver)) {
      out[it->second] = r;
    }
  }
  return out;
}

void section_histories(Report& rep, const std::vector<Run>& runs) {
  const ProblemList problems = problems_of(runs);
  bool any = false;
  for (const Run& r : runs) any = any || r.series;
  if (!any) return;
  auto& md = rep.md;
  md << "## Histories\n\n"
     << "Runs recorded with series (`--series`), per problem: first the methods against each other, then each run. "
        "Path errors are drawn on logarithmic axes, with exact zeros drawn at "
     << fmt(kPathErrorFloor) << " m.\n\n";
  for (const auto& key : problems.keys) {
    std::vector<const Run*> with_series;
    for (const Run& r : runs)
      if (r.problem_key == key && r.series) with_series.push_back(&r);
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
      md << "#### " << cell_text(with_series[i]->display(), 200) << "\n\n";
      history_figure(rep, *with_series[i], floored[i]);
    }
  }
  std::size_t without = 0;
  for (const Run& r : runs) without += r.series ? 0 : 1;
  if (without) md << without << " runs have no (usable) series and appear in the tables only.\n\n";
}

}  // namespace

void write_report(const ResultsDocument& document, const std::string& results_name, const std::string& out_dir) {
  json results = document_to_json(document);
  for (std::size_t i = 0; i < document.runs.size(); ++i)
    if (!document.runs[i].series.empty()) results["runs"][i]["series"] = series_to_json(document.runs[i].series);
  const json* runs_json = member(results, "runs");
  if (!runs_json || !runs_json->is_array())
    throw std::runtime_error(results_name + ": expected a results document {schema_version, provenance, runs: [...]}");
  std::size_t skipped = 0;
  const std::vector<Run> runs = read_runs(*runs_json, skipped);
  Report rep{fs::path(out_dir)};
  const std::vector<Sweep> sweeps = find_sweeps(runs);
  section_overview(rep, results, results_name, runs, skipped);
  section_across_problems(rep, runs);
  section_scaling(rep, runs);
  section_paper_tables(rep, runs, sweeps);
  section_sweeps(rep, sweeps);
  section_histories(rep, runs);
  rep.write_index();
}

}  // namespace rrb
