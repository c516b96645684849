// The results format (bench/record/): every field of a RunRecord survives writing and reading back,
// series and events go beside the results file and come back, schema version 1, 2 and 3 files still
// read, and what the reader refuses it refuses naming the file and the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "bench/record/csv.hpp"
#include "bench/record/results_io.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;

// A record with every field set to a value unlike its default.
RunRecord full_record() {
  RunRecord r;
  r.problem = "p";
  r.problem_sha256 = std::string(64, 'c');
  r.dof = 3;
  r.task = "pose";
  r.method = "tma";
  r.label = "tma:r=0.3";
  r.kind = RunKind::whole_path;
  r.options = {{"r", 0.3}, {"pairs", "consecutive"}, {"max_iterations", 7}, {"warm", true}};
  r.repeat = 4;
  r.status = Status::not_converged;
  r.message = "t = 0.1 s: why";
  r.summary = {0.1, 0.2, 0.3, 0.4, 0.5, 0.75, 1e-9, 2e-10, 3e-4, 1e-4, 11, 12, 2, 5, 0.125, {1.5, 2.5, 3.5}, 0.25, 0.01, 0.02, 0.03};
  r.gap.peak = 1.25;
  r.gap.peak_optimum = "ipopt-inf-global";
  r.gap.sum_squares = 1.5;
  r.gap.sum_squares_optimum = "ipopt-l2-global:nodes=200";
  r.counters = {{"modifications", 3}, {"init", "hs-pinv"}};
  r.events = {{0.05, "plan", {{"pairs", {{0, 1}}}}}, {0.07, "modification", {{"converged", false}}}};
  r.start_optimisation = {{"objective", "beta0"}, {"value_chosen", 0.16}};
  r.cell = CellInfo{std::string(64, 'a'), "paper", 5, true, 60.0};
  r.program_version = "0.1.0+abc";
  r.provenance = {{"version", "0.1.0"}, {"git_commit", "abc"}};
  r.wall_s = 1.25;
  r.jobs = 2;
  r.timing_comparable = false;
  return r;
}

Series small_series(int n, int nodes) {
  Series s;
  for (int k = 0; k < nodes; ++k) {
    s.t.push_back(0.01 * k);
    s.eps.push_back(0.1 + k);
    s.beta.push_back(0.2 + k);
    s.path_error.push_back(1e-12 * k);
  }
  s.q = Eigen::MatrixXd::Random(n, nodes);
  s.qd = Eigen::MatrixXd::Random(n, nodes);
  s.qdd = Eigen::MatrixXd::Random(n, nodes);
  s.tau = Eigen::MatrixXd::Random(n, nodes);
  s.tau_norm = Eigen::MatrixXd::Random(n, nodes);
  s.x = Eigen::MatrixXd::Random(2, nodes);
  return s;
}

void expect_same(const RunRecord& a, const RunRecord& b) {
  EXPECT_EQ(a.problem, b.problem);
  EXPECT_EQ(a.problem_sha256, b.problem_sha256);
  EXPECT_EQ(a.dof, b.dof);
  EXPECT_EQ(a.task, b.task);
  EXPECT_EQ(a.method, b.method);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.options, b.options);
  EXPECT_EQ(a.repeat, b.repeat);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.measured, b.measured);
  const RunSummary &s = a.summary, &t = b.summary;
  for (auto [x, y] : {std::pair{s.eps_mean, t.eps_mean},
                      {s.eps_max, t.eps_max},
                      {s.beta_mean, t.beta_mean},
                      {s.beta_max, t.beta_max},
                      {s.tau_norm_peak, t.tau_norm_peak},
                      {s.tau_norm_sq_integral, t.tau_norm_sq_integral},
                      {s.path_error_max, t.path_error_max},
                      {s.path_error_rms, t.path_error_rms},
                      {s.orientation_error_max, t.orientation_error_max},
                      {s.orientation_error_rms, t.orientation_error_rms},
                      {s.joint_limit_excursion_max, t.joint_limit_excursion_max},
                      {s.time_per_step.median_us, t.time_per_step.median_us},
                      {s.time_per_step.p95_us, t.time_per_step.p95_us},
                      {s.time_per_step.max_us, t.time_per_step.max_us},
                      {s.runner_overhead_per_step_us, t.runner_overhead_per_step_us},
                      {s.setup_s, t.setup_s},
                      {s.time_per_path_s, t.time_per_path_s},
                      {s.time_total_s, t.time_total_s}})
    EXPECT_EQ(x, y);
  EXPECT_EQ(s.steps, t.steps);
  EXPECT_EQ(s.nodes, t.nodes);
  EXPECT_EQ(s.limit_violations, t.limit_violations);
  EXPECT_EQ(s.joint_limit_nodes, t.joint_limit_nodes);
  EXPECT_EQ(a.gap.peak, b.gap.peak);
  EXPECT_EQ(a.gap.sum_squares, b.gap.sum_squares);
  EXPECT_EQ(a.gap.peak_optimum, b.gap.peak_optimum);
  EXPECT_EQ(a.gap.sum_squares_optimum, b.gap.sum_squares_optimum);
  EXPECT_EQ(a.counters, b.counters);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) {
    EXPECT_EQ(a.events[i].t, b.events[i].t);
    EXPECT_EQ(a.events[i].type, b.events[i].type);
    EXPECT_EQ(a.events[i].data, b.events[i].data);
  }
  EXPECT_EQ(a.events_id, b.events_id);
  EXPECT_EQ(a.start_optimisation, b.start_optimisation);
  ASSERT_EQ(a.cell.has_value(), b.cell.has_value());
  if (a.cell) {
    EXPECT_EQ(a.cell->key, b.cell->key);
    EXPECT_EQ(a.cell->suite, b.cell->suite);
    EXPECT_EQ(a.cell->index, b.cell->index);
    EXPECT_EQ(a.cell->series, b.cell->series);
    EXPECT_EQ(a.cell->time_limit_s, b.cell->time_limit_s);
  }
  EXPECT_EQ(a.program_version, b.program_version);
  EXPECT_EQ(a.provenance, b.provenance);
  EXPECT_EQ(a.wall_s, b.wall_s);
  EXPECT_EQ(a.jobs, b.jobs);
  EXPECT_EQ(a.timing_comparable, b.timing_comparable);
  EXPECT_EQ(a.series_id, b.series_id);
  ASSERT_EQ(a.series.t.size(), b.series.t.size());
  if (!a.series.empty()) {
    EXPECT_EQ(a.series.t, b.series.t);
    EXPECT_EQ(a.series.eps, b.series.eps);
    EXPECT_EQ(a.series.beta, b.series.beta);
    EXPECT_EQ(a.series.path_error, b.series.path_error);
    EXPECT_EQ(a.series.orientation_error, b.series.orientation_error);
    EXPECT_EQ(a.series.q_min, b.series.q_min);
    EXPECT_EQ(a.series.q_max, b.series.q_max);
    for (auto [x, y] : {std::pair{&a.series.q, &b.series.q},
                        {&a.series.qd, &b.series.qd},
                        {&a.series.qdd, &b.series.qdd},
                        {&a.series.tau, &b.series.tau},
                        {&a.series.tau_norm, &b.series.tau_norm},
                        {&a.series.x, &b.series.x}})
      EXPECT_EQ(*x, *y);
  }
}

class Record : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("rrb_record_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST(RecordJson, EveryFieldRoundTrips) {
  const RunRecord r = full_record();
  const nlohmann::json j = run_to_json(r);
  expect_same(r, run_from_json(JsonField(j, "mem")));
  // Inline series (between processes) round-trip too, bit for bit (doubles are written exactly).
  RunRecord s = r;
  s.series = small_series(3, 5);
  expect_same(s, run_from_json(JsonField(run_to_json(s), "mem")));
  s.series.orientation_error = {0.0, 1e-9, 2e-9, 3e-9, 4e-9};  // a pose task's
  s.series.q_min = Eigen::Vector3d(-1.0, -std::numeric_limits<double>::infinity(), 0.0);  // joint 2 continuous
  s.series.q_max = Eigen::Vector3d(1.0, std::numeric_limits<double>::infinity(), 0.5);
  expect_same(s, run_from_json(JsonField(run_to_json(s), "mem")));
  // Detail stored beside a results file: the ids, and no events in the run.
  RunRecord b = r;
  b.events.clear();
  b.events_id = std::string(64, 'e');
  b.series_id = std::string(64, 'f');
  const nlohmann::json bj = run_to_json(b);
  EXPECT_FALSE(bj.contains("events"));
  EXPECT_FALSE(bj.contains("series"));
  expect_same(b, run_from_json(JsonField(bj, "mem")));
  // A run that measured nothing has no summary, and reads back as such.
  RunRecord c = r;
  c.measured = false;
  c.status = Status::crash;
  c.summary = RunSummary{};
  const nlohmann::json cj = run_to_json(c);
  EXPECT_FALSE(cj.contains("summary"));
  expect_same(c, run_from_json(JsonField(cj, "mem")));
}

TEST_F(Record, ARealRunRoundTripsThroughAFileWithItsDetailBeside) {
  const Problem p = load_catalogue_problem("paper-3r");
  RolloutOptions o;
  o.record_series = true;
  RunRecord r = execute_run(p, MethodSpec{"tma", "tma", {}}, o);
  ASSERT_FALSE(r.series.empty());
  ASSERT_GT(r.events.size(), 100u);  // TMA's plans and modifications, with torque vectors
  const RunRecord before = r;
  const std::string file = (dir_ / "r.json").string();
  store_detail(file, r);
  EXPECT_TRUE(r.series.empty());
  EXPECT_TRUE(r.events.empty());
  EXPECT_TRUE(is_sha256_hex(r.series_id));
  EXPECT_EQ(r.events_id, r.series_id);
  EXPECT_TRUE(fs::is_regular_file(fs::path(events_folder(file)) / (r.events_id + ".json")));
  write_results_file(file, new_document({r}));
  {
    std::ifstream in(file);
    const auto j = nlohmann::json::parse(in);
    EXPECT_FALSE(j["runs"][0].contains("events")) << "events go beside the results file, not into it";
    EXPECT_LT(fs::file_size(file), 8u * 1024u);  // the summary alone
  }
  const ResultsDocument summaries = read_results_file(file);
  ASSERT_EQ(summaries.runs.size(), 1u);
  EXPECT_TRUE(summaries.runs[0].series.empty());
  EXPECT_TRUE(summaries.runs[0].events.empty());
  EXPECT_EQ(summaries.runs[0].events_id, r.events_id);
  const ResultsDocument full = read_results_file(file, /*with_detail=*/true);
  RunRecord expected = before;
  expected.series_id = r.series_id;
  expected.events_id = r.events_id;
  expected.step_time_us.clear();
  expect_same(expected, full.runs[0]);
  // Copied to another results file's folders for a merge, it reads back the same there.
  const std::string other = (dir_ / "m.json").string();
  copy_detail(file, other, summaries.runs[0]);
  write_results_file(other, new_document({summaries.runs[0]}));
  expect_same(expected, read_results_file(other, true).runs[0]);
  // A missing detail file leaves the run without series or events (and with their ids), not an error.
  fs::remove_all(series_folder(file));
  fs::remove_all(events_folder(file));
  const RunRecord bare = read_results_file(file, true).runs[0];
  EXPECT_TRUE(bare.series.empty());
  EXPECT_TRUE(bare.events.empty());
  EXPECT_EQ(bare.events_id, r.events_id);
}

// A record as a file before version 6 holds it, and its JSON: no orientation error (read as 0).
RunRecord record_before_schema_6() {
  RunRecord r = full_record();
  r.summary.orientation_error_max = 0.0;
  r.summary.orientation_error_rms = 0.0;
  r.task.clear();
  return r;
}

void drop_orientation_error(nlohmann::json& run) {
  run.erase("task");
  run["summary"].erase("orientation_error_max");
  run["summary"].erase("orientation_error_rms");
}

// Before version 5: no integral of |tau'|^2 (read as 0) and no gap either.
RunRecord record_before_schema_5() {
  RunRecord r = record_before_schema_6();
  r.summary.tau_norm_sq_integral = 0.0;
  r.gap = OptimumGap{};
  return r;
}

void drop_sq_integral(nlohmann::json& run) {
  drop_orientation_error(run);
  run["summary"].erase("tau_norm_sq_integral");
  run.erase("gap");
}

// A record as a file before version 4 holds it, and its JSON: no joint-range measures either.
RunRecord record_before_schema_4() {
  RunRecord r = record_before_schema_5();
  r.summary.joint_limit_nodes = 0;
  r.summary.joint_limit_excursion_max = 0.0;
  return r;
}

void drop_joint_ranges(nlohmann::json& run) {
  drop_sq_integral(run);
  run["summary"].erase("joint_limit_nodes");
  run["summary"].erase("joint_limit_excursion_max");
}

TEST_F(Record, SchemaVersionOneStillReads) {
  // Version 1: "solver" for the method, series inline.
  RunRecord r = record_before_schema_4();
  r.series = small_series(3, 4);
  nlohmann::json run = run_to_json(r);
  drop_joint_ranges(run);
  run["solver"] = run["method"];
  run.erase("method");
  const nlohmann::json doc = {{"schema_version", 1}, {"provenance", {{"version", "0.1.0"}}}, {"runs", {run}}};
  const std::string file = (dir_ / "v1.json").string();
  std::ofstream(file) << doc.dump();
  const ResultsDocument d = read_results_file(file);
  EXPECT_EQ(d.schema_version, 1);
  ASSERT_EQ(d.runs.size(), 1u);
  expect_same(r, d.runs[0]);
  // Written again, it is the current version.
  write_results_file(file, d);
  std::ifstream in(file);
  const auto back = nlohmann::json::parse(in);
  EXPECT_EQ(back["schema_version"], kSchemaVersion);
  EXPECT_EQ(back["runs"][0]["method"], "tma");
  EXPECT_FALSE(back["runs"][0].contains("solver"));
}

TEST_F(Record, SchemaVersionTwoStillReads) {
  // Version 2: events inline, series beside the file.
  RunRecord r = record_before_schema_4();
  r.series = small_series(3, 4);
  const std::string file = (dir_ / "v2.json").string();
  RunRecord stored = r;
  const std::vector<Event> events = r.events;
  stored.events.clear();
  store_detail(file, stored);  // the series only
  ASSERT_FALSE(stored.series_id.empty());
  ASSERT_TRUE(stored.events_id.empty());
  nlohmann::json run = run_to_json(stored);
  drop_joint_ranges(run);
  run["events"] = events_to_json(events);
  const nlohmann::json doc = {{"schema_version", 2}, {"provenance", {{"version", "0.1.0"}}}, {"runs", {run}}};
  std::ofstream(file) << doc.dump();
  ResultsDocument d = read_results_file(file, /*with_detail=*/true);
  EXPECT_EQ(d.schema_version, 2);
  ASSERT_EQ(d.runs.size(), 1u);
  RunRecord expected = r;
  expected.series_id = stored.series_id;
  expect_same(expected, d.runs[0]);
  // Merged into a file of the current version, its events go beside that file.
  const std::string merged = (dir_ / "v3.json").string();
  for (RunRecord& m : d.runs) store_detail(merged, m);
  write_results_file(merged, d);
  std::ifstream in(merged);
  const auto back = nlohmann::json::parse(in);
  EXPECT_EQ(back["schema_version"], kSchemaVersion);
  EXPECT_FALSE(back["runs"][0].contains("events"));
  expected.events_id = stored.series_id;  // the same id names both
  expect_same(expected, read_results_file(merged, true).runs[0]);
}

TEST_F(Record, SchemaVersionThreeStillReads) {
  // Version 3: no joint-range measures in the summary (they read as 0); everything else as in 4.
  const RunRecord r = full_record();
  nlohmann::json run = run_to_json(r);
  ASSERT_TRUE(run["summary"].contains("joint_limit_nodes"));
  drop_joint_ranges(run);
  const nlohmann::json doc = {{"schema_version", 3}, {"provenance", {{"version", "0.1.0"}}}, {"runs", {run}}};
  const std::string file = (dir_ / "v3.json").string();
  std::ofstream(file) << doc.dump();
  const ResultsDocument d = read_results_file(file);
  EXPECT_EQ(d.schema_version, 3);
  ASSERT_EQ(d.runs.size(), 1u);
  expect_same(record_before_schema_4(), d.runs[0]);
  // Version 4 requires them.
  nlohmann::json v4 = doc;
  v4["schema_version"] = 4;
  try {
    document_from_json(v4, "v4.json");
    ADD_FAILURE() << "a version-4 summary without joint_limit_nodes was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.pointer(), "/runs/0/summary/joint_limit_nodes") << e.what();
  }
}

// Versions 4 and 5 still read, each without what the next added; the next requires it.
TEST_F(Record, SchemaVersionsFourAndFiveStillRead) {
  struct Case {
    int version;
    void (*drop)(nlohmann::json&);
    RunRecord (*expected)();
    const char* required_next;  // the field the version after requires
  };
  for (const Case& c : {Case{4, drop_sq_integral, record_before_schema_5, "/runs/0/summary/tau_norm_sq_integral"},
                        Case{5, drop_orientation_error, record_before_schema_6, "/runs/0/summary/orientation_error_max"}}) {
    SCOPED_TRACE(c.version);
    nlohmann::json run = run_to_json(full_record());
    c.drop(run);
    const nlohmann::json doc = {{"schema_version", c.version}, {"provenance", {{"version", "0.1.0"}}}, {"runs", {run}}};
    const ResultsDocument d = document_from_json(doc, "old.json");
    ASSERT_EQ(d.runs.size(), 1u);
    expect_same(c.expected(), d.runs[0]);
    nlohmann::json next = doc;
    next["schema_version"] = c.version + 1;
    try {
      document_from_json(next, "next.json");
      ADD_FAILURE() << "a version-" << c.version + 1 << " summary without " << c.required_next << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), c.required_next) << e.what();
    }
  }
}

TEST(RecordJson, DivergedIsAStatusApartFromSolverError) {
  EXPECT_EQ(to_string(Status::diverged), "diverged");
  EXPECT_EQ(status_from_string("diverged"), Status::diverged);
  EXPECT_NE(Status::diverged, Status::solver_error);
  EXPECT_NE(status_names().find("diverged"), std::string::npos);
  RunRecord r = full_record();
  r.status = Status::diverged;
  r.message = "t = 0.2 s: the torques diverged";
  const nlohmann::json j = run_to_json(r);
  EXPECT_EQ(j["status"], "diverged");
  expect_same(r, run_from_json(JsonField(j, "mem")));
  // Every status reads back as itself, in the current schema and in older ones.
  for (const char* name :
       {"ok", "not_converged", "singular", "infeasible", "solver_error", "diverged", "time_limit", "crash"})
    for (int version = kOldestSchemaVersion; version <= kSchemaVersion; ++version) {
      nlohmann::json k = j;
      k["status"] = name;
      if (version < 2) {
        k["solver"] = k["method"];
        k.erase("method");
      }
      EXPECT_EQ(to_string(run_from_json(JsonField(k, "mem"), version).status), name) << "version " << version;
    }
}

TEST(RecordJson, RefusalsNameTheField) {
  const nlohmann::json good = run_to_json(full_record());
  const std::vector<std::pair<std::string, nlohmann::json>> bad = {
      {"/method", nullptr},
      {"/status", "finished"},
      {"/cell/key", "0123"},
      {"/series_id", "../../etc/passwd"},
      {"/events_id", "../x"},
      {"/events", "plan"},
      {"/summary/steps", -1},
      {"/options", "r=0.3"},
      {"/kind", "remote"},
      {"/summary/joint_limit_nodes", -1},
      {"/summary/joint_limit_excursion_max", -0.5},
      {"/summary/tau_norm_sq_integral", -1.0},
      {"/gap/peak", 0.0},
      {"/gap/sum_squares", "big"},
      {"/gap/peak_optimum", 3},
      {"/gap/best", 1.0},
  };
  for (const auto& [pointer, value] : bad) {
    nlohmann::json j = good;
    j[nlohmann::json::json_pointer(pointer)] = value;
    try {
      run_from_json(JsonField(j, "f.json", "/runs/3"));
      ADD_FAILURE() << pointer << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.pointer(), "/runs/3" + pointer) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind("f.json: /runs/3" + pointer, 0), 0u) << e.what();
    }
  }
}

TEST(RecordCsv, FieldsWithCommasQuotesAndNewlinesAreQuoted) {
  EXPECT_EQ(csv_field("plain"), "plain");
  EXPECT_EQ(csv_field("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  RunRecord r = full_record();
  r.message = "a, \"quoted\"\nmessage";
  const std::string csv = runs_csv({r}, nlohmann::json::object());
  EXPECT_NE(csv.find(csv_field(r.message)), std::string::npos);
}

// The joint-range measures are columns of their own, beside the torque-limit count; a run that
// measured nothing leaves every summary column empty and the row as long as the header.
TEST(RecordCsv, JointRangeColumns) {
  RunRecord r = full_record();
  r.options = nlohmann::json::object();
  r.message = "m";
  RunRecord none = r;
  none.measured = false;
  none.summary = RunSummary{};
  const std::string csv = runs_csv({r, none}, nlohmann::json::object());
  std::istringstream in(csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    rows.push_back(cells);
  }
  ASSERT_EQ(rows.size(), 3u);
  const auto& h = rows[0];
  const auto col = [&](const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    EXPECT_NE(it, h.end()) << name;
    return static_cast<std::size_t>(it - h.begin());
  };
  const std::size_t nodes = col("joint_limit_nodes"), excursion = col("joint_limit_excursion_max");
  EXPECT_EQ(nodes, col("limit_violations") + 1);
  EXPECT_EQ(rows[1][nodes], "5");
  EXPECT_EQ(std::stod(rows[1][excursion]), 0.125);
  EXPECT_EQ(std::stod(rows[1][col("time_total_s")]), 0.03);
  EXPECT_EQ(rows[1].size(), h.size());
  EXPECT_EQ(rows[2].size(), h.size());
  EXPECT_EQ(rows[2][nodes], "");
  EXPECT_EQ(rows[2][col("cell_key")], r.cell->key);
}

}  // namespace
}  // namespace rrb
