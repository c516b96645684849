#include "bench/results.hpp"

#include <unistd.h>

#include <Eigen/Core>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "problems/json_input.hpp"
#include "rrb_git.hpp"

namespace rrb {
namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) return line.substr(line.find_first_not_of(' ', c + 1));
    }
  return "unknown";
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

nlohmann::json matrix_columns(const Eigen::MatrixXd& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    nlohmann::json col = nlohmann::json::array();
    for (Eigen::Index r = 0; r < m.rows(); ++r) col.push_back(m(r, c));
    a.push_back(std::move(col));
  }
  return a;
}

std::string cell(double v, int precision = 4) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

}  // namespace

nlohmann::json provenance() {
  return {{"program", "rrbench"},
          {"version", RRB_VERSION},
          {"git_commit", RRB_GIT_COMMIT},
          {"date", utc_now()},
          {"compiler", RRB_COMPILER},
          {"cxx_flags", RRB_CXX_FLAGS},
          {"build_type", RRB_BUILD_TYPE},
          {"cpu_model", cpu_model()},
          {"host", host_name()},
          {"libraries",
           {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) +
                          "." + std::to_string(EIGEN_MINOR_VERSION)},
            {"ipopt", RRB_IPOPT_VERSION},
            {"nlopt", RRB_NLOPT_VERSION}}}};
}

nlohmann::json run_to_json(const Problem& p, const std::string& solver, const nlohmann::json& options,
                           const RunRecord& r, int repeat) {
  const RunSummary& s = r.summary;
  nlohmann::json j = {
      {"problem", p.name},
      {"problem_sha256", p.sha256},
      {"dof", p.robot.dof()},
      {"solver", solver},
      {"kind", r.whole_path ? "whole_path" : "local"},
      {"options", options},
      {"status", std::string(to_string(r.status))},
      {"message", r.message},
      {"repeat", repeat},
      {"summary",
       {{"eps_mean", s.eps_mean},
        {"eps_max", s.eps_max},
        {"beta_mean", s.beta_mean},
        {"beta_max", s.beta_max},
        {"tau_norm_peak", s.tau_norm_peak},
        {"path_error_max", s.path_error_max},
        {"path_error_rms", s.path_error_rms},
        {"steps", s.steps},
        {"nodes", s.nodes},
        {"limit_violations", s.limit_violations},
        {"time_per_step_us",
         {{"median", s.time_per_step.median_us}, {"p95", s.time_per_step.p95_us}, {"max", s.time_per_step.max_us}}},
        {"runner_overhead_per_step_us", s.runner_overhead_per_step_us},
        {"setup_s", s.setup_s},
        {"time_per_path_s", r.time_per_path_s},
        {"time_total_s", s.time_total_s}}},
      {"counters", r.counters},
      {"events", nlohmann::json::array()}};
  for (const Event& e : r.events) j["events"].push_back({{"t", e.t}, {"type", e.type}, {"data", e.data}});
  const Series& ser = r.series;
  if (!ser.t.empty()) {
    nlohmann::json x = nlohmann::json::array();
    for (Eigen::Index c = 0; c < ser.x.cols(); ++c) x.push_back({ser.x(0, c), ser.x(1, c)});
    j["series"] = {{"t", ser.t},
                   {"q", matrix_columns(ser.q)},
                   {"qd", matrix_columns(ser.qd)},
                   {"qdd", matrix_columns(ser.qdd)},
                   {"tau", matrix_columns(ser.tau)},
                   {"tau_norm", matrix_columns(ser.tau_norm)},
                   {"eps", ser.eps},
                   {"beta", ser.beta},
                   {"x", x},
                   {"path_error", ser.path_error}};
  }
  return j;
}

nlohmann::json results_document(nlohmann::json runs) {
  return {{"schema_version", kSchemaVersion}, {"provenance", provenance()}, {"runs", std::move(runs)}};
}

void write_file_atomically(const std::string& path, const std::string& text) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (target.has_parent_path() && !fs::is_directory(target.parent_path()))
    throw std::runtime_error(path + ": cannot write: the folder " + target.parent_path().string() +
                             " does not exist");
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(tmp + ": write failed");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

void check_output_folder(const std::string& option, const std::string& path) {
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (!dir.empty() && !std::filesystem::is_directory(dir))
    throw InputError("command line", option + " " + path, "a file in an existing folder", "no folder " + dir.string());
}

std::string markdown_table(const nlohmann::json& runs) {
  std::ostringstream o;
  o << "| problem | method | status | eps mean | beta mean | peak abs(tau') | limit viol. | path err max (m) "
       "| us/step median | us/step p95 | run (s) |\n"
    << "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& r : runs) {
    const bool whole = r.value("kind", "local") == "whole_path";
    o << "| " << r.at("problem").get<std::string>() << " | " << r.value("label", r.at("solver").get<std::string>())
      << (whole ? " (whole path)" : "") << " | " << r.at("status").get<std::string>() << " | ";
    if (!r.contains("summary")) {  // a suite cell that crashed or was killed measured nothing
      o << "- | - | - | - | - | - | - | - |\n";
      continue;
    }
    const auto& s = r.at("summary");
    o << cell(s.at("eps_mean")) << " | " << cell(s.at("beta_mean")) << " | " << cell(s.at("tau_norm_peak")) << " | "
      << s.at("limit_violations").get<int>() << " | " << cell(s.at("path_error_max"), 3) << " | "
      << cell(s.at("time_per_step_us").at("median"), 3) << " | " << cell(s.at("time_per_step_us").at("p95"), 3)
      << " | " << cell(s.at("time_total_s"), 3) << " |\n";
  }
  return o.str();
}

}  // namespace rrb
