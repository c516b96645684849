// The report (bench/report/report.hpp): every plot linked from index.md exists, as a PNG that
// decodes to the size its SVG declares and is not blank, and as an SVG; a crashed run without a
// summary is a failure, not a crash of the report; the shifted geometric mean, the performance
// profiles and the scaling exponent in the tables agree with a recomputation here; a missing
// gnuplot is a clear error. The plots' styles and their safety: test_report_plots.cpp.
#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "bench/record/results_io.hpp"
#include "bench/report/gnuplot.hpp"
#include "bench/report/report.hpp"
#include "bench/run/method_spec.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/io/text.hpp"
#include "report_files.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace rrb::testing;


// A record of a suite cell that measured nothing: identity and status only.
RunRecord unmeasured(const RunRecord& like, Status status, const std::string& label, const std::string& message) {
  RunRecord r;
  r.problem = like.problem;
  r.problem_sha256 = like.problem_sha256;
  r.dof = like.dof;
  r.method = like.method;
  r.label = label;
  r.options = like.options;
  r.kind = RunKind::unknown;
  r.status = status;
  r.message = message;
  r.measured = false;
  r.cell = CellInfo{std::string(64, 'a'), "test", 7, false, 0.0};
  return r;
}

RunRecord run_spec(const Problem& p, const std::string& spec, const RolloutOptions& o) {
  return execute_run(p, parse_method_spec(spec, "test", spec), o);
}

// ---------------------------------------------------------------------------------------------
// A report of real runs on the paper's problem, with series, and one crashed cell.

class RealRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Problem p = load_catalogue_problem("paper-3r");
    RolloutOptions o;
    o.record_series = true;
    std::vector<RunRecord> runs;
    for (const char* spec : {"hs-pinv", "tma", "tma:r=0.3", "weighted-pinv:w=1", "weighted-pinv:w=2"})
      runs.push_back(run_spec(p, spec, o));
    // A suite cell whose process died: identity and status only, no summary, no series.
    RunRecord crashed = unmeasured(runs[1], Status::crash, "tma:r=0.4", "the run's process was killed by signal 9");
    crashed.options["r"] = 0.4;
    runs.push_back(crashed);
    // Both whole-path optima: every ok run gets its gaps to them.
    for (const char* spec : {"ipopt-inf-global", "ipopt-l2-global"}) runs.push_back(run_spec(p, spec, o));
    dir_ = new fs::path(fresh_dir("real"));
    doc_ = new ResultsDocument(new_document(std::move(runs)));
    write_report(*doc_, "test.json", dir_->string());
    md_ = new std::string(read(*dir_ / "index.md"));
  }
  static void TearDownTestSuite() {
    remove_unless_kept(*dir_);
    delete dir_;
    delete md_;
    delete doc_;
  }
  static fs::path* dir_;
  static std::string* md_;
  static ResultsDocument* doc_;
};
fs::path* RealRuns::dir_ = nullptr;
std::string* RealRuns::md_ = nullptr;
ResultsDocument* RealRuns::doc_ = nullptr;

TEST_F(RealRuns, IndexLinksEveryPlotAndEachIsAReadableImage) {
  ASSERT_FALSE(md_->empty());
  const auto plots = linked_plots(*md_);
  // Histories of every run with series, overlays, both sweeps and TMA's start loop against r.
  for (const char* stem :
       {"history-paper-3r-hs-pinv", "history-paper-3r-tma", "history-paper-3r-tma_r_0.3",
        "history-paper-3r-weighted-pinv_w_1", "history-paper-3r-weighted-pinv_w_2", "overlay-paper-3r-beta",
        "overlay-paper-3r-eps", "overlay-paper-3r-peak", "overlay-paper-3r-path-error", "sweep-paper-3r-tma-r",
        "table2-paper-3r-tma-r", "sweep-paper-3r-weighted-pinv-w"})
    EXPECT_TRUE(plots.count(stem)) << stem << " is not linked";
  check_plots(*dir_, plots);
  EXPECT_TRUE(fs::exists(*dir_ / "data" / "sweep-paper-3r-tma-r.gp"));
}

TEST_F(RealRuns, CrashedRunIsAFailureInTheTables) {
  const auto runs = table_after(*md_, "## Runs");
  ASSERT_TRUE(runs.count("5"));
  EXPECT_EQ(runs.at("5")[4], "crash");
  EXPECT_EQ(runs.at("5")[5], "-");  // no summary: no numbers
  const auto across = table_after(*md_, "## Across problems");
  ASSERT_TRUE(across.count("tma:r=0.4"));
  EXPECT_EQ(across.at("tma:r=0.4")[3], "0%");
  EXPECT_EQ(across.at("tma:r=0.4")[13], "1");  // counted at the penalty
  EXPECT_EQ(across.at("tma")[3], "100%");
}

TEST_F(RealRuns, GapsToTheOptimaInTheTablesAndAPlot) {
  // The gaps again, from the runs' own summaries: peak over the optimum's peak, integral over the
  // optimum's integral.
  const auto& runs = doc_->runs;
  const auto find = [&](const std::string& label) {
    for (const RunRecord& r : runs)
      if (r.label == label) return &r;
    return static_cast<const RunRecord*>(nullptr);
  };
  const RunRecord *inf = find("ipopt-inf-global"), *l2 = find("ipopt-l2-global"), *pinv = find("hs-pinv");
  ASSERT_TRUE(inf && l2 && pinv);
  ASSERT_EQ(inf->status, Status::ok) << inf->message;
  ASSERT_EQ(l2->status, Status::ok) << l2->message;
  const std::string expected = format_cell(pinv->summary.tau_norm_peak / inf->summary.tau_norm_peak, 3) + " / " +
                               format_cell(pinv->summary.tau_norm_sq_integral / l2->summary.tau_norm_sq_integral, 3);
  const auto gaps = table_after(*md_, "## Gap to the optimum");
  ASSERT_TRUE(gaps.count("hs-pinv")) << md_->substr(md_->find("## Gap to the optimum"), 3000);
  EXPECT_EQ(gaps.at("hs-pinv")[1], expected);
  EXPECT_EQ(gaps.at("ipopt-inf-global")[1].substr(0, 4), "1 / ");
  EXPECT_EQ(gaps.at("tma:r=0.4")[1], "crash");  // no gap: the status says why
  // The optima's mesh checks are stated.
  EXPECT_NE(md_->find("peak ipopt-inf-global (mesh check passed: change"), std::string::npos);
  // The runs table and the across-problems table (one problem: the geometric mean is the gap).
  const auto table = table_after(*md_, "## Runs");
  EXPECT_EQ(table.at("0")[8], expected);
  const auto across = table_after(*md_, "## Across problems");
  EXPECT_EQ(across.at("hs-pinv")[8], format_cell(pinv->summary.tau_norm_peak / inf->summary.tau_norm_peak, 3) + " (1)");
  EXPECT_EQ(across.at("tma:r=0.4")[8], "-");
  const auto plots = linked_plots(*md_);
  EXPECT_TRUE(plots.count("gaps"));
}

TEST_F(RealRuns, PaperTablesBesideThePapersValues) {
  EXPECT_NE(md_->find("### Table 1"), std::string::npos);
  EXPECT_NE(md_->find("0.449"), std::string::npos);  // the paper's beta before the first modification
  const auto t2 = table_after(*md_, "### Table 2");
  ASSERT_TRUE(t2.count("0.23") && t2.count("0.3") && t2.count("0.15"));
  EXPECT_EQ(t2.at("0.15")[5], "28");
  EXPECT_EQ(t2.at("0.15")[6], "0.1646");
  EXPECT_EQ(t2.at("0.15")[1], "-");  // not run here
  EXPECT_NE(t2.at("0.3")[1], "-");
  EXPECT_EQ(t2.at("0.4")[1], "-");  // the crashed run has no events
}

// TMA's events go beside the results file (F.events/): read back from there they make the paper's
// tables; when that folder is missing the report says so instead of showing a table of nothing.
TEST(Report, PaperTablesReadTheEventsBesideTheResultsFile) {
  const Problem p = load_catalogue_problem("paper-3r");
  const fs::path dir = fresh_dir("events-beside");
  const std::string file = (dir / "r.json").string();
  RunRecord tma = run_spec(p, "tma", RolloutOptions{});
  ASSERT_FALSE(tma.events.empty());
  store_detail(file, tma);
  write_results_file(file, new_document({tma}));
  write_report(read_results_file(file, /*with_detail=*/true), "r.json", (dir / "with").string());
  const std::string with = read(dir / "with" / "index.md");
  EXPECT_NE(with.find("### Table 1"), std::string::npos);
  EXPECT_NE(with.find("0.449"), std::string::npos);
  EXPECT_EQ(with.find("were not found"), std::string::npos);
  fs::remove_all(events_folder(file));
  write_report(read_results_file(file, true), "r.json", (dir / "without").string());
  const std::string without = read(dir / "without" / "index.md");
  EXPECT_EQ(without.find("### Table 1"), std::string::npos);
  EXPECT_NE(without.find("1 TMA run on paper-3r left out: their events"), std::string::npos) << without;
  remove_unless_kept(dir);
}

// ---------------------------------------------------------------------------------------------
// A synthetic set without series: three methods on three problems of 3, 4 and 8 joints.

struct Synthetic {
  const char* label;
  int dof;
  Status status;
  double time_us, peak;  // NaN: not measured
  bool summary;
  double time_limit_s;  // 0: none recorded
};

const double nan = std::numeric_limits<double>::quiet_NaN();
const Synthetic kSet[] = {{"A", 3, Status::ok, 2.0, 0.5, true, 0},   {"A", 4, Status::ok, 4.5, 0.6, true, 0},
                          {"A", 8, Status::ok, 9.0, 0.7, true, 0},   {"B", 3, Status::ok, 20.0, 0.4, true, 0},
                          {"B", 4, Status::ok, 30.0, 0.9, true, 0},  {"B", 8, Status::time_limit, nan, nan, true, 0.01},
                          {"C", 3, Status::ok, 1.0, 2.0, true, 0},   {"C", 4, Status::crash, nan, nan, false, 0},
                          {"C", 8, Status::ok, 100.0, 0.35, true, 0}};
constexpr int kSteps = 1000;  // every ok run's steps
constexpr int kRepeatB8 = 2;

ResultsDocument synthetic_document() {
  std::vector<RunRecord> runs;
  for (const Synthetic& s : kSet) {
    const std::string problem =
        std::string("p").append(std::to_string(s.dof));  // (not "p" + ...: GCC 12's -Wrestrict false positive)
    RunRecord r = synthetic_record(problem, s.dof, s.label, s.status);
    r.repeat = kRepeatB8;
    r.measured = s.summary;
    if (s.summary && s.status == Status::ok) {
      r.summary.eps_mean = 0.3;
      r.summary.beta_mean = 0.2;
      r.summary.tau_norm_peak = s.peak;
      r.summary.path_error_max = 1e-12;
      r.summary.steps = kSteps;
      r.summary.time_per_step.median_us = r.summary.time_per_step.p95_us = s.time_us;
    } else if (s.summary) {
      r.summary.steps = 37;  // partial: cut short by the limit
    }
    if (s.time_limit_s > 0) r.cell = CellInfo{std::string(64, 'b'), "test", 5, false, s.time_limit_s};
    runs.push_back(std::move(r));
  }
  return new_document(std::move(runs));
}

// The times each failure counts at, by the report's documented rules, worked out by hand:
// B on p8 recorded a 0.01 s limit: 0.01 s / 2 repetitions / 1000 steps = 5 us a step;
// C on p4 recorded none: 10 times the worst ok time on p4 (B's 30 us) = 300 us.
double time_counted(const Synthetic& s) {
  if (s.status == Status::ok) return s.time_us;
  if (std::string(s.label) == "B") return 0.01 * 1e6 / kRepeatB8 / kSteps;
  return 10 * 30.0;
}

class SyntheticSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fresh_dir("synthetic"));
    write_report(synthetic_document(), "synthetic.json", dir_->string());
    md_ = new std::string(read(*dir_ / "index.md"));
  }
  static void TearDownTestSuite() {
    remove_unless_kept(*dir_);
    delete dir_;
    delete md_;
  }
  static fs::path* dir_;
  static std::string* md_;
};
fs::path* SyntheticSet::dir_ = nullptr;
std::string* SyntheticSet::md_ = nullptr;

TEST_F(SyntheticSet, ShiftedGeometricMeanWithPenalties) {
  const auto table = table_after(*md_, "## Across problems");
  std::map<std::string, double> sgm;
  for (const char* label : {"A", "B", "C"}) {
    double product = 1;  // the n-th root of the product of (t + 10 us), less the shift
    int n = 0;
    for (const Synthetic& s : kSet)
      if (std::string(s.label) == label) {
        product *= time_counted(s) + 10.0;
        ++n;
      }
    sgm[label] = std::pow(product, 1.0 / n) - 10.0;
  }
  const double fastest = std::min({sgm["A"], sgm["B"], sgm["C"]});
  for (const char* label : {"A", "B", "C"}) {
    SCOPED_TRACE(label);
    ASSERT_TRUE(table.count(label));
    EXPECT_NEAR(std::stod(table.at(label)[11]), sgm[label], 5e-4 * sgm[label]);
    EXPECT_NEAR(std::stod(table.at(label)[12]), sgm[label] / fastest, 5e-3 * sgm[label] / fastest);
  }
  EXPECT_EQ(table.at("B")[13], "1");
  EXPECT_EQ(table.at("C")[13], "1");
  EXPECT_EQ(table.at("A")[3], "100%");
  EXPECT_EQ(table.at("C")[3], "67%");
  EXPECT_EQ(table.at("C")[7], "2");  // peak over the ok runs
}

// rho_s(tau) = |{p : m_ps <= tau min_s' m_ps'}| / |P|, failures never within any tau.
void check_profile(const std::string& md, const std::string& heading, double Synthetic::*metric) {
  SCOPED_TRACE(heading);
  const auto table = table_after(md, heading);
  const double taus[] = {1, 2, 4, 8, 16, std::numeric_limits<double>::infinity()};
  for (const char* label : {"A", "B", "C"}) {
    ASSERT_TRUE(table.count(label)) << label;
    for (std::size_t k = 0; k < std::size(taus); ++k) {
      int within = 0;
      for (int dof : {3, 4, 8}) {
        double best = 1e300, mine = std::numeric_limits<double>::infinity();
        for (const Synthetic& s : kSet)
          if (s.dof == dof && s.status == Status::ok) {
            best = std::min(best, s.*metric);
            if (std::string(s.label) == label) mine = s.*metric;
          }
        within += (std::isinf(taus[k]) ? std::isfinite(mine) : mine <= taus[k] * best) ? 1 : 0;
      }
      EXPECT_NEAR(std::stod(table.at(label)[1 + k]), within / 3.0, 5e-4) << label << " tau " << taus[k];
    }
  }
}

TEST_F(SyntheticSet, PerformanceProfiles) {
  check_profile(*md_, "### Performance profile: time per step", &Synthetic::time_us);
  check_profile(*md_, "### Performance profile: peak abs(tau')", &Synthetic::peak);
}

TEST_F(SyntheticSet, ScalingExponentIsTheLogLogSlope) {
  // A: ok on 3, 4 and 8 joints; the slope of ln t against ln n by the normal equations.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const Synthetic& s : kSet)
    if (std::string(s.label) == "A") {
      const double x = std::log(s.dof), y = std::log(s.time_us);
      sx += x;
      sy += y;
      sxx += x * x;
      sxy += x * y;
      ++n;
    }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const auto table = table_after(*md_, "## Scaling");
  ASSERT_TRUE(table.count("A"));
  EXPECT_EQ(table.at("A")[1], "3");
  EXPECT_NEAR(std::stod(table.at("A")[2]), slope, 0.006);
  EXPECT_TRUE(table.count("B") && table.count("C"));  // two joint counts each: still fitted
  const auto plots = linked_plots(*md_);
  for (const char* stem : {"profile-time", "profile-peak", "scaling-time-per-step"})
    EXPECT_TRUE(plots.count(stem)) << stem;
  check_plots(*dir_, plots);
}

// An optimum that did not finish leaves its problem without a gap of that kind, and the report says
// which and why; a problem whose optimum finished gets its gaps as before.
TEST(Report, OptimaThatFailedAreListedWithTheirReason) {
  std::vector<RunRecord> runs;
  const auto add = [&](const std::string& problem, const std::string& method, Status status, double peak,
                       const std::string& message = "") {
    RunRecord r = synthetic_record(problem, 7, method, status);
    r.kind = method.find("global") != std::string::npos ? RunKind::whole_path : RunKind::local;
    r.message = message;
    r.summary.tau_norm_peak = peak;
    r.summary.tau_norm_sq_integral = peak * peak;
    r.summary.steps = 100;
    runs.push_back(r);
  };
  add("arm", "hs-pinv", Status::ok, 0.8);
  add("arm", "ipopt-inf-global", Status::solver_error, 0.0, "ipopt-inf-global runs on planar chains only");
  add("flat", "hs-pinv", Status::ok, 0.9);
  add("flat", "ipopt-inf-global", Status::ok, 0.6);
  const fs::path dir = fresh_dir("failed-optima");
  write_report(new_document(std::move(runs)), "optima.json", dir.string());
  const std::string md = read(dir / "index.md");
  const auto failed = table_after(md, "Optimum runs that did not finish");
  ASSERT_TRUE(failed.count("arm")) << md;
  EXPECT_EQ(failed.at("arm")[2], "solver_error");
  EXPECT_EQ(failed.at("arm")[3], "ipopt-inf-global runs on planar chains only");
  const auto gaps = table_after(md, "## Gap to the optimum");
  ASSERT_TRUE(gaps.count("hs-pinv"));
  EXPECT_EQ(gaps.at("hs-pinv").size(), 2u) << "one problem with an optimum: flat";
  EXPECT_EQ(gaps.at("hs-pinv")[1], format_cell(0.9 / 0.6, 3) + " / -");
  EXPECT_TRUE(linked_plots(md).count("gaps"));  // (one point a line: too few pixels for check_plots)
  remove_unless_kept(dir);
}

// A run that ended early still measured the cost of its steps: it counts in the scaling fit (and is
// counted as not ok there); one with too few steps, or a whole-path run, does not.
TEST(Report, ScalingCountsRunsThatEndedEarly) {
  std::vector<RunRecord> runs;
  const auto add = [&](int dof, Status status, int steps, double us, RunKind kind = RunKind::local) {
    RunRecord r = synthetic_record(std::string("q").append(std::to_string(dof)), dof, "D", status);
    r.kind = kind;
    r.summary.steps = steps;
    r.summary.time_per_step.median_us = r.summary.time_per_step.p95_us = us;
    runs.push_back(r);
  };
  add(3, Status::ok, 1000, 3.0);
  add(6, Status::diverged, 400, 12.0);  // diverged after 400 steps: counts
  add(12, Status::ok, 1000, 48.0);
  add(24, Status::singular, 2, 1e6);  // two steps: too few to count
  add(24, Status::ok, 100, 1e6, RunKind::whole_path);
  const fs::path dir = fresh_dir("scaling_early");
  write_report(new_document(std::move(runs)), "early.json", dir.string());
  const auto table = table_after(read(dir / "index.md"), "## Scaling");
  ASSERT_TRUE(table.count("D"));
  EXPECT_EQ(table.at("D")[1], "3");                     // n = 3, 6, 12
  EXPECT_NEAR(std::stod(table.at("D")[2]), 2.0, 1e-6);  // t = n^2 / 3 exactly
  EXPECT_EQ(table.at("D")[5], "1");
  remove_unless_kept(dir);
}

// A method's blow-up (diverged) and a backend's fault (solver_error) are counted apart, in the
// overview's statuses and in the across-problems table.
TEST(Report, DivergedAndSolverErrorAreCountedApart) {
  std::vector<RunRecord> runs;
  const Status statuses[] = {Status::ok, Status::diverged, Status::diverged, Status::solver_error, Status::singular};
  for (std::size_t i = 0; i < std::size(statuses); ++i) {
    RunRecord r = synthetic_record(std::string("d").append(std::to_string(i)), 3, "E", statuses[i]);
    r.summary.steps = statuses[i] == Status::ok ? 100 : 10;
    r.summary.time_per_step.median_us = r.summary.time_per_step.p95_us = 1.0;
    runs.push_back(r);
  }
  RunRecord other = synthetic_record("d0", 3, "F", Status::solver_error);
  other.summary.steps = 3;
  runs.push_back(other);
  const fs::path dir = fresh_dir("diverged");
  write_report(new_document(std::move(runs)), "diverged.json", dir.string());
  const std::string md = read(dir / "index.md");
  EXPECT_NE(md.find(" diverged 2;"), std::string::npos) << md.substr(0, 2000);
  EXPECT_NE(md.find(" solver_error 2;"), std::string::npos) << md.substr(0, 2000);
  const auto table = table_after(md, "## Across problems");
  ASSERT_TRUE(table.count("E") && table.count("F"));
  EXPECT_EQ(table.at("E")[1], "5");
  EXPECT_EQ(table.at("E")[2], "1");
  EXPECT_EQ(table.at("E")[4], "2");  // diverged
  EXPECT_EQ(table.at("E")[5], "1");  // solver error
  EXPECT_EQ(table.at("F")[4], "0");
  EXPECT_EQ(table.at("F")[5], "1");
  remove_unless_kept(dir);
}

// ---------------------------------------------------------------------------------------------
// Partial runs are reported as they are, never a crash. (Malformed JSON runs, entries that are not
// objects, a summary or options of the wrong type, are refused by the record reader, run_from_json,
// and can no longer reach the report; what can reach it is tested here: runs without a summary,
// without series or with an inconsistent one, with non-finite values, with events whose
// method-defined data is not what the report expects, and with names that need escaping.)

TEST(Report, PartialRunsDoNotStopTheReport) {
  const Problem p = load_catalogue_problem("paper-3r");
  RolloutOptions o;
  o.record_series = true;
  const RunRecord good = run_spec(p, "hs-pinv", o);
  std::vector<RunRecord> runs{good, unmeasured(good, Status::crash, "crashed", "")};
  RunRecord r = good;
  r.label = "no-series";
  r.series = Series{};
  runs.push_back(r);
  r = good;
  r.label = "inconsistent-series";
  r.series.tau_norm.conservativeResize(Eigen::NoChange, r.series.tau_norm.cols() - 1);
  runs.push_back(r);
  r = good;
  r.label = "nulls-and-zeros";
  r.series.beta[3] = nan;
  r.series.path_error.assign(r.series.t.size(), 0.0);
  r.events = {Event{0.0, "modification", json::object()}, Event{0.1, "modification", "x"}};
  runs.push_back(r);
  r = good;
  r.label = "partial-time-limit";
  r.status = Status::time_limit;
  r.summary = RunSummary{};
  r.summary.steps = 37;
  runs.push_back(r);
  r = good;
  r.label = "\"quoted\" \\ and | bar";
  r.problem = "";
  r.problem_sha256 = "";
  r.dof = 0;
  runs.push_back(r);
  ResultsDocument doc = new_document(std::move(runs));
  doc.provenance = "not an object";
  const fs::path dir = fresh_dir("partial");
  ASSERT_NO_THROW(write_report(doc, "partial.json", dir.string()));
  const std::string md = read(dir / "index.md");
  const auto table = table_after(md, "## Runs");
  EXPECT_EQ(table.size(), 7u);  // every run
  EXPECT_EQ(table.at("1")[4], "crash");
  EXPECT_EQ(table.at("1")[5], "-");
  EXPECT_EQ(table.at("2")[11], "no");  // no series
  EXPECT_EQ(table.at("3")[11], "no");  // inconsistent: not drawn
  EXPECT_EQ(table.at("4")[11], "yes");
  EXPECT_EQ(table.at("6")[2], "3");  // no dof recorded: the series' joints
  check_plots(dir, linked_plots(md));
  remove_unless_kept(dir);
}

// ---------------------------------------------------------------------------------------------
// Errors.

TEST(Report, MissingGnuplotIsAClearError) {
  const fs::path dir = fresh_dir("nognuplot");
  const fs::path empty = dir / "empty-bin";
  fs::create_directories(empty);
  const char* old = std::getenv("PATH");
  const std::string saved = old ? old : "";
  setenv("PATH", empty.c_str(), 1);
  try {
    write_report(synthetic_document(), "synthetic.json", (dir / "out").string());
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot"), std::string::npos) << e.what();
  }
  setenv("PATH", saved.c_str(), 1);
  fs::remove_all(dir);
}

// Numbers in the report's tables and titles come from problems/io/text.hpp, as everywhere else: a
// missing value (NaN) is a dash in a cell, an infinite one says so, fixed decimals have no
// non-finite form.
TEST(Report, NumbersInCellsAndLabels) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(format_cell(0.123456789), "0.1235");
  EXPECT_EQ(format_cell(1.5e-9, 3), "1.5e-09");
  EXPECT_EQ(format_cell(nan), "-");
  EXPECT_EQ(format_cell(inf), "inf");
  EXPECT_EQ(format_cell(-inf), "-inf");
  EXPECT_EQ(format_number(nan), "nan");  // a message keeps saying what the value was
  EXPECT_EQ(format_fixed(0.12345), "0.123");
  EXPECT_EQ(format_fixed(12.7, 0), "13");
  EXPECT_EQ(format_fixed(inf), "-");
  EXPECT_EQ(format_fixed(nan, 4), "-");
}

// A file that is not a results document stops at the record reader (the report takes a
// ResultsDocument); an empty document is a report of no runs.
TEST(Report, NotAResultsDocumentIsAClearError) {
  try {
    document_from_json(json{{"name", "paper-3r"}}, "problem.json");
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("runs"), std::string::npos) << e.what();
  }
  const fs::path dir = fresh_dir("empty");
  ASSERT_NO_THROW(write_report(new_document({}), "empty.json", dir.string()));
  EXPECT_NE(read(dir / "index.md").find("0 runs on 0 problems"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rrb
