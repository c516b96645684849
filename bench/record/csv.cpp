#include "bench/record/csv.hpp"

#include <iterator>
#include <set>
#include <sstream>
#include <stdexcept>

#include "problems/io/text.hpp"

namespace rrb {
namespace {

std::string number(double v) { return format_number(v, 17); }  // exact: a double read back is the same double

std::string value_text(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return number(v.get<double>());
  return v.dump();
}

// The summary's columns, in the order of a row (empty for a run that measured nothing).
const char* kSummaryColumns[] = {"eps_mean",
                                 "eps_max",
                                 "beta_mean",
                                 "beta_max",
                                 "tau_norm_peak",
                                 "tau_norm_sq_integral",
                                 "path_error_max",
                                 "path_error_rms",
                                 "orientation_error_max",
                                 "orientation_error_rms",
                                 "steps",
                                 "nodes",
                                 "limit_violations",
                                 "joint_limit_nodes",
                                 "joint_limit_excursion_max",
                                 "time_per_step_median_us",
                                 "time_per_step_p95_us",
                                 "time_per_step_max_us",
                                 "runner_overhead_per_step_us",
                                 "setup_s",
                                 "time_per_path_s",
                                 "time_total_s"};

const char* kProvenance[] = {"version", "git_commit", "date", "compiler", "build_type", "cpu_model", "host"};

}  // namespace

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string runs_csv(const std::vector<RunRecord>& runs, const nlohmann::json& document_provenance) {
  std::set<std::string> option_names;
  for (const RunRecord& r : runs)
    for (const auto& [k, v] : r.options.items()) option_names.insert(k);
  std::ostringstream o;
  std::vector<std::string> header = {"problem", "problem_sha256", "dof", "method", "label", "kind", "repeat"};
  for (const auto& k : option_names) header.push_back("option." + k);
  header.push_back("status");
  header.push_back("message");
  for (const char* h : kSummaryColumns) header.push_back(h);
  for (const char* h : {"gap_peak", "gap_peak_optimum", "gap_sum_squares", "gap_sum_squares_optimum"})
    header.push_back(h);
  for (const char* h : {"cell_key", "suite", "cell_index", "program_version", "timing_comparable"}) header.push_back(h);
  for (const char* p : kProvenance) header.push_back(std::string("provenance.") + p);
  for (std::size_t i = 0; i < header.size(); ++i) o << (i ? "," : "") << csv_field(header[i]);
  o << "\n";
  for (const RunRecord& r : runs) {
    std::vector<std::string> row = {r.problem,
                                    r.problem_sha256,
                                    std::to_string(r.dof),
                                    r.method,
                                    r.label,
                                    std::string(to_string(r.kind)),
                                    std::to_string(r.repeat)};
    for (const auto& k : option_names) row.push_back(r.options.contains(k) ? value_text(r.options[k]) : "");
    row.push_back(std::string(to_string(r.status)));
    row.push_back(r.message);
    const RunSummary& s = r.summary;
    const std::size_t summary_at = row.size();
    if (r.measured) {
      for (double v :
           {s.eps_mean, s.eps_max, s.beta_mean, s.beta_max, s.tau_norm_peak, s.tau_norm_sq_integral, s.path_error_max,
            s.path_error_rms, s.orientation_error_max, s.orientation_error_rms})
        row.push_back(number(v));
      for (int v : {s.steps, s.nodes, s.limit_violations, s.joint_limit_nodes}) row.push_back(std::to_string(v));
      for (double v :
           {s.joint_limit_excursion_max, s.time_per_step.median_us, s.time_per_step.p95_us, s.time_per_step.max_us,
            s.runner_overhead_per_step_us, s.setup_s, s.time_per_path_s, s.time_total_s})
        row.push_back(number(v));
    } else {
      row.insert(row.end(), std::size(kSummaryColumns), "");
    }
    if (row.size() - summary_at != std::size(kSummaryColumns))
      throw std::logic_error("runs_csv: the summary's values do not match its columns");
    row.push_back(r.gap.peak ? number(*r.gap.peak) : "");
    row.push_back(r.gap.peak_optimum);
    row.push_back(r.gap.sum_squares ? number(*r.gap.sum_squares) : "");
    row.push_back(r.gap.sum_squares_optimum);
    row.push_back(r.cell ? r.cell->key : "");
    row.push_back(r.cell ? r.cell->suite : "");
    row.push_back(r.cell ? std::to_string(r.cell->index) : "");
    row.push_back(r.program_version);
    row.push_back(r.timing_comparable ? "true" : "false");
    const nlohmann::json& prov = r.provenance.is_object() ? r.provenance : document_provenance;
    for (const char* p : kProvenance) row.push_back(prov.is_object() && prov.contains(p) ? value_text(prov[p]) : "");
    for (std::size_t i = 0; i < row.size(); ++i) o << (i ? "," : "") << csv_field(row[i]);
    o << "\n";
  }
  return o.str();
}

}  // namespace rrb
