// The report's account of a whole-path optimum's mesh check (bench/report/gaps.cpp): passed, failed
// with its change, and for a failed check why, from the check's own numbers; and in a report of
// real runs whose optima are solved on a grid too coarse, the why of both optima's checks.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "bench/record/results_io.hpp"
#include "bench/report/report.hpp"
#include "bench/report/sections.hpp"
#include "bench/run/method_spec.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/io/text.hpp"
#include "report_files.hpp"

namespace rrb {
namespace {

using nlohmann::json;
using report::mesh_check_text;
using namespace rrb::testing;

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(ReportMeshCheck, EachOutcomeInWords) {
  const json passed = {{"passed", true}, {"change", 2e-4}, {"intervals", 200}, {"value", 0.5}, {"value_2N", 0.5002}};
  EXPECT_EQ(mesh_check_text(passed, true), "mesh check passed: change " + format_cell(2e-4, 2) + " at 200 intervals");

  const json coarse = {{"passed", false},   {"change", 0.048},   {"intervals", 300},        {"value", 0.487},
                       {"value_2N", 0.535}, {"cause", "coarse_grid"}, {"value_N_on_2N", 0.61}};
  const std::string c = mesh_check_text(coarse, true);
  EXPECT_TRUE(contains(c, "mesh check FAILED: change " + format_cell(0.048, 2) + " at 300 intervals")) << c;
  EXPECT_TRUE(contains(c, "why: the grid is too coarse")) << c;
  EXPECT_TRUE(contains(c, "that motion has a peak of 0.61 against 0.487 on its own")) << c;
  EXPECT_TRUE(contains(c, "optimum is 0.535")) << c;
  // The integral's check says nothing of peaks.
  EXPECT_TRUE(contains(mesh_check_text(coarse, false), "an integral of 0.61")) << mesh_check_text(coarse, false);
  EXPECT_FALSE(contains(mesh_check_text(coarse, false), "peak")) << mesh_check_text(coarse, false);

  const json moved = {{"passed", false},  {"change", 0.51},      {"intervals", 300},       {"value", 92.0},
                      {"value_2N", 45.1}, {"cause", "moved_optimum"}, {"value_N_on_2N", 92.3}};
  const std::string m = mesh_check_text(moved, false);
  EXPECT_TRUE(contains(m, "why: another optimum: the finer grid's, 45.1 against 92,")) << m;
  EXPECT_TRUE(contains(m, "an integral of 92.3 on the finer grid")) << m;

  const json failed = {{"passed", false}, {"status", "not_converged"}, {"intervals", 400},
                       {"cause", "fine_solve_failed"}};
  EXPECT_EQ(mesh_check_text(failed, true), "mesh check FAILED: the solve at 400 intervals ended not_converged");

  // A check written before causes were recorded: the change alone.
  const json old = {{"passed", false}, {"change", 0.02}, {"intervals", 200}};
  EXPECT_EQ(mesh_check_text(old, true), "mesh check FAILED: change " + format_cell(0.02, 2) + " at 200 intervals");
}

// Both optima on paper-3r at 16 intervals: their mesh checks fail, and the gaps section says so,
// with the cause and the numbers each check recorded.
TEST(ReportMeshCheck, ARealReportSaysWhyTheOptimaFailTheirChecks) {
  const Problem p = load_catalogue_problem("paper-3r");
  std::vector<RunRecord> runs;
  for (const char* spec : {"hs-pinv", "ipopt-inf-global:nodes=16", "ipopt-l2-global:nodes=16"})
    runs.push_back(execute_run(p, parse_method_spec(spec, "test", spec), RolloutOptions{}));
  for (const RunRecord& r : runs) ASSERT_EQ(r.status, Status::ok) << r.label << ": " << r.message;
  const json peak = runs[1].counters.at("mesh_check"), sq = runs[2].counters.at("mesh_check");
  ASSERT_EQ(peak.at("passed"), false) << peak;
  ASSERT_EQ(sq.at("passed"), false) << sq;
  const fs::path dir = fresh_dir("mesh");
  write_report(new_document(runs), "test.json", dir.string());
  const std::string md = read(dir / "index.md");
  const auto section = md.find("## Gap to the optimum");
  ASSERT_NE(section, std::string::npos);
  const std::string gaps = md.substr(section, md.find("\n## ", section + 1) - section);
  for (const json* c : {&peak, &sq}) {
    const std::string text = mesh_check_text(*c, c == &peak);
    EXPECT_TRUE(contains(text, "; why: ")) << text;
    EXPECT_TRUE(contains(gaps, text)) << text << "\nnot in:\n" << gaps;
  }
  EXPECT_TRUE(contains(gaps, format_cell(peak.at("value_N_on_2N").get<double>(), 4))) << gaps;
  remove_unless_kept(dir);
}

}  // namespace
}  // namespace rrb
