// The entry of the report: the runs derived from the document's records, the report being written
// (index.md and its figures), and write_report, which calls each section in turn. The sections know
// no method; the paper's tables are called from here because they are about one method (TMA).
#include "bench/report/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "bench/record/atomic_file.hpp"
#include "bench/report/sections.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace report {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// A series is drawn only when it is consistent: t, eps, beta, path_error of one length N, tau_norm
// and q N columns of n values each.
bool consistent(const Series& s, int& joints) {
  const auto n_nodes = static_cast<Eigen::Index>(s.t.size());
  if (s.t.empty() || s.eps.size() != s.t.size() || s.beta.size() != s.t.size() || s.path_error.size() != s.t.size())
    return false;
  if (s.tau_norm.cols() != n_nodes || s.q.cols() != n_nodes || s.tau_norm.rows() == 0 ||
      s.tau_norm.rows() != s.q.rows())
    return false;
  joints = static_cast<int>(s.q.rows());
  return true;
}

std::map<std::string, std::string> families() {
  std::map<std::string, std::string> f;
  for (const MethodInfo& m : method_registry().list()) f[m.name] = std::string(to_string(m.family));
  return f;
}

}  // namespace

std::vector<Run> derive_runs(const ResultsDocument& doc) {
  const auto family = families();
  std::vector<Run> out;
  std::set<std::string> stems;
  for (std::size_t i = 0; i < doc.runs.size(); ++i) {
    const RunRecord& rec = doc.runs[i];
    Run r;
    r.record = &rec;
    r.index = i;
    r.problem_key = rec.problem_sha256.empty() ? rec.problem : rec.problem_sha256;
    r.status = std::string(to_string(rec.status));
    r.display = rec.kind == RunKind::whole_path ? rec.label + " (whole path)" : rec.label;
    const auto f = family.find(rec.method);
    r.family = f == family.end() ? "other" : f->second;
    r.ok = rec.status == Status::ok;
    r.optimised_start = !rec.start_optimisation.is_null();
    if (rec.measured) {
      const RunSummary& s = rec.summary;
      r.eps_mean = s.eps_mean;
      r.beta_mean = s.beta_mean;
      r.peak = s.tau_norm_peak;
      r.path_error_max = s.path_error_max;
      r.time_us = s.time_per_step.median_us;
      r.steps = s.steps;
    }
    if (rec.gap.peak) r.gap_peak = *rec.gap.peak;
    if (rec.gap.sum_squares) r.gap_sum_squares = *rec.gap.sum_squares;
    if (rec.cell && rec.cell->time_limit_s > 0)
      r.time_limit_s = rec.cell->time_limit_s;
    else if (const auto it = rec.options.find("time_limit_s");
             it != rec.options.end() && it->is_number() && it->get<double>() > 0)
      r.time_limit_s = it->get<double>();
    r.has_series = consistent(rec.series, r.joints);
    r.has_events = rec.events_id.empty() || !rec.events.empty();
    r.dof = rec.dof ? rec.dof : r.joints;
    // The stem is made here from sanitised text (and a counter), never a name taken as it is.
    const std::string base = slug(rec.problem) + "-" + slug(rec.label);
    std::string stem = base;
    for (int k = 2; stems.count(stem); ++k) stem = base + "-" + std::to_string(k);
    stems.insert(stem);
    r.stem = stem;
    out.push_back(std::move(r));
  }
  return out;
}

ProblemList problems_of(const std::vector<Run>& runs) {
  ProblemList p;
  std::map<std::string, int> name_count;
  for (const Run& r : runs)
    if (!p.names.count(r.problem_key)) {
      p.keys.push_back(r.problem_key);
      p.names[r.problem_key] = r.problem();
      ++name_count[r.problem()];
    }
  for (auto& [key, name] : p.names)  // one name, several contents: tell them apart by hash
    if (name_count[name] > 1 && key != name) name += " (" + key.substr(0, 8) + ")";
  return p;
}

std::string cell_text(std::string s, std::size_t max) {
  if (s.size() > max) s = s.substr(0, max - 3) + "...";
  std::string o;
  for (char c : s) {
    if (c == '|')
      o += "\\|";
    else if (c == '\n' || c == '\r')
      o += ' ';
    else
      o += c;
  }
  return o;
}

std::string count(std::size_t n, const std::string& noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

std::string option_text(const json& v) { return v.is_string() ? v.get<std::string>() : v.dump(); }

std::string slug(const std::string& s) {
  std::string o;
  for (char c : s.substr(0, 60)) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '_';
  return o.empty() ? "_" : o;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double geometric_mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double sum = 0;
  for (double x : v) sum += std::log(x);
  return std::exp(sum / static_cast<double>(v.size()));
}

json default_options(const std::string& method) {
  try {
    return method_registry().make(method, {}).options;
  } catch (const std::exception&) {
    return json::object();
  }
}

Report::Report(const fs::path& out, const std::vector<Run>& runs) : styles(runs), out_(out), data_(out / "data") {
  fs::create_directories(data_);
}

std::string Report::unique(const std::string& stem) {
  std::string s = stem;
  for (int k = 2; used_.count(s); ++k) s = stem + "-" + std::to_string(k);
  used_.insert(s);
  return s;
}

void Report::figure(const gnuplot::Figure& f, const std::string& look_at) {
  gnuplot::render(f, data_);
  const std::string alt = f.panels.size() == 1 ? f.panels[0].title : f.title;
  std::string alt_text;  // Markdown image text: no brackets
  for (char c : cell_text(alt, 200)) alt_text += (c == '[' || c == ']') ? ' ' : c;
  md << "![" << alt_text << "](" << f.name << ".png)\n\n" << look_at << " [SVG](" << f.name << ".svg)\n\n";
}

void Report::write_index() const { write_file_atomically((out_ / "index.md").string(), md.str()); }

}  // namespace report

void write_report(const ResultsDocument& document, const std::string& results_name, const std::string& out_dir) {
  using namespace report;
  const std::vector<Run> runs = derive_runs(document);
  Report rep{fs::path(out_dir), runs};
  const std::vector<Sweep> sweeps = find_sweeps(runs);
  section_overview(rep, document, results_name, runs);
  section_across_problems(rep, runs);
  section_gaps(rep, runs);
  section_arms(rep, runs);
  section_scaling(rep, runs);
  section_paper_tables(rep, runs, sweeps);  // TMA's: the paper's Tables 1 and 2 and Table 2's figure
  section_sweeps(rep, sweeps);
  section_histories(rep, runs);
  rep.write_index();
}

}  // namespace rrb
