// Shared by the whole-path optimum's tests (test_inf_global*.cpp): a run through the runner as a
// JSON record, its peak and events, and paper-3r's default run, solved once per test program.
#pragma once

#include <string>
#include <vector>

#include "bench/record/results_io.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/problem_file.hpp"

namespace rrb::testing {

// A run through the runner, as `rrbench run` does it; returns the JSON record.
inline nlohmann::json run(const Problem& p, const std::string& method, const OptionText& options = {}) {
  return run_to_json(execute_run(p, MethodSpec{method, method, options}, RolloutOptions{}));
}
inline double peak_of(const nlohmann::json& r) { return r.at("summary").at("tau_norm_peak").get<double>(); }
// A run's events of one type.
inline std::vector<nlohmann::json> events_of(const nlohmann::json& r, const std::string& type) {
  std::vector<nlohmann::json> out;
  for (const auto& e : r.at("events"))
    if (e.at("type") == type) out.push_back(e);
  return out;
}

// The paper's problem at the default N = 100, solved once for the tests that need it.
inline const nlohmann::json& paper_default() {
  static const nlohmann::json r = run(load_catalogue_problem("paper-3r"), "ipopt-inf-global");
  return r;
}

}  // namespace rrb::testing
