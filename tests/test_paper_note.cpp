// The paper note (bench/paper/): its tables against runs made here, with eps, beta and the counts
// recomputed from the events' torques by the definitions (docs/methods.md), not by the suite's code.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "bench/paper/paper_note.hpp"
#include "bench/paper/paper_tables.hpp"
#include "bench/paper/paper_values.hpp"
#include "bench/run/rollout.hpp"
#include "problems/io/problem_file.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb {
namespace {

// eps and beta (eq. 18 with magnitudes) of normalised torques, from the definitions.
double mean_load(const std::vector<double>& tn) {
  double eps = 0;
  for (double v : tn) eps += std::abs(v);
  return eps / static_cast<double>(tn.size());
}
double deviation(const std::vector<double>& tn) {
  const double eps = mean_load(tn);
  double num = 0, den = 0;
  for (double v : tn) num += (std::abs(v) - eps) * (std::abs(v) - eps), den += v * v;
  return den > 0 ? std::sqrt(num / den) : 0.0;
}
bool band(const std::vector<double>& tn, double r) {
  const double eps = mean_load(tn);
  for (double v : tn)
    if (std::abs(v) < (1 - r) * eps - 1e-12 || std::abs(v) > (1 + r) * eps + 1e-12) return false;
  return true;
}
std::vector<double> torques(const Event& e, const char* key) { return e.data[key].get<std::vector<double>>(); }

RunRecord run_tma(const Problem& p, const OptionText& o, bool series = false) {
  MadeMethod m = method_registry().make("tma", o);
  m.method->reset(p);
  RolloutOptions ro;
  ro.record_series = series;
  return rollout(p, *m.method, ro);
}

// The cells of the markdown table rows that follow the first line containing `heading`.
std::vector<std::vector<std::string>> table_after(const std::string& text, const std::string& heading) {
  std::vector<std::vector<std::string>> rows;
  const std::size_t at = text.find(heading);
  if (at == std::string::npos) return rows;
  std::istringstream in(text.substr(at));
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      if (in_table) break;
      continue;
    }
    in_table = true;
    if (line.find("---") != std::string::npos) continue;
    std::vector<std::string> cells;
    std::size_t b = 1;
    for (std::size_t e; (e = line.find('|', b)) != std::string::npos; b = e + 1) {
      std::string c = line.substr(b, e - b);
      c.erase(0, c.find_first_not_of(' '));
      c.erase(c.find_last_not_of(' ') + 1);
      cells.push_back(c);
    }
    rows.push_back(cells);
  }
  if (!rows.empty()) rows.erase(rows.begin());  // the header
  return rows;
}

const Event* modification_at(const RunRecord& r, double t) {
  for (const Event& e : r.events)
    if (e.type == "modification" && std::abs(e.t - t) < 5e-4) return &e;
  return nullptr;
}

class PaperNote : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { paper_ = new Problem(load_catalogue_problem(paper::kProblem)); }
  static void TearDownTestSuite() { delete paper_; }
  static Problem* paper_;
};
Problem* PaperNote::paper_ = nullptr;

TEST_F(PaperNote, Table1RowsAndCountsAreTheRunsEvents) {
  const RunRecord r = run_tma(*paper_, {});
  const std::string text = paper::table1_section(r);
  const auto rows = table_after(text, "## Table 1");
  ASSERT_GE(rows.size(), 6u) << text;
  double prev_t = -1;
  for (const auto& c : rows) {
    ASSERT_EQ(c.size(), 7u);
    const double t = std::stod(c[0]);
    EXPECT_GT(t, prev_t);
    prev_t = t;
    const Event* e = modification_at(r, t);
    ASSERT_NE(e, nullptr) << "no modification at t = " << t;
    const auto before = torques(*e, "tau_norm_before"), after = torques(*e, "tau_norm_after");
    EXPECT_NEAR(std::stod(c[1]), mean_load(before), 5.1e-4) << t;
    EXPECT_NEAR(std::stod(c[2]), deviation(before), 5.1e-5) << t;
    EXPECT_NEAR(std::stod(c[3]), mean_load(after), 5.1e-4) << t;
    EXPECT_NEAR(std::stod(c[4]), deviation(after), 5.1e-5) << t;
    EXPECT_EQ(std::stoi(c[5]), e->data["iterations"].get<int>()) << t;
    const bool conv = e->data["converged"].get<bool>();
    EXPECT_EQ(c[6] == "yes", conv) << t;
    // A row marked converged has its torques in the band, by the definition, and a lower beta.
    if (conv) {
      EXPECT_TRUE(band(after, 0.23)) << t;
      EXPECT_LT(deviation(after), deviation(before)) << t;
    }
    if (c[6] == "band, beta rose") {
      EXPECT_TRUE(band(after, 0.23)) << t;
      EXPECT_GE(deviation(after), deviation(before)) << t;
    }
  }
  EXPECT_EQ(rows.front()[0], "0.000");
  // The counts under the table, recomputed from every event.
  int total = 0, unconverged = 0, converged = 0, fell = 0;
  for (const Event& e : r.events) {
    if (e.type != "modification") continue;
    ++total;
    if (!e.data["converged"].get<bool>()) {
      ++unconverged;
      continue;
    }
    ++converged;
    if (deviation(torques(e, "tau_norm_after")) < deviation(torques(e, "tau_norm_before"))) ++fell;
  }
  EXPECT_NE(text.find(std::to_string(total) + " modifications in all, " + std::to_string(unconverged) +
                      " of which did not converge"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("Beta fell at " + std::to_string(fell) + " of the " + std::to_string(converged) + " converged"),
            std::string::npos)
      << text;
  EXPECT_EQ(fell, converged) << "beta must fall at every converged modification";
}

TEST_F(PaperNote, BetaSectionRowsAreTheRisesUnderAcceptAndTheDefaultLowersThem) {
  const RunRecord tma = run_tma(*paper_, {});
  const RunRecord accepted = run_tma(*paper_, {{"on_beta_rise", "accept"}}, true);
  const std::string text = paper::beta_section(*paper_, tma, accepted);
  std::vector<double> rise_times;
  for (const Event& e : accepted.events)
    if (e.type == "modification" && e.data["converged"].get<bool>() &&
        deviation(torques(e, "tau_norm_after")) >= deviation(torques(e, "tau_norm_before")))
      rise_times.push_back(e.t);
  EXPECT_FALSE(rise_times.empty()) << "on paper-3r the loop stopped by eq. 12 alone raises beta (t = 0.199 s)";
  EXPECT_NE(text.find(std::to_string(rise_times.size()) + " modification(s) raised beta under `accept`"),
            std::string::npos)
      << text;
  const auto rows = table_after(text, "| t (s) | beta before");
  ASSERT_EQ(rows.size(), rise_times.size()) << text;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& c = rows[i];
    ASSERT_EQ(c.size(), 7u);
    const double t = std::stod(c[0]);
    EXPECT_NEAR(t, rise_times[i], 5.1e-4);
    const Event* a = modification_at(accepted, t);
    ASSERT_NE(a, nullptr) << t;
    const double before = deviation(torques(*a, "tau_norm_before"));
    EXPECT_NEAR(std::stod(c[1]), before, 5.1e-6);
    EXPECT_NEAR(std::stod(c[2]), deviation(torques(*a, "tau_norm_after")), 5.1e-6);
    // The default run's modification at that time: in the band, by the definition, at a lower beta.
    const Event* d = modification_at(tma, t);
    ASSERT_NE(d, nullptr) << t;
    const auto after = torques(*d, "tau_norm_after");
    EXPECT_NEAR(std::stod(c[3]), deviation(after), 5.1e-6);
    EXPECT_EQ(c[4], d->data["converged"].get<bool>() ? "yes" : "no");
    if (c[4] == "yes") {
      EXPECT_TRUE(band(after, 0.23)) << t;
      EXPECT_LT(deviation(after), before) << t;
      // That torque tracks exactly and is within the limits, so the line scan's lowest is no higher.
      double peak = 0;
      for (double v : after) peak = std::max(peak, std::abs(v));
      if (peak <= 1) {
        EXPECT_LE(std::stod(c[6]), deviation(after) + 1e-5) << t;
      }
    }
    EXPECT_LE(std::stod(c[5]), std::stod(c[6]));
    if (std::stod(c[6]) < before) continue;
    // The row says no exactly tracking torque within the limits meets the band with a lower beta:
    // sample the line through the state's own torque, tau + s M z (z spanning the null space of J).
    std::size_t k = 0;
    while (k + 1 < accepted.series.t.size() && accepted.series.t[k] < t - 1e-12) ++k;
    RobotWorkspace ws(paper_->robot);
    StageData s(*paper_);
    const Eigen::Index col = static_cast<Eigen::Index>(k);
    evaluate_stage(*paper_, accepted.series.t[k], paper_->path->piece_at(accepted.series.t[k]),
                   accepted.series.q.col(col), accepted.series.qd.col(col), ws, s);
    const Eigen::Vector3d z = Eigen::Vector3d(s.J(0, 0), s.J(0, 1), s.J(0, 2))
                                  .cross(Eigen::Vector3d(s.J(1, 0), s.J(1, 1), s.J(1, 2)))
                                  .normalized();
    const Eigen::Vector3d hi = paper_->robot.tau_max(), lo = -paper_->robot.tau_min();
    const auto before_tn = torques(*a, "tau_norm_before");
    Eigen::Vector3d tau0;
    for (int j = 0; j < 3; ++j) tau0[j] = before_tn[j] * (before_tn[j] >= 0 ? hi[j] : lo[j]);
    const Eigen::Vector3d dir = s.M * z;
    for (int j = -200000; j <= 200000; ++j) {
      const Eigen::Vector3d tau = tau0 + (j * 1e-5) * dir;
      std::vector<double> tn(3);
      double peak = 0;
      for (int m = 0; m < 3; ++m)
        tn[m] = tau[m] / (tau[m] >= 0 ? hi[m] : lo[m]), peak = std::max(peak, std::abs(tn[m]));
      if (peak <= 1 && band(tn, 0.23)) {
        EXPECT_GE(deviation(tn), before - 1e-9) << "t = " << t;
      }
    }
  }
}

TEST_F(PaperNote, Table2UnderEveryReadingIsTheRunsFirstModification) {
  const std::string text = paper::table2_section(*paper_);
  const auto readings = paper::table2_readings();
  // The first modification is at t = 0: runs over the first 10 ms say the same as whole runs (which
  // take minutes under the readings whose loops may run 1000 steps).
  nlohmann::json j = paper_->content;
  j["duration"] = 0.01;
  const Problem start = parse_problem(j, "paper-3r, first 10 ms");
  ASSERT_GE(readings.size(), 3u);
  EXPECT_TRUE(readings.front().options.empty()) << "the first reading is tma's default";
  const auto summary = table_after(text, "### The readings against the paper");
  ASSERT_EQ(summary.size(), readings.size());
  for (std::size_t ri = 0; ri < readings.size(); ++ri) {
    const auto& reading = readings[ri];
    const auto rows = table_after(text, "### " + reading.name + "\n");
    ASSERT_EQ(rows.size(), std::size(paper::kTable2)) << reading.name;
    double steps_ss = 0, beta_ss = 0;
    int first = 0, last = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& c = rows[i];
      const paper::Start& row = paper::kTable2[i];
      ASSERT_EQ(c.size(), 9u);
      EXPECT_DOUBLE_EQ(std::stod(c[0]), row.r);
      EXPECT_EQ(std::stoi(c[6]), row.steps);
      EXPECT_NEAR(std::stod(c[7]), row.beta, 1e-12);
      OptionText o = reading.options;
      o["r"] = c[0];
      const RunRecord r = run_tma(start, o);
      const Event* e = modification_at(r, 0.0);
      ASSERT_NE(e, nullptr) << reading.name << " r = " << c[0];
      const int it = e->data["iterations"].get<int>();
      EXPECT_EQ(std::stoi(c[1]), it) << reading.name << " r = " << c[0];
      const double beta = deviation(torques(*e, "tau_norm_after"));
      EXPECT_NEAR(std::stod(c[4]), beta, 5.1e-4) << reading.name << " r = " << c[0];
      EXPECT_NEAR(std::stod(c[5]), beta / row.r, 5.1e-3) << reading.name << " r = " << c[0];
      // The loop ends when the side(s) its stop rule reads hold; the later side is where it ended.
      if (e->data["converged"].get<bool>() && c[2] != "-" && c[3] != "-") {
        const std::string stop = reading.options.count("stop") ? reading.options.at("stop") : "band";
        const int up = std::stoi(c[2]), low = std::stoi(c[3]);
        const int ended = stop == "band" ? std::max(up, low) : stop == "upper" ? up : low;
        EXPECT_EQ(ended, it) << reading.name << " r = " << c[0];
      }
      steps_ss += (it - row.steps) * (it - row.steps);
      beta_ss += (beta - row.beta) * (beta - row.beta);
      (i == 0 ? first : last) = it;
    }
    const auto& s = summary[ri];
    ASSERT_EQ(s.size(), 5u);
    EXPECT_EQ(s[0], reading.name);
    EXPECT_EQ(std::stoi(s[2]), first - last) << reading.name;
    EXPECT_NEAR(std::stod(s[3]), std::sqrt(steps_ss / 6), 0.051) << reading.name;
    EXPECT_NEAR(std::stod(s[4]), std::sqrt(beta_ss / 6), 6e-4) << reading.name;
  }
}

TEST(PaperNoteFit, KFitPredictsThePapersStepsWithinOneAndAHalf) {
  // steps = c - ln(1 + r) / ln(1 / k): with the fitted k and the best c, every row within 1.5 steps.
  const double k = paper::paper_k_fit();
  ASSERT_GT(k, 0.9);
  ASSERT_LT(k, 1.0);
  double c = 0;
  for (const paper::Start& s : paper::kTable2) c += (s.steps + std::log(1 + s.r) / std::log(1 / k)) / 6;
  for (const paper::Start& s : paper::kTable2)
    EXPECT_NEAR(c - std::log(1 + s.r) / std::log(1 / k), s.steps, 1.5) << "r = " << s.r;
}

TEST_F(PaperNote, TheNoteHoldsItsSections) {
  // paper_note() as `rrbench paper-note` writes it: the sections built from the same runs, verbatim.
  const std::string note = paper_note();
  EXPECT_NE(note.find(paper::table1_section(run_tma(*paper_, {}))), std::string::npos);
  EXPECT_NE(note.find(paper::table2_section(*paper_)), std::string::npos);
  for (const char* h : {"## Figs. 11-12", "## TMA pair rule", "## Hollerbach-Suh instability", "### Beta at each"})
    EXPECT_NE(note.find(h), std::string::npos) << h;
}

}  // namespace
}  // namespace rrb
