// The report (bench/report.hpp): every plot linked from index.md exists, as a PNG that decodes to
// the size its SVG declares and is not blank, and as an SVG; a crashed run without a summary is a
// failure, not a crash of the report; the shifted geometric mean, the performance profiles and the
// scaling exponent in the tables agree with a recomputation here; a missing gnuplot is a clear error.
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

#include "problems/io/problem_file.hpp"
#include "bench/report/report.hpp"
#include "bench/record/results_io.hpp"
#include "bench/run/runner.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("rrb_test_report_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// RRB_KEEP_TEST_REPORT=1 keeps the rendered reports for a look.
void remove_unless_kept(const fs::path& d) {
  if (std::getenv("RRB_KEEP_TEST_REPORT")) {
    std::printf("report kept in %s\n", d.c_str());
    return;
  }
  fs::remove_all(d);
}

// The cells of the Markdown table whose header line follows `marker`, by the first cell of each row.
std::map<std::string, std::vector<std::string>> table_after(const std::string& md, const std::string& marker) {
  std::map<std::string, std::vector<std::string>> rows;
  const auto at = md.find(marker);
  if (at == std::string::npos) return rows;
  std::istringstream in(md.substr(at));
  std::string line;
  bool header = false, separator = false;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      if (header) break;
      continue;
    }
    if (!header) {
      header = true;
      continue;
    }
    if (!separator) {
      separator = true;
      continue;
    }
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
        cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    if (!cells.empty()) rows[cells[0]] = cells;
  }
  return rows;
}

struct Png {
  unsigned width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

bool decode_png(const fs::path& file, Png& out) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str())) return false;
  image.format = PNG_FORMAT_RGB;
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) return false;
  out.width = image.width;
  out.height = image.height;
  return true;
}

// Plots linked from index.md: the stem of every inline PNG, with whether its SVG is linked too.
std::map<std::string, bool> linked_plots(const std::string& md) {
  std::map<std::string, bool> plots;
  const std::regex png(R"(!\[[^\]]*\]\(([^)]+)\.png\))"), svg(R"(\[SVG\]\(([^)]+)\.svg\))");
  for (auto it = std::sregex_iterator(md.begin(), md.end(), png); it != std::sregex_iterator(); ++it)
    plots[(*it)[1]] = false;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), svg); it != std::sregex_iterator(); ++it)
    if (plots.count((*it)[1])) plots[(*it)[1]] = true;
  return plots;
}

// Every plot linked exists in both forms; the PNG decodes to the SVG's size and shows a drawing.
void check_plots(const fs::path& dir, const std::map<std::string, bool>& plots) {
  for (const auto& [stem, svg_linked] : plots) {
    SCOPED_TRACE(stem);
    EXPECT_TRUE(svg_linked) << "the SVG of " << stem << " is not linked";
    EXPECT_EQ(stem.find('/'), std::string::npos) << "links are relative, in the report folder";
    const std::string svg = read(dir / (stem + ".svg"));
    ASSERT_NE(svg.find("<svg"), std::string::npos);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"(viewBox="0 0 (\d+) (\d+)\")")));
    Png png;
    ASSERT_TRUE(decode_png(dir / (stem + ".png"), png));
    EXPECT_EQ(png.width, static_cast<unsigned>(std::stoi(m[1])));
    EXPECT_EQ(png.height, static_cast<unsigned>(std::stoi(m[2])));
    EXPECT_GE(png.width, 800u);
    EXPECT_GE(png.height, 500u);
    // The plot area (the middle 80 %): several colours, and data drawn. Axes, grid and text are black
    // or grey; every plot draws its first line in colour, so coloured pixels mean data.
    std::set<unsigned> colours;
    std::size_t coloured = 0;
    for (unsigned y = png.height / 10; y < png.height * 9 / 10; ++y)
      for (unsigned x = png.width / 10; x < png.width * 9 / 10; ++x) {
        const unsigned char* p = &png.rgb[3 * (static_cast<std::size_t>(y) * png.width + x)];
        colours.insert(unsigned(p[0]) << 16 | unsigned(p[1]) << 8 | p[2]);
        coloured += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60 ? 1 : 0;
      }
    EXPECT_GE(colours.size(), 4u);
    EXPECT_GE(coloured, 300u);
  }
  // And every plot in the folder is linked.
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto ext = e.path().extension();
    if (ext != ".png" && ext != ".svg") continue;
    EXPECT_TRUE(plots.count(e.path().stem().string())) << e.path().filename() << " is not linked from index.md";
  }
}

// ---------------------------------------------------------------------------------------------
// A report of real runs on the paper's problem, with series, and one crashed cell.

class RealRuns : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const Problem p = load_catalogue_problem("paper-3r");
    RolloutOptions o;
    o.record_series = true;
    json runs = json::array();
    for (const char* spec : {"hs-pinv", "tma", "tma:r=0.3", "weighted-pinv:w=1", "weighted-pinv:w=2"})
      runs.push_back(execute_run(p, parse_method_spec(spec), o));
    // A suite cell whose process died: identity and status only, no summary, no series.
    json crashed = {{"problem", p.name},
                    {"problem_sha256", p.sha256},
                    {"dof", 3},
                    {"solver", "tma"},
                    {"label", "tma:r=0.4"},
                    {"options", runs[1]["options"]},
                    {"repeat", 1},
                    {"kind", "unknown"},
                    {"status", "crash"},
                    {"message", "the cell's process was killed by signal 9 (SIGKILL)"},
                    {"cell", {{"key", "0123"}, {"index", 7}}},
                    {"timing_comparable", true}};
    crashed["options"]["r"] = 0.4;
    runs.push_back(crashed);
    dir_ = new fs::path(fresh_dir("real"));
    write_report(results_document(runs), "test.json", dir_->string());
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
fs::path* RealRuns::dir_ = nullptr;
std::string* RealRuns::md_ = nullptr;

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
  EXPECT_EQ(across.at("tma:r=0.4")[9], "1");  // counted at the penalty
  EXPECT_EQ(across.at("tma")[3], "100%");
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

// ---------------------------------------------------------------------------------------------
// A synthetic set without series: three methods on three problems of 3, 4 and 8 joints.

struct Synthetic {
  const char* label;
  int dof;
  const char* status;
  double time_us, peak;  // NaN: not in the summary
  bool summary;
  double time_limit_s;  // 0: none recorded
};

const double nan = std::numeric_limits<double>::quiet_NaN();
const Synthetic kSet[] = {{"A", 3, "ok", 2.0, 0.5, true, 0},   {"A", 4, "ok", 4.5, 0.6, true, 0},
                          {"A", 8, "ok", 9.0, 0.7, true, 0},   {"B", 3, "ok", 20.0, 0.4, true, 0},
                          {"B", 4, "ok", 30.0, 0.9, true, 0},  {"B", 8, "time_limit", nan, nan, true, 0.01},
                          {"C", 3, "ok", 1.0, 2.0, true, 0},   {"C", 4, "crash", nan, nan, false, 0},
                          {"C", 8, "ok", 100.0, 0.35, true, 0}};
constexpr double kSteps = 1000;  // every ok run's steps
constexpr int kRepeatB8 = 2;

json synthetic_document() {
  json runs = json::array();
  for (const Synthetic& s : kSet) {
    const std::string problem =
        std::string("p").append(std::to_string(s.dof));  // (not "p" + ...: GCC 12's -Wrestrict false positive)
    json r = {{"problem", problem},
              {"problem_sha256", "sha-" + problem},
              {"dof", s.dof},
              {"solver", s.label},
              {"label", s.label},
              {"kind", "local"},
              {"options", json::object()},
              {"status", s.status},
              {"message", ""},
              {"repeat", kRepeatB8}};
    if (s.summary) {
      if (std::string(s.status) == "ok")
        r["summary"] = {{"eps_mean", 0.3},         {"beta_mean", 0.2},
                        {"tau_norm_peak", s.peak}, {"path_error_max", 1e-12},
                        {"steps", kSteps},         {"time_per_step_us", {{"median", s.time_us}, {"p95", s.time_us}}}};
      else
        r["summary"] = {{"steps", 37}};  // partial: cut short by the limit
    }
    if (s.time_limit_s > 0) r["cell"] = {{"key", "k"}, {"index", 5}, {"time_limit_s", s.time_limit_s}};
    runs.push_back(r);
  }
  return results_document(runs);
}

// The times each failure counts at, by the report's documented rules, worked out by hand:
// B on p8 recorded a 0.01 s limit: 0.01 s / 2 repetitions / 1000 steps = 5 us a step;
// C on p4 recorded none: 10 times the worst ok time on p4 (B's 30 us) = 300 us.
double time_counted(const Synthetic& s) {
  if (std::string(s.status) == "ok") return s.time_us;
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
    EXPECT_NEAR(std::stod(table.at(label)[7]), sgm[label], 5e-4 * sgm[label]);
    EXPECT_NEAR(std::stod(table.at(label)[8]), sgm[label] / fastest, 5e-3 * sgm[label] / fastest);
  }
  EXPECT_EQ(table.at("B")[9], "1");
  EXPECT_EQ(table.at("C")[9], "1");
  EXPECT_EQ(table.at("A")[3], "100%");
  EXPECT_EQ(table.at("C")[3], "67%");
  EXPECT_EQ(table.at("C")[5], "2");  // peak over the ok runs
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
          if (s.dof == dof && std::string(s.status) == "ok") {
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

// A run that ended early still measured the cost of its steps: it counts in the scaling fit (and is
// counted as not ok there); one with too few steps, or a whole-path run, does not.
TEST(Report, ScalingCountsRunsThatEndedEarly) {
  json runs = json::array();
  const auto add = [&](int dof, const char* status, double steps, double us, const char* kind = "local") {
    const std::string problem = std::string("q").append(std::to_string(dof));
    runs.push_back({{"problem", problem}, {"problem_sha256", "sha-" + problem}, {"dof", dof}, {"solver", "D"},
                    {"label", "D"}, {"kind", kind}, {"options", json::object()}, {"status", status}, {"message", ""},
                    {"summary", {{"steps", steps}, {"time_per_step_us", {{"median", us}, {"p95", us}}}}}});
  };
  add(3, "ok", 1000, 3.0);
  add(6, "solver_error", 400, 12.0);  // diverged after 400 steps: counts
  add(12, "ok", 1000, 48.0);
  add(24, "singular", 2, 1e6);        // two steps: too few to count
  add(24, "ok", 100, 1e6, "whole_path");
  const fs::path dir = fresh_dir("scaling_early");
  write_report(results_document(runs), "early.json", dir.string());
  const auto table = table_after(read(dir / "index.md"), "## Scaling");
  ASSERT_TRUE(table.count("D"));
  EXPECT_EQ(table.at("D")[1], "3");                     // n = 3, 6, 12
  EXPECT_NEAR(std::stod(table.at("D")[2]), 2.0, 1e-6);  // t = n^2 / 3 exactly
  EXPECT_EQ(table.at("D")[5], "1");
  remove_unless_kept(dir);
}

// ---------------------------------------------------------------------------------------------
// Malformed and partial runs are reported as they are, never a crash.

TEST(Report, MalformedRunsDoNotStopTheReport) {
  const Problem p = load_catalogue_problem("paper-3r");
  RolloutOptions o;
  o.record_series = true;
  const json good = execute_run(p, parse_method_spec("hs-pinv"), o);
  json runs = json::array({good, 42, json::object(), json{{"status", "crash"}}});
  json r = good;
  r["label"] = "summary-not-an-object";
  r["summary"] = "oops";
  r["options"] = json::array({1, 2});
  runs.push_back(r);
  r = good;
  r["label"] = "inconsistent-series";
  r["series"]["tau_norm"][5] = json::array({1.0});
  runs.push_back(r);
  r = good;
  r["label"] = "nulls-and-zeros";
  r["series"]["beta"][3] = nullptr;
  r["series"]["path_error"] = std::vector<double>(r["series"]["t"].size(), 0.0);
  r["events"] = json::array({1, {{"type", "modification"}}, {{"type", "modification"}, {"data", "x"}}});
  runs.push_back(r);
  r = good;
  r["label"] = "partial-time-limit";
  r["status"] = "time_limit";
  r["summary"] = {{"steps", "many"}};
  r["cell"] = {{"time_limit_s", "soon"}};
  runs.push_back(r);
  r = good;
  r["label"] = "\"quoted\" \\ and | bar";
  r["problem"] = nullptr;
  r["problem_sha256"] = nullptr;
  r["dof"] = "three";
  runs.push_back(r);
  json doc = results_document(runs);
  doc["provenance"] = "not an object";
  const fs::path dir = fresh_dir("malformed");
  ASSERT_NO_THROW(write_report(doc, "malformed.json", dir.string()));
  const std::string md = read(dir / "index.md");
  EXPECT_NE(md.find("1 entry of `runs` is not an object"), std::string::npos);
  const auto table = table_after(md, "## Runs");
  EXPECT_EQ(table.size(), 8u);  // every object of runs
  EXPECT_EQ(table.at("3")[4], "crash");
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

TEST(Report, NotAResultsDocumentIsAClearError) {
  const fs::path dir = fresh_dir("bad");
  try {
    write_report(json{{"name", "paper-3r"}}, "problem.json", dir.string());
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("runs"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace rrb
