// The gap to the whole-path optima (bench/record/optimum_gap.hpp) and the measure it rests on, the
// integral of |tau'|^2: the integral against a second computation from the recorded series, the
// 2-norm optimum (ipopt-l2-global, and its old spelling) against every local exact method on
// paper-3r, and the gaps against the ratios recomputed from the runs' own summaries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "bench/record/optimum_gap.hpp"
#include "bench/record/results_io.hpp"
#include "bench/record/table.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

RunRecord synthetic(const std::string& problem, const std::string& method, const nlohmann::json& options,
                    Status status, double peak, double sq) {
  RunRecord r;
  r.problem = problem;
  r.problem_sha256 = std::string(64, problem == "a" ? 'a' : 'b');
  r.method = method;
  r.label = method + (options.empty() ? "" : ":" + options.dump());
  r.options = options;
  r.status = status;
  r.summary.tau_norm_peak = peak;
  r.summary.tau_norm_sq_integral = sq;
  return r;
}

TEST(OptimumGap, EachProblemsLowestOkOptimumIsTheReference) {
  const nlohmann::json peak = {{"objective", "peak"}}, sq = {{"objective", "sum-squares"}};
  std::vector<RunRecord> runs = {
      synthetic("a", "hs-pinv", {}, Status::ok, 0.9, 0.5),
      synthetic("a", "ipopt-inf-global", peak, Status::ok, 0.6, 0.45),
      synthetic("a", "ipopt-inf-global", {{"objective", "peak"}, {"nodes", 200}}, Status::ok, 0.5, 0.44),
      synthetic("a", "ipopt-inf-global", peak, Status::not_converged, 0.1, 0.1),  // not ok: no reference
      synthetic("a", "ipopt-l2-global", {}, Status::ok, 0.7, 0.25),
      synthetic("a", "ipopt-inf-global", sq, Status::ok, 0.7, 0.2),  // the old spelling counts too
      synthetic("a", "tma", {}, Status::diverged, 3.0, 9.0),          // not ok: no gap
      synthetic("b", "hs-pinv", {}, Status::ok, 0.9, 0.5),            // no optimum on b
      synthetic("b", "ipopt-l2-global", {}, Status::ok, 0.8, 0.0),    // an integral never measured (schema < 5)
  };
  EXPECT_EQ(optimum_kind(runs[1]), OptimumKind::peak);
  EXPECT_EQ(optimum_kind(runs[3]), OptimumKind::none);
  EXPECT_EQ(optimum_objective(runs[3]), OptimumKind::peak) << "not ok, but an optimum's method";
  EXPECT_EQ(optimum_kind(runs[4]), OptimumKind::sum_squares);
  EXPECT_EQ(optimum_kind(runs[5]), OptimumKind::sum_squares);
  EXPECT_EQ(optimum_kind(runs[0]), OptimumKind::none);
  assign_optimum_gaps(runs);
  ASSERT_TRUE(runs[0].gap.peak && runs[0].gap.sum_squares);
  EXPECT_DOUBLE_EQ(*runs[0].gap.peak, 0.9 / 0.5);
  EXPECT_EQ(runs[0].gap.peak_optimum, runs[2].label);
  EXPECT_DOUBLE_EQ(*runs[0].gap.sum_squares, 0.5 / 0.2);
  EXPECT_EQ(runs[0].gap.sum_squares_optimum, runs[5].label);
  EXPECT_DOUBLE_EQ(*runs[2].gap.peak, 1.0);
  EXPECT_DOUBLE_EQ(*runs[5].gap.sum_squares, 1.0);
  EXPECT_TRUE(runs[3].gap.empty());
  EXPECT_TRUE(runs[6].gap.empty());
  EXPECT_TRUE(runs[7].gap.empty()) << "problem b has no usable optimum";
  EXPECT_TRUE(runs[8].gap.empty());
  // A second assignment starts over: without the optima the gaps go.
  runs.erase(runs.begin() + 1, runs.begin() + 6);
  assign_optimum_gaps(runs);
  EXPECT_TRUE(runs[0].gap.empty());
}

// The integral of |tau'|^2, again: Simpson's rule on the recorded series where the nodes are evenly
// spaced in pairs, the trapezoidal rule elsewhere, against the meter's trapezoidal sum.
double simpson_integral(const Series& s) {
  const auto sq = [&](std::size_t k) { return s.tau_norm.col(static_cast<Eigen::Index>(k)).squaredNorm(); };
  double total = 0.0;
  std::size_t k = 0;
  while (k + 1 < s.t.size()) {
    const double h0 = s.t[k + 1] - s.t[k];
    if (k + 2 < s.t.size() && std::abs((s.t[k + 2] - s.t[k + 1]) - h0) < 1e-12) {
      total += h0 / 3.0 * (sq(k) + 4.0 * sq(k + 1) + sq(k + 2));
      k += 2;
    } else {
      total += 0.5 * h0 * (sq(k) + sq(k + 1));
      k += 1;
    }
  }
  return total;
}

TEST(OptimumGap, TheIntegralOfTheSquaredLoadsIsTheSeriesIntegral) {
  const Problem p = load_catalogue_problem("paper-3r");
  RolloutOptions ro;
  ro.record_series = true;
  for (const char* m : {"hs-pinv", "tma"}) {
    const RunRecord r = execute_run(p, MethodSpec{m, m, {}}, ro);
    ASSERT_EQ(r.status, Status::ok) << m << ": " << r.message;
    const double again = simpson_integral(r.series);
    std::cout << m << ": integral of |tau'|^2 " << r.summary.tau_norm_sq_integral << " s, Simpson " << again << "\n";
    EXPECT_GT(r.summary.tau_norm_sq_integral, 0.0);
    // Two second- and fourth-order rules on 1 ms nodes (the loads jump at the breakpoint, a node).
    EXPECT_NEAR(r.summary.tau_norm_sq_integral, again, 1e-4 * again) << m;
    // Bounded by the duration times the largest |tau'|^2.
    EXPECT_LE(r.summary.tau_norm_sq_integral, p.duration * 3 * r.summary.tau_norm_peak * r.summary.tau_norm_peak);
  }
}

TEST(OptimumGap, TheOptimaAreBelowEveryLocalExactMethodOnThePaperProblem) {
  const Problem p = load_catalogue_problem("paper-3r");
  std::vector<RunRecord> runs;
  for (const char* m : {"ipopt-inf-global", "ipopt-l2-global", "hs-pinv", "hs-inertia-pinv", "hs-min-torque",
                        "hs-min-torque-range", "tma"})
    runs.push_back(execute_run(p, MethodSpec{m, m, {}}, RolloutOptions{}));
  runs.push_back(execute_run(
      p, parse_method_spec("ipopt-inf-global:objective=sum-squares", "test", "alias"), RolloutOptions{}));
  for (const RunRecord& r : runs) ASSERT_EQ(r.status, Status::ok) << r.label << ": " << r.message;
  const RunRecord &inf = runs[0], &l2 = runs[1], &alias = runs.back();
  // The old spelling is the same programme.
  EXPECT_NEAR(alias.summary.tau_norm_sq_integral, l2.summary.tau_norm_sq_integral,
              1e-9 * l2.summary.tau_norm_sq_integral);
  EXPECT_LT(l2.summary.path_error_max, 1e-8);
  // Each optimum is the better one at its own measure.
  EXPECT_LE(inf.summary.tau_norm_peak, l2.summary.tau_norm_peak);
  EXPECT_LE(l2.summary.tau_norm_sq_integral, inf.summary.tau_norm_sq_integral);

  assign_optimum_gaps(runs);
  // Every gap is the ratio of the run's own measures to the optimum's, and no exact method beats
  // an optimum by more than the discretisation allows (the optima constrain their 101 nodes only).
  constexpr double kDiscretisation = 5e-3;
  for (const RunRecord& r : runs) {
    ASSERT_TRUE(r.gap.peak && r.gap.sum_squares) << r.label;
    EXPECT_DOUBLE_EQ(*r.gap.peak, r.summary.tau_norm_peak / inf.summary.tau_norm_peak) << r.label;
    EXPECT_EQ(r.gap.peak_optimum, "ipopt-inf-global");
    EXPECT_GE(*r.gap.peak, 1.0 - kDiscretisation) << r.label;
    EXPECT_GE(*r.gap.sum_squares, 1.0 - kDiscretisation) << r.label;
    std::cout << r.label << ": peak " << r.summary.tau_norm_peak << " (gap " << *r.gap.peak << "), integral "
              << r.summary.tau_norm_sq_integral << " s (gap " << *r.gap.sum_squares << ", to "
              << r.gap.sum_squares_optimum << ")\n";
  }
  EXPECT_DOUBLE_EQ(*inf.gap.peak, 1.0);
  // The 2-norm reference is the lower of the two spellings' runs, and both are at 1.
  EXPECT_TRUE(l2.gap.sum_squares_optimum == l2.label || l2.gap.sum_squares_optimum == alias.label);
  EXPECT_DOUBLE_EQ(std::min(*l2.gap.sum_squares, *alias.gap.sum_squares), 1.0);
  EXPECT_NEAR(std::max(*l2.gap.sum_squares, *alias.gap.sum_squares), 1.0, 1e-9);
  // hs-min-torque minimises |tau'|^2 at every instant, not over the path: the optimum is lower.
  EXPECT_GT(*runs[4].gap.sum_squares, 1.0);

  // The gaps reach the results file and the table.
  const ResultsDocument doc = new_document(runs);
  const nlohmann::json j = document_to_json(doc);
  EXPECT_DOUBLE_EQ(j["runs"][2]["gap"]["peak"].get<double>(), *runs[2].gap.peak);
  EXPECT_EQ(j["runs"][2]["gap"]["sum_squares_optimum"], runs[2].gap.sum_squares_optimum);
  const std::string table = markdown_table(doc.runs);
  EXPECT_NE(table.find("gap peak / sq"), std::string::npos) << table;
  EXPECT_NE(table.find("| 1 / "), std::string::npos) << table;
}

TEST(OptimumGap, TheL2OptimumIsRegisteredUnderItsOwnName) {
  ASSERT_TRUE(method_registry().contains("ipopt-l2-global"));
  for (const MethodInfo& m : method_registry().list())
    if (m.name == "ipopt-l2-global") {
      EXPECT_EQ(m.kind, MethodKind::whole_path);
      for (const OptionDoc& o : m.options) EXPECT_NE(o.name, "objective") << "it minimises one thing";
    }
  EXPECT_THROW(method_registry().make("ipopt-l2-global", {{"objective", "peak"}}), OptionError);
}

}  // namespace
}  // namespace rrb
