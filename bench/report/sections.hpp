// What the report's sections share (private to bench/report/): the runs with what the report
// derives from each record, the report being written, formatting, and the per-method styles.
// Each section is one file: overview.cpp, across_problems.cpp, gaps.cpp, arms.cpp, scaling.cpp, sweeps.cpp,
// histories.cpp, paper_tables.cpp; report.cpp calls them in order.
#pragma once

#include <cstddef>
#include <filesystem>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/record/run_record.hpp"
#include "bench/report/gnuplot.hpp"
#include "problems/io/text.hpp"

namespace rrb::report {

inline const double kNaN = std::numeric_limits<double>::quiet_NaN();
inline const double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kPathErrorFloor = 1e-16;  // m: exact zeros are drawn here on logarithmic axes

// A run as the report sees it: the record, and what the report derives from it once. Summary values
// are NaN for a run that measured nothing (a crashed or killed suite cell).
struct Run {
  const RunRecord* record = nullptr;
  std::size_t index = 0;    // position in the document's runs
  std::string problem_key;  // the problem's SHA-256, else its name
  std::string status;       // to_string(record->status)
  std::string display;      // the label, marked when the method solves the whole path
  std::string stem;         // file stem made by the program from problem and label (safe characters only)
  std::string family;       // the method's family from the registry ("other" when not registered)
  bool ok = false, optimised_start = false;
  double eps_mean = kNaN, beta_mean = kNaN, peak = kNaN, path_error_max = kNaN, time_us = kNaN, steps = kNaN;
  double gap_peak = kNaN, gap_sum_squares = kNaN;  // to the problem's optima (RunRecord::gap), when there are any
  double time_limit_s = kNaN;  // the cell's (or run's) wall-clock limit, when recorded
  bool has_series = false;     // the series is there and consistent (one entry a node everywhere)
  bool has_events = true;      // false: the events are stored beside the results file and were not found
  int joints = 0;              // rows of the series' matrices
  int dof = 0;                 // the problem's joints (the record's, else the series')

  const std::string& label() const { return record->label; }
  const std::string& problem() const { return record->problem; }
  const std::string& method() const { return record->method; }
  const nlohmann::json& options() const { return record->options; }
};

std::vector<Run> derive_runs(const ResultsDocument& doc);

// Problems in the order of their first run, with a unique display name.
struct ProblemList {
  std::vector<std::string> keys;
  std::map<std::string, std::string> names;
};
ProblemList problems_of(const std::vector<Run>& runs);

// Numbers in tables and plot titles: format_cell and format_fixed (problems/io/text.hpp).
std::string cell_text(std::string s, std::size_t max = 90);  // one table cell: no bar, no newline
std::string count(std::size_t n, const std::string& noun);   // "1 problem", "3 problems"
std::string option_text(const nlohmann::json& v);
std::string slug(const std::string& s);  // [A-Za-z0-9.-_] only, at most 60 characters
double median(std::vector<double> v);
double geometric_mean(const std::vector<double>& v);  // of positive values; NaN for none

// Every option value of a method with its defaults, from the registry; empty when unknown.
nlohmann::json default_options(const std::string& method);

// Per-method styles (style.cpp): each method label gets one colour, dash and marker for the whole
// report, in the order the labels first appear in the document.
class Styles {
 public:
  explicit Styles(const std::vector<Run>& runs);
  // A gnuplot `with` clause for the label: `with` is "lines", "steps", "linespoints" or "points";
  // marker_every > 0 adds a marker every that many points to lines (libgd's PNG draws no dashes).
  std::string of(const std::string& label, const std::string& with = "lines", std::size_t marker_every = 0) const;
  std::string colour_of(const std::string& label) const;
  std::size_t index(const std::string& label) const;  // the label's place in the palette
  std::size_t size() const { return index_.size(); }

 private:
  std::map<std::string, std::size_t> index_;
};
// The palette by position (joints of one run, lines of one sweep): at least 16 distinct styles.
std::size_t palette_size();
std::string colour(std::size_t i);
std::string line_style(std::size_t i, const std::string& with = "lines", std::size_t marker_every = 0);

// Groups of curves that coincide: curve i's values within kCoincideRtol of curve j's at every
// point (relative to the larger magnitude of the two curves). Returns groups of indices, in order of
// their first member.
inline constexpr double kCoincideRtol = 1e-6;
std::vector<std::vector<std::size_t>> coinciding(const std::vector<std::vector<double>>& curves);
// "a = b = c" for a group.
std::string joint_title(const std::vector<std::string>& titles, const std::vector<std::size_t>& group);

// The report: index.md being written and the figures linked from it.
class Report {
 public:
  Report(const std::filesystem::path& out, const std::vector<Run>& runs);

  std::ostringstream md;
  const Styles styles;

  std::filesystem::path data(const std::string& file) const { return data_ / file; }
  // A file stem not used yet by this report (stem made by the program: slugs, indices).
  std::string unique(const std::string& stem);
  // Draws the figure and links it: the PNG inline, one line on what to look at, the SVG beside it.
  void figure(const gnuplot::Figure& f, const std::string& look_at);
  void write_index() const;

 private:
  std::filesystem::path out_, data_;
  std::set<std::string> used_;
};

// Sweeps (sweeps.cpp): runs of one method on one problem that differ in exactly one numeric option.
struct SweepLine {
  std::string fixed;                                  // the other options where lines differ, "k=0.9"
  nlohmann::json rest;                                // every other option value
  std::vector<std::pair<double, const Run*>> points;  // by option value
};
struct Sweep {
  std::string problem_key, problem, method, option;
  std::vector<SweepLine> lines;
};
std::vector<Sweep> find_sweeps(const std::vector<Run>& runs);
std::string sweep_title(const Sweep& s);
std::string line_title(const Sweep& s, const SweepLine& l);
// A run's gaps to the optima, "peak / sq" ("-" for none).
std::string gap_text(const Run& r);
// A whole-path optimum's mesh check (its counter mesh_check), in words: passed or failed, the
// change, and for a failed check why (peak: the check of the peak optimum, else of the integral).
std::string mesh_check_text(const nlohmann::json& check, bool peak);

// The sections, in the order of index.md.
void section_overview(Report& rep, const ResultsDocument& doc, const std::string& results_name,
                      const std::vector<Run>& runs);
void section_across_problems(Report& rep, const std::vector<Run>& runs);
void section_gaps(Report& rep, const std::vector<Run>& runs);
bool on_arm(const Run& r);  // a run of a spatial arm's problem (a position or pose task)
void section_arms(Report& rep, const std::vector<Run>& runs);
void section_scaling(Report& rep, const std::vector<Run>& runs);
void section_paper_tables(Report& rep, const std::vector<Run>& runs, const std::vector<Sweep>& sweeps);
void section_sweeps(Report& rep, const std::vector<Sweep>& sweeps);
void section_histories(Report& rep, const std::vector<Run>& runs);

}  // namespace rrb::report
