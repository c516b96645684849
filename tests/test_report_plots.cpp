// The report's plots (bench/report/report.hpp, gnuplot.hpp): every method keeps one style in every
// plot and coinciding curves share one legend entry; no string from a results file runs as gnuplot
// code.
#include <gtest/gtest.h>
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
#include "problems/io/text.hpp"
#include "report_files.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace rrb::testing;

// ---------------------------------------------------------------------------------------------
// Styles: eleven methods and more on one problem, three of whose curves coincide.

constexpr int kNodes = 41;

// A run with a made-up series: level sets the curves apart (beta, eps, torques and path error).
RunRecord series_record(const std::string& problem, const std::string& method, double level) {
  RunRecord r = synthetic_record(problem, 3, method, Status::ok);
  r.problem_sha256 = "";
  Series& s = r.series;
  s.tau_norm.resize(3, kNodes);
  s.q.resize(3, kNodes);
  for (int k = 0; k < kNodes; ++k) {
    const double t = 0.01 * k;
    s.t.push_back(t);
    s.beta.push_back(level + 0.05 * std::sin(10 * t));
    s.eps.push_back(0.3 + level * 0.1);
    s.path_error.push_back(level * 1e-9 * (1 + t));
    for (int i = 0; i < 3; ++i) {
      s.tau_norm(i, k) = (0.2 + 0.1 * i) * (1 + level) * std::cos(t + i);
      s.q(i, k) = 0.1 * i + t;
    }
  }
  r.summary.steps = kNodes - 1;
  r.summary.nodes = kNodes;
  r.summary.beta_mean = level;
  r.summary.tau_norm_peak = 0.5 + level;
  r.summary.time_per_step.median_us = 10 + 100 * level;
  return r;
}

const char* const kMethods[] = {"tma",
                                "weighted-pinv",
                                "hs-pinv",
                                "hs-min-torque",
                                "hs-min-torque-range",
                                "hs-inertia-pinv",
                                "nk-inv-inertia",
                                "lp-inf-local",
                                "ipopt-inf-local",
                                "nlopt-inf-local",
                                "ipopt-inf-global",
                                "mystery-method"};
const std::set<std::string> kCoinciding = {"lp-inf-local", "ipopt-inf-local", "nlopt-inf-local"};

// Each method's level; the three local infinity-norm methods differ by 1e-12 relative (coincide),
// hs-min-torque-range is hs-min-torque's level plus 1e-3 (does not).
double level_of(std::size_t i) {
  const std::string m = kMethods[i];
  if (kCoinciding.count(m)) return 0.55 * (1 + 1e-12 * static_cast<double>(i));  // no other method's level
  if (m == "hs-min-torque-range") return 0.1 * 3 + 1e-3;
  return 0.1 * static_cast<double>(i);
}

class ManyMethods : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::vector<RunRecord> runs;
    for (const char* problem : {"P", "Q"})
      for (std::size_t i = 0; i < std::size(kMethods); ++i) {
        RunRecord r = series_record(problem, kMethods[i], level_of(i));
        if (std::string(problem) == "Q") r.series = Series{};  // a second problem for the profiles
        runs.push_back(r);
      }
    dir_ = new fs::path(fresh_dir("many"));
    write_report(new_document(std::move(runs)), "many.json", dir_->string());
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
fs::path* ManyMethods::dir_ = nullptr;
std::string* ManyMethods::md_ = nullptr;

// The plot elements of a gnuplot script: (title, with clause) of each titled curve.
std::vector<std::pair<std::string, std::string>> titled_curves(const std::string& script) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::regex element(R"( with (.*?) title '((?:[^']|'')*)')");
  for (auto it = std::sregex_iterator(script.begin(), script.end(), element); it != std::sregex_iterator(); ++it)
    out.emplace_back((*it)[2], (*it)[1]);
  return out;
}

std::string style_key(const std::string& with) {
  std::smatch lc, dt;
  std::regex_search(with, lc, std::regex(R"(lc rgb '(#[0-9a-f]{6})')"));
  std::regex_search(with, dt, std::regex(R"(dt (\d+))"));
  return std::string(lc.empty() ? "?" : lc[1].str()) + " dt " + (dt.empty() ? "1" : dt[1].str());
}

TEST_F(ManyMethods, EveryMethodKeepsOneDistinctStyleInEveryPlot) {
  std::map<std::string, std::set<std::string>> styles;  // method -> styles it is drawn with
  int scripts = 0;
  for (const auto& e : fs::directory_iterator(*dir_ / "data")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() != ".gp" || (name.rfind("overlay-", 0) != 0 && name.rfind("profile-", 0) != 0)) continue;
    ++scripts;
    for (const auto& [title, with] : titled_curves(read(e.path()))) {
      const std::string first = title.substr(0, title.find(" = "));  // a joint entry: its first method's style
      styles[first].insert(style_key(with));
    }
  }
  EXPECT_EQ(scripts, 6);  // four overlays, two profiles
  std::set<std::string> used;
  for (const auto& [method, s] : styles) {
    SCOPED_TRACE(method);
    EXPECT_EQ(s.size(), 1u) << "drawn in more than one style";
    EXPECT_TRUE(used.insert(*s.begin()).second) << "the same style as another method: " << *s.begin();
  }
  EXPECT_EQ(styles.size(), std::size(kMethods) - 2);  // the three that coincide are one entry
}

TEST_F(ManyMethods, CoincidingCurvesShareOneEntryAndFamiliesGetPanels) {
  for (const char* quantity : {"beta", "eps", "peak", "path-error"}) {
    SCOPED_TRACE(quantity);
    const std::string gp = read(*dir_ / "data" / ("overlay-P-" + std::string(quantity) + ".gp"));
    const auto curves = titled_curves(gp);
    std::map<std::string, int> titles;
    for (const auto& c : curves) ++titles[c.first];
    EXPECT_EQ(titles["lp-inf-local = ipopt-inf-local = nlopt-inf-local"], 1);
    for (const char* m : {"ipopt-inf-local", "nlopt-inf-local", "lp-inf-local"}) EXPECT_EQ(titles.count(m), 0u) << m;
    EXPECT_EQ(titles["hs-min-torque"], 1);  // 1e-3 apart: two curves
    EXPECT_EQ(titles["hs-min-torque-range"], 1);
    EXPECT_EQ(curves.size(), std::size(kMethods) - 2);
    // One panel a family, stacked, every plot area the same: the same margins in every panel, the
    // legend in the right one.
    EXPECT_NE(gp.find("set multiplot layout 4,1"), std::string::npos);
    const std::regex margins("set lmargin at screen ([0-9.]+)\n  set rmargin at screen ([0-9.]+)\n");
    std::set<std::string> seen;
    int panels = 0;
    for (auto m = std::sregex_iterator(gp.begin(), gp.end(), margins); m != std::sregex_iterator(); ++m, ++panels)
      seen.insert((*m)[1].str() + " " + (*m)[2].str());
    EXPECT_EQ(panels, 4);
    EXPECT_EQ(seen.size(), 1u);
    EXPECT_NE(gp.find("set key at screen"), std::string::npos);
    for (const char* family : {"paper", "hollerbach-suh", "optimisation", "other"})
      EXPECT_NE(gp.find("set title 'family: " + std::string(family) + "'"), std::string::npos) << family;
  }
  // The profiles' curves coincide too (the same ratios on both problems).
  const auto profile = titled_curves(read(*dir_ / "data" / "profile-time.gp"));
  EXPECT_TRUE(std::any_of(profile.begin(), profile.end(),
                          [](const auto& c) { return c.first == "lp-inf-local = ipopt-inf-local = nlopt-inf-local"; }));
  const auto plots = linked_plots(*md_);
  check_plots(*dir_, plots);
  for (const auto& [stem, svg] : plots)  // committed PNGs stay modest
    EXPECT_LT(fs::file_size(*dir_ / (stem + ".png")), 200u * 1024u) << stem;
}

// ---------------------------------------------------------------------------------------------
// Security: a results file may come from someone else. No string of it runs as gnuplot code.

// Strings that would run a command, end a command or expand a macro if gnuplot took them as code.
const std::vector<std::string> kHostile = {
    "`touch PWNED1`",
    "system(\"touch PWNED2\")",
    "'; system('touch PWNED3') #",
    "a\nsystem('touch PWNED4')",
    "b\r\n`touch PWNED5`\n",
    "c; print system('touch PWNED6'); d",
    "back\\slash\\' . system(\"touch PWNED7\") . '\\",
    "@evil",
    "\"; system(\"touch PWNED8\"); \"",
    "'' ''' } { `touch PWNED9` $1 %s",
};

std::vector<std::string> pwned_files(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().rfind("PWNED", 0) == 0) found.push_back(e.path().string());  // touch's files
  return found;
}

// The escaping function against gnuplot itself: each string printed back as it is (control
// characters as spaces), at the top level and inside a block, with a macro `evil` defined.
TEST(Gnuplot, QuotedStringsAreDataNotCode) {
  const fs::path dir = fresh_dir("quote");
  std::string script = "evil = \"system('touch PWNED10')\"\n";
  std::string expected;
  for (const std::string& s : kHostile) {
    script += "print " + gnuplot::quote(s) + "\n";
    script += "do for [i in \"1\"] {\n  set title " + gnuplot::quote(s) + "\n  print " + gnuplot::quote(s) + "\n}\n";
    std::string shown;
    for (char c : s) shown += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
    expected += shown + "\n" + shown + "\n";
  }
  { std::ofstream(dir / "quote.gp") << script; }
  const std::string command = "cd '" + dir.string() + "' && gnuplot quote.gp > out.txt 2> err.txt";
  EXPECT_EQ(std::system(command.c_str()), 0) << read(dir / "err.txt");
  EXPECT_EQ(read(dir / "out.txt") + read(dir / "err.txt"), expected);  // (gnuplot's print writes to stderr)
  EXPECT_TRUE(pwned_files(dir).empty());
  EXPECT_FALSE(gnuplot::safe_name("a b"));
  EXPECT_FALSE(gnuplot::safe_name("../x"));
  EXPECT_FALSE(gnuplot::safe_name(".hidden"));
  EXPECT_FALSE(gnuplot::safe_name("x'y"));
  EXPECT_TRUE(gnuplot::safe_name("history-p_3r-tma_r_0.3-2.dat"));
  fs::remove_all(dir);
}

// A whole report from a document whose every string is hostile: problem names, labels, method
// names, option names and values, messages, event types; drawn in a temporary working folder.
TEST(Report, HostileStringsNeverRunInGnuplot) {
  const fs::path dir = fresh_dir("hostile");
  const fs::path cwd = fs::current_path();
  fs::current_path(dir);
  std::vector<RunRecord> runs;
  for (std::size_t i = 0; i < kHostile.size(); ++i) {
    // Series on the first problem (histories, overlays), summaries on three of 3, 4, 8 joints (scaling,
    // profiles), two values of an option with a hostile name (a sweep), hostile option values.
    const std::string& h = kHostile[i];
    const std::string& problem = kHostile[i % 3];
    RunRecord r = series_record(problem, h, 0.05 * static_cast<double>(i));
    r.label = h + " label";
    r.message = h;
    r.dof = 3;
    runs.push_back(r);
    for (int dof : {4, 8}) {
      RunRecord s = synthetic_record(kHostile[(i + 1) % 3] + std::to_string(dof), dof, h, Status::ok);
      s.label = r.label;
      s.summary.steps = 100;
      s.summary.time_per_step.median_us = dof * (1.0 + static_cast<double>(i));
      s.summary.tau_norm_peak = 0.5;
      runs.push_back(s);
    }
    for (double v : {1.0, 2.0}) {
      RunRecord s = r;
      s.options = {{h, v}, {"mode", kHostile[(i + 2) % kHostile.size()]}};
      s.label = h + " sweep";
      runs.push_back(s);
    }
  }
  // The paper's tables: TMA on paper-3r over r, in two lines named by a hostile option value.
  for (const std::string& mode : {kHostile[0], kHostile[2]})
    for (double rv : {0.2, 0.3}) {
      RunRecord t = series_record("paper-3r", "tma", rv);
      t.label = "tma " + mode;
      t.options = {{"r", rv}, {"mode", mode}};
      t.events = {Event{0.0, kHostile[3], {{"x", kHostile[4]}}},
                  Event{0.0, "modification", {{"iterations", 9}, {"beta_after", 0.2}, {"converged", true}}}};
      runs.push_back(t);
    }
  const fs::path out = dir / "report";
  EXPECT_NO_THROW(write_report(new_document(std::move(runs)), kHostile[0] + ".json", out.string()));
  fs::current_path(cwd);
  EXPECT_TRUE(pwned_files(dir).empty()) << pwned_files(dir).front();
  const std::string md = read(out / "index.md");
  ASSERT_FALSE(md.empty());
  const auto plots = linked_plots(md);
  for (const char* stem : {"profile-time", "scaling-time-per-step", "table2-paper-3r-tma-r"})
    EXPECT_TRUE(plots.count(stem)) << stem;
  EXPECT_GE(plots.size(), 20u);
  check_plots(out, plots);
  // The strings did reach the scripts, as data: each quoted one appears in some script.
  std::string scripts;
  for (const auto& e : fs::directory_iterator(out / "data"))
    if (e.path().extension() == ".gp") scripts += read(e.path());
  for (const std::string& s : {kHostile[0], kHostile[1], kHostile[2]}) {
    std::string quoted = gnuplot::quote(s);
    quoted.pop_back();  // the text goes on in a title (" label", " / ...")
    EXPECT_NE(scripts.find(quoted), std::string::npos) << quoted;
  }
  // Data files are named by the program.
  for (const auto& e : fs::directory_iterator(out / "data"))
    EXPECT_TRUE(gnuplot::safe_name(e.path().filename().string())) << e.path().filename();
  remove_unless_kept(dir);
}

}  // namespace
}  // namespace rrb
