#include "bench/record/results_io.hpp"

#include <filesystem>
#include <cmath>
#include <limits>

#include "bench/record/atomic_file.hpp"
#include "bench/record/provenance.hpp"
#include "problems/io/problem_file.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kMaxInt = std::numeric_limits<int>::max();

json matrix_columns(const Eigen::MatrixXd& m) {
  json a = json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    json col = json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) col.push_back(m(r, c));
    a.push_back(std::move(col));
  }
  return a;
}

// An array of `nodes` columns of `rows` finite numbers each (rows < 0: any one length).
Eigen::MatrixXd matrix_from_columns(const JsonField& f, std::size_t nodes, int rows) {
  if (!f.json().is_array() || f.size() != nodes)
    f.fail("an array of " + std::to_string(nodes) + " columns (one per node)");
  Eigen::MatrixXd m;
  for (std::size_t c = 0; c < nodes; ++c) {
    const JsonField col = f.at(c);
    const Eigen::VectorXd v = col.vector(rows);
    if (c == 0) {
      rows = static_cast<int>(v.size());
      m.resize(rows, static_cast<Eigen::Index>(nodes));
    }
    m.col(static_cast<Eigen::Index>(c)) = v;
  }
  return m;
}

std::vector<double> numbers_of_length(const JsonField& f, std::size_t nodes) {
  if (!f.json().is_array() || f.size() != nodes) f.fail("an array of " + std::to_string(nodes) + " numbers");
  std::vector<double> v;
  v.reserve(nodes);
  for (std::size_t i = 0; i < nodes; ++i) v.push_back(f.at(i).number());
  return v;
}

json summary_to_json(const RunSummary& s) {
  return {{"eps_mean", s.eps_mean},
          {"eps_max", s.eps_max},
          {"beta_mean", s.beta_mean},
          {"beta_max", s.beta_max},
          {"tau_norm_peak", s.tau_norm_peak},
          {"tau_norm_sq_integral", s.tau_norm_sq_integral},
          {"path_error_max", s.path_error_max},
          {"path_error_rms", s.path_error_rms},
          {"orientation_error_max", s.orientation_error_max},
          {"orientation_error_rms", s.orientation_error_rms},
          {"steps", s.steps},
          {"nodes", s.nodes},
          {"limit_violations", s.limit_violations},
          {"joint_limit_nodes", s.joint_limit_nodes},
          {"joint_limit_excursion_max", s.joint_limit_excursion_max},
          {"time_per_step_us",
           {{"median", s.time_per_step.median_us}, {"p95", s.time_per_step.p95_us}, {"max", s.time_per_step.max_us}}},
          {"runner_overhead_per_step_us", s.runner_overhead_per_step_us},
          {"setup_s", s.setup_s},
          {"time_per_path_s", s.time_per_path_s},
          {"time_total_s", s.time_total_s}};
}

RunSummary summary_from_json(const JsonField& f, int schema_version) {
  if (!f.json().is_object()) f.fail("a summary object");
  RunSummary s;
  s.eps_mean = f.at("eps_mean").number();
  s.eps_max = f.at("eps_max").number();
  s.beta_mean = f.at("beta_mean").number();
  s.beta_max = f.at("beta_max").number();
  s.tau_norm_peak = f.at("tau_norm_peak").number();
  // Before 5 the integral of |tau'|^2 was not measured: 0, which no gap is computed from.
  if (schema_version >= 5) s.tau_norm_sq_integral = f.at("tau_norm_sq_integral").non_negative();
  s.path_error_max = f.at("path_error_max").number();
  s.path_error_rms = f.at("path_error_rms").number();
  if (schema_version >= 6) {  // before 6 no task had an orientation: 0
    s.orientation_error_max = f.at("orientation_error_max").non_negative();
    s.orientation_error_rms = f.at("orientation_error_rms").non_negative();
  }
  s.steps = f.at("steps").integer(0, kMaxInt);
  s.nodes = f.at("nodes").integer(0, kMaxInt);
  s.limit_violations = f.at("limit_violations").integer(0, kMaxInt);
  if (schema_version >= 4) {  // before 4 joint ranges were not measured: 0, as for a robot without them
    s.joint_limit_nodes = f.at("joint_limit_nodes").integer(0, kMaxInt);
    s.joint_limit_excursion_max = f.at("joint_limit_excursion_max").non_negative();
  }
  const JsonField t = f.at("time_per_step_us");
  s.time_per_step.median_us = t.at("median").number();
  s.time_per_step.p95_us = t.at("p95").number();
  s.time_per_step.max_us = t.at("max").number();
  s.runner_overhead_per_step_us = f.at("runner_overhead_per_step_us").number();
  s.setup_s = f.at("setup_s").number();
  s.time_per_path_s = f.at("time_per_path_s").number();
  s.time_total_s = f.at("time_total_s").number();
  return s;
}

nlohmann::json gap_to_json(const OptimumGap& g) {
  json j = json::object();
  if (g.peak) {
    j["peak"] = *g.peak;
    j["peak_optimum"] = g.peak_optimum;
  }
  if (g.sum_squares) {
    j["sum_squares"] = *g.sum_squares;
    j["sum_squares_optimum"] = g.sum_squares_optimum;
  }
  return j;
}

OptimumGap gap_from_json(const JsonField& f) {
  if (!f.json().is_object()) f.fail("a gap object {\"peak\", \"peak_optimum\", \"sum_squares\", \"sum_squares_optimum\"}");
  f.only_keys({"peak", "peak_optimum", "sum_squares", "sum_squares_optimum"});
  OptimumGap g;
  if (auto v = f.find("peak")) {
    g.peak = v->positive();
    g.peak_optimum = f.at("peak_optimum").string();
  }
  if (auto v = f.find("sum_squares")) {
    g.sum_squares = v->positive();
    g.sum_squares_optimum = f.at("sum_squares_optimum").string();
  }
  return g;
}

RunKind kind_from(const JsonField& f) {
  const std::string k = f.string();
  if (k == "local") return RunKind::local;
  if (k == "whole_path") return RunKind::whole_path;
  if (k == "unknown") return RunKind::unknown;
  f.fail("\"local\", \"whole_path\" or \"unknown\"");
}

std::string key_of(const JsonField& f) {
  const std::string k = f.string();
  if (!is_sha256_hex(k)) f.fail("a SHA-256 key (64 lower-case hex digits)");
  return k;
}

// The identity a run's stored series is named by when it is not a suite cell's.
std::string identity_hash(const RunRecord& r) {
  return sha256_hex(json{{"problem_sha256", r.problem_sha256},
                         {"problem", r.problem},
                         {"method", r.method},
                         {"label", r.label},
                         {"options", r.options},
                         {"repeat", r.repeat},
                         {"program_version", r.program_version}}
                        .dump());
}

// The folder beside a results file: F.SUFFIX for F.json (for a file F without that extension, F.SUFFIX too).
std::string folder_beside(const std::string& results_file, const char* suffix) {
  const fs::path p(results_file);
  const std::string stem = p.extension() == ".json" ? p.stem().string() : p.filename().string();
  return (p.parent_path() / (stem + suffix)).string();
}

fs::path series_path(const std::string& results_file, const std::string& id) {
  return fs::path(series_folder(results_file)) / (id + ".json");
}

fs::path events_path(const std::string& results_file, const std::string& id) {
  return fs::path(events_folder(results_file)) / (id + ".json");
}

// The JSON of a detail file, or null when there is none (an id whose file is missing).
json read_detail_file(const fs::path& p) {
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) return nullptr;
  return read_json_file(p.string());
}

void write_detail_file(const fs::path& p, const json& j) {
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error(p.parent_path().string() + ": cannot create the folder: " + ec.message());
  write_file_atomically(p.string(), j.dump() + "\n");
}

}  // namespace

std::string_view to_string(RunKind k) {
  switch (k) {
    case RunKind::local:
      return "local";
    case RunKind::whole_path:
      return "whole_path";
    case RunKind::unknown:
      return "unknown";
  }
  return "unknown";
}

bool is_sha256_hex(const std::string& s) {
  if (s.size() != 64) return false;
  for (char c : s)
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) return false;
  return true;
}

json series_to_json(const Series& ser) {
  json x = matrix_columns(ser.x);
  json j = {{"t", ser.t},
          {"q", matrix_columns(ser.q)},
          {"qd", matrix_columns(ser.qd)},
          {"qdd", matrix_columns(ser.qdd)},
          {"tau", matrix_columns(ser.tau)},
          {"tau_norm", matrix_columns(ser.tau_norm)},
          {"eps", ser.eps},
          {"beta", ser.beta},
          {"x", x},
          {"path_error", ser.path_error}};
  if (!ser.orientation_error.empty()) j["orientation_error"] = ser.orientation_error;
  if (ser.q_min.size() > 0) {  // per joint [min, max], null for an unbounded side
    json r = json::array();
    const auto bound = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
    for (Eigen::Index i = 0; i < ser.q_min.size(); ++i) r.push_back({bound(ser.q_min[i]), bound(ser.q_max[i])});
    j["q_range"] = r;
  }
  return j;
}

Series series_from_json(const JsonField& f, int dof) {
  if (!f.json().is_object()) f.fail("a series object");
  f.only_keys({"t", "q", "qd", "qdd", "tau", "tau_norm", "eps", "beta", "x", "path_error", "orientation_error",
               "q_range"});
  Series s;
  const JsonField t = f.at("t");
  if (!t.json().is_array() || t.size() == 0) t.fail("a non-empty array of node times");
  const std::size_t nodes = t.size();
  s.t = numbers_of_length(t, nodes);
  s.eps = numbers_of_length(f.at("eps"), nodes);
  s.beta = numbers_of_length(f.at("beta"), nodes);
  s.path_error = numbers_of_length(f.at("path_error"), nodes);
  if (auto v = f.find("orientation_error")) s.orientation_error = numbers_of_length(*v, nodes);
  const int n = dof > 0 ? dof : -1;
  s.q = matrix_from_columns(f.at("q"), nodes, n);
  const int rows = static_cast<int>(s.q.rows());
  s.qd = matrix_from_columns(f.at("qd"), nodes, rows);
  s.qdd = matrix_from_columns(f.at("qdd"), nodes, rows);
  s.tau = matrix_from_columns(f.at("tau"), nodes, rows);
  s.tau_norm = matrix_from_columns(f.at("tau_norm"), nodes, rows);
  s.x = matrix_from_columns(f.at("x"), nodes, -1);
  if (auto r = f.find("q_range")) {
    if (!r->json().is_array() || static_cast<int>(r->size()) != rows) r->fail("an array of " + std::to_string(rows) + " [min, max] pairs");
    s.q_min.resize(rows);
    s.q_max.resize(rows);
    for (int i = 0; i < rows; ++i) {
      const JsonField pair = r->at(static_cast<std::size_t>(i));
      if (!pair.json().is_array() || pair.size() != 2) pair.fail("a [min, max] pair (null: unbounded)");
      const JsonField lo = pair.at(std::size_t{0}), hi = pair.at(std::size_t{1});
      s.q_min[i] = lo.json().is_null() ? -std::numeric_limits<double>::infinity() : lo.number();
      s.q_max[i] = hi.json().is_null() ? std::numeric_limits<double>::infinity() : hi.number();
      if (!(s.q_min[i] <= s.q_max[i])) pair.fail("min <= max");
    }
  }
  return s;
}

json events_to_json(const EventLog& events) {
  json a = json::array();
  for (const Event& e : events) a.push_back({{"t", e.t}, {"type", e.type}, {"data", e.data}});
  return a;
}

EventLog events_from_json(const JsonField& f) {
  if (!f.json().is_array()) f.fail("an array of events");
  EventLog events;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const JsonField e = f.at(i);
    Event ev;
    ev.t = e.at("t").number();
    ev.type = e.at("type").string();
    if (auto d = e.find("data")) ev.data = d->json();
    events.push_back(std::move(ev));
  }
  return events;
}

json run_to_json(const RunRecord& r) {
  json j = {{"problem", r.problem},
            {"problem_sha256", r.problem_sha256},
            {"dof", r.dof},
            {"method", r.method},
            {"label", r.label},
            {"kind", std::string(to_string(r.kind))},
            {"options", r.options},
            {"repeat", r.repeat},
            {"status", std::string(to_string(r.status))},
            {"message", r.message}};
  if (!r.task.empty()) j["task"] = r.task;
  if (r.measured) j["summary"] = summary_to_json(r.summary);
  if (!r.gap.empty()) j["gap"] = gap_to_json(r.gap);
  j["counters"] = r.counters;
  if (!r.events.empty() || r.events_id.empty()) j["events"] = events_to_json(r.events);  // absent: beside the file
  if (!r.start_optimisation.is_null()) j["start_optimisation"] = r.start_optimisation;
  if (r.cell)
    j["cell"] = {{"key", r.cell->key},
                 {"suite", r.cell->suite},
                 {"index", r.cell->index},
                 {"series", r.cell->series},
                 {"time_limit_s", r.cell->time_limit_s}};
  if (!r.program_version.empty()) j["program_version"] = r.program_version;
  if (!r.provenance.is_null()) j["provenance"] = r.provenance;
  if (r.cell) {
    j["wall_s"] = r.wall_s;
    j["jobs"] = r.jobs;
    j["timing_comparable"] = r.timing_comparable;
  }
  if (!r.events_id.empty()) j["events_id"] = r.events_id;
  if (!r.series_id.empty()) j["series_id"] = r.series_id;
  if (!r.series.empty()) j["series"] = series_to_json(r.series);
  return j;
}

RunRecord run_from_json(const JsonField& f, int schema_version) {
  if (!f.json().is_object()) f.fail("a run object");
  RunRecord r;
  r.problem = f.at("problem").string();
  if (auto v = f.find("problem_sha256")) r.problem_sha256 = v->string();
  if (auto v = f.find("dof")) r.dof = v->integer(0, 100000);
  if (auto v = f.find("task")) {
    r.task = v->string();
    if (r.task != "planar-position" && r.task != "position" && r.task != "pose")
      v->fail("\"planar-position\", \"position\" or \"pose\"");
  }
  const char* method_key = schema_version >= 2 ? "method" : "solver";
  r.method = f.at(method_key).string();
  if (r.method.empty()) f.at(method_key).fail("a method name");
  r.label = f.has("label") ? f.at("label").string() : r.method;
  if (auto v = f.find("kind")) r.kind = kind_from(*v);
  if (auto v = f.find("options")) {
    if (!v->json().is_object()) v->fail("an object of option values");
    r.options = v->json();
  }
  if (auto v = f.find("repeat")) r.repeat = v->integer(1, 1000000);
  const JsonField status = f.at("status");
  const auto st = status_from_string(status.string());
  if (!st) status.fail("a status (one of " + status_names() + ")");
  r.status = *st;
  if (auto v = f.find("message")) r.message = v->string();
  if (auto v = f.find("summary")) {
    r.summary = summary_from_json(*v, schema_version);
    r.measured = true;
  } else {
    r.measured = false;
    if (r.status == Status::ok) f.fail("an ok run with a summary", "an ok run without one");
  }
  if (auto v = f.find("gap"); v && schema_version >= 5) r.gap = gap_from_json(*v);
  if (auto v = f.find("counters")) {
    if (!v->json().is_object()) v->fail("an object of counters");
    r.counters = v->json();
  }
  if (auto v = f.find("events")) r.events = events_from_json(*v);
  if (auto v = f.find("start_optimisation")) {
    if (!v->json().is_object()) v->fail("an object");
    r.start_optimisation = v->json();
  }
  if (auto c = f.find("cell")) {
    if (!c->json().is_object()) c->fail("a cell object {\"key\", \"index\", ...}");
    CellInfo cell;
    cell.key = key_of(c->at("key"));
    cell.index = static_cast<std::size_t>(c->at("index").integer(0, kMaxInt));
    if (auto v = c->find("suite")) cell.suite = v->string();
    if (auto v = c->find("series")) cell.series = v->boolean();
    if (auto v = c->find("time_limit_s")) cell.time_limit_s = v->non_negative();
    r.cell = std::move(cell);
  }
  if (auto v = f.find("program_version")) r.program_version = v->string();
  if (auto v = f.find("provenance")) {
    if (!v->json().is_object()) v->fail("a provenance object");
    r.provenance = v->json();
  }
  if (auto v = f.find("wall_s")) r.wall_s = v->non_negative();
  if (auto v = f.find("jobs")) r.jobs = v->integer(1, 100000);
  if (auto v = f.find("timing_comparable")) r.timing_comparable = v->boolean();
  if (auto v = f.find("events_id")) r.events_id = key_of(*v);
  if (auto v = f.find("series_id")) r.series_id = key_of(*v);
  if (auto v = f.find("series")) r.series = series_from_json(*v, r.dof);
  return r;
}

ResultsDocument new_document(std::vector<RunRecord> runs) {
  ResultsDocument d;
  d.schema_version = kSchemaVersion;
  d.provenance = provenance();
  d.runs = std::move(runs);
  assign_optimum_gaps(d.runs);
  return d;
}

json document_to_json(const ResultsDocument& doc) {
  json j = {{"schema_version", kSchemaVersion}, {"provenance", doc.provenance}, {"runs", json::array()}};
  for (const RunRecord& r : doc.runs) j["runs"].push_back(run_to_json(r));
  if (!doc.suite.is_null()) j["suite"] = doc.suite;
  if (doc.jobs > 0) j["jobs"] = doc.jobs;
  if (!doc.merged_from.is_null()) {
    j["merged_from"] = doc.merged_from;
    j["duplicates_dropped"] = doc.duplicates_dropped;
  }
  return j;
}

ResultsDocument document_from_json(const json& doc, const std::string& file) {
  const JsonField root(doc, file);
  if (!doc.is_object() || !doc.contains("runs") || !doc["runs"].is_array())
    root.fail("a results document {\"schema_version\", \"provenance\", \"runs\": [...]}");
  ResultsDocument d;
  d.schema_version = root.at("schema_version").integer(kOldestSchemaVersion, kSchemaVersion);
  if (auto p = root.find("provenance")) {
    if (!p->json().is_object()) p->fail("a provenance object");
    d.provenance = p->json();
  }
  const JsonField runs = root.at("runs");
  for (std::size_t i = 0; i < runs.size(); ++i) d.runs.push_back(run_from_json(runs.at(i), d.schema_version));
  if (auto s = root.find("suite")) {
    if (!s->json().is_object()) s->fail("a suite object");
    d.suite = s->json();
  }
  if (auto j = root.find("jobs")) d.jobs = j->integer(1, 100000);
  if (auto m = root.find("merged_from")) d.merged_from = m->json();
  if (auto m = root.find("duplicates_dropped")) d.duplicates_dropped = static_cast<std::size_t>(m->integer(0, kMaxInt));
  return d;
}

ResultsDocument read_results_file(const std::string& file, bool with_detail) {
  ResultsDocument d = document_from_json(read_json_file(file), file);
  if (with_detail)
    for (RunRecord& r : d.runs) {
      if (!r.series_id.empty() && r.series.empty()) {
        const fs::path p = series_path(file, r.series_id);
        const json s = read_detail_file(p);
        if (!s.is_null()) r.series = series_from_json(JsonField(s, p.string()), r.dof);
      }
      if (!r.events_id.empty() && r.events.empty()) {
        const fs::path p = events_path(file, r.events_id);
        const json e = read_detail_file(p);
        if (!e.is_null()) r.events = events_from_json(JsonField(e, p.string()));
      }
    }
  return d;
}

void write_results_file(const std::string& file, const ResultsDocument& doc) {
  write_file_atomically(file, document_to_json(doc).dump(1) + "\n");
}

std::string series_folder(const std::string& results_file) { return folder_beside(results_file, ".series"); }
std::string events_folder(const std::string& results_file) { return folder_beside(results_file, ".events"); }

void store_detail(const std::string& results_file, RunRecord& r) {
  if (r.series.empty() && r.events.empty()) return;
  const std::string id = r.cell ? r.cell->key : identity_hash(r);
  if (!r.series.empty()) {
    write_detail_file(series_path(results_file, id), series_to_json(r.series));
    r.series_id = id;
    r.series = Series{};
  }
  if (!r.events.empty()) {
    write_detail_file(events_path(results_file, id), events_to_json(r.events));
    r.events_id = id;
    r.events.clear();
  }
}

void copy_detail(const std::string& from_results_file, const std::string& to_results_file, const RunRecord& r) {
  // Each file is read and validated before it is written again; one that is not there is not
  // copied (the merged run names detail nobody has).
  if (!r.series_id.empty()) {
    const fs::path from = series_path(from_results_file, r.series_id);
    const json s = read_detail_file(from);
    if (!s.is_null())
      write_detail_file(series_path(to_results_file, r.series_id),
                        series_to_json(series_from_json(JsonField(s, from.string()), r.dof)));
  }
  if (!r.events_id.empty()) {
    const fs::path from = events_path(from_results_file, r.events_id);
    const json e = read_detail_file(from);
    if (!e.is_null())
      write_detail_file(events_path(to_results_file, r.events_id),
                        events_to_json(events_from_json(JsonField(e, from.string()))));
  }
}

}  // namespace rrb
