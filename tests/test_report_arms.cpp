// The report on the arms: the arms' table against the runs' own records and a recount of the
// joint-range violations from the recorded joint positions, and the orientation-error and
// joint-range plots of a pose task (linked, drawn, and their data the recorded series').
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "bench/record/results_io.hpp"
#include "bench/report/report.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/io/text.hpp"
#include "report_files.hpp"

namespace rrb {
namespace {

using namespace rrb::testing;

// The cells of the row of `method` in the table under `marker`.
std::vector<std::string> row_of(const std::string& md, const std::string& marker, const std::string& method) {
  const auto at = md.find(marker);
  if (at == std::string::npos) return {};
  std::istringstream in(md.substr(at));
  std::string line;
  while (std::getline(in, line)) {
    if (line.find("| " + method + " |") == std::string::npos) continue;
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {  // "\|" is a bar inside a cell
        const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
        cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    return cells;
  }
  return {};
}

// The nodes of a series with some joint outside its range, and the largest excursion, counted here.
std::pair<int, double> recount_ranges(const Series& s) {
  int nodes = 0;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < s.q.cols(); ++k) {
    double e = 0.0;
    for (Eigen::Index i = 0; i < s.q.rows(); ++i) e = std::max({e, s.q_min[i] - s.q(i, k), s.q(i, k) - s.q_max[i]});
    if (e > 0.0) ++nodes, worst = std::max(worst, e);
  }
  return {nodes, worst};
}

TEST(ReportArms, TableAndPlotsOfAPoseTask) {
  const Problem p = load_catalogue_problem("panda-pose-line");
  RolloutOptions o;
  o.record_series = true;
  std::vector<RunRecord> runs;
  for (const char* m : {"hs-pinv", "hs-min-torque", "weighted-pinv"}) runs.push_back(execute_run(p, MethodSpec{m, m, {}}, o));
  const RunRecord& out_of_range = runs[1];
  ASSERT_EQ(out_of_range.series.q_min.size(), 7);
  const auto [nodes, worst] = recount_ranges(out_of_range.series);
  ASSERT_GT(nodes, 0) << "hs-min-torque no longer leaves the Panda's ranges on panda-pose-line: pick another";
  EXPECT_EQ(out_of_range.summary.joint_limit_nodes, nodes);
  EXPECT_EQ(out_of_range.summary.joint_limit_excursion_max, worst);
  ASSERT_NE(runs[2].status, Status::ok) << "weighted-pinv now finishes panda-pose-line: pick a failing method";
  const std::vector<RunRecord> kept = runs;

  const fs::path dir = fresh_dir("arms");
  write_report(new_document(std::move(runs)), "arms.json", dir.string());
  const std::string md = read(dir / "index.md");
  for (const RunRecord& r : kept) {
    SCOPED_TRACE(r.method);
    const auto cells = row_of(md, "## The arms", r.method);
    ASSERT_EQ(cells.size(), 11u) << md.substr(md.find("## The arms"), 3000);
    EXPECT_EQ(cells[1], "pose");
    EXPECT_EQ(cells[3], std::string(to_string(r.status)));
    EXPECT_EQ(cells[4], format_cell(r.summary.tau_norm_peak));
    const std::string range = r.summary.joint_limit_nodes == 0
                                  ? "0"
                                  : std::to_string(r.summary.joint_limit_nodes) + " (" +
                                        format_cell(r.summary.joint_limit_excursion_max, 3) + ")";
    EXPECT_EQ(cells[6], range);
    EXPECT_EQ(cells[8], format_cell(r.summary.orientation_error_max, 3));
    EXPECT_EQ(cells[10].empty(), r.status == Status::ok);  // why a failure stopped
  }
  // The pose task's orientation error and the arm's joint ranges have their overlays.
  const auto plots = linked_plots(md);
  EXPECT_TRUE(plots.count("overlay-panda-pose-line-orientation-error")) << md.substr(0, 500);
  EXPECT_TRUE(plots.count("overlay-panda-pose-line-range-excursion"));
  check_plots(dir, plots);
  remove_unless_kept(dir);
}

// A planar problem has no arms section.
TEST(ReportArms, NoSectionWithoutAnArm) {
  const Problem p = load_catalogue_problem("paper-3r");
  std::vector<RunRecord> runs{execute_run(p, MethodSpec{"hs-pinv", "hs-pinv", {}}, {})};
  const fs::path dir = fresh_dir("no-arms");
  write_report(new_document(std::move(runs)), "planar.json", dir.string());
  EXPECT_EQ(read(dir / "index.md").find("## The arms"), std::string::npos);
  remove_unless_kept(dir);
}

}  // namespace
}  // namespace rrb
