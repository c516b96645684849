#include "bench/runner.hpp"

#include <chrono>

#include "bench/results.hpp"
#include "solvers/method.hpp"

namespace rrb {

MethodSpec parse_method_spec(const std::string& text) {
  auto [name, options] = split_method_spec(text);
  method_registry().make(name, options);  // validates name and options now, not mid-suite
  return {text, name, options};
}

nlohmann::json execute_run(const Problem& p, const MethodSpec& spec, const RolloutOptions& options,
                           int repeat) {
  using Clock = std::chrono::steady_clock;
  RunRecord first;
  nlohmann::json option_values;
  std::vector<double> pooled;
  for (int rep = 0; rep < repeat; ++rep) {
    const auto t0 = Clock::now();
    MadeMethod made = method_registry().make(spec.method, spec.options);
    made.method->reset(p);
    const double setup = std::chrono::duration<double>(Clock::now() - t0).count();
    RolloutOptions o = options;
    o.record_series = options.record_series && rep == 0;
    RunRecord r = rollout(p, *made.method, o);
    r.summary.setup_s = setup;
    pooled.insert(pooled.end(), r.step_time_us.begin(), r.step_time_us.end());
    if (rep == 0) {
      first = std::move(r);
      option_values = std::move(made.options);
    }
  }
  first.summary.time_per_step = summarise_times(pooled);
  nlohmann::json j = run_to_json(p, spec.method, option_values, first, repeat);
  j["label"] = spec.label;
  return j;
}

}  // namespace rrb
