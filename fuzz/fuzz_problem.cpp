// libFuzzer target for the problem loader, the suite loader and the method-spec parser. Bad input must end as an
// InputError or OptionError (or std::out_of_range for an unknown method name); anything else
// escaping, a crash, or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/suite.hpp"
#include "problems/json_input.hpp"
#include "problems/problem.hpp"
#include "solvers/method.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // As a problem file.
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_discarded()) {
    try {
      rrb::parse_problem(j, "fuzz.json");
    } catch (const rrb::InputError&) {
    }
    // As a suite file (its problems by catalogue name, generated, or files relative to the cwd).
    try {
      rrb::parse_suite(j, "fuzz-suite.json", "");
    } catch (const rrb::InputError&) {
    }
  }
  // As a method spec "name:k=v,...", if it is short and on one line.
  if (size < 200 && text.find('\n') == std::string::npos) {
    try {
      const auto [name, options] = rrb::split_method_spec(text);
      rrb::method_registry().make(name, options);
    } catch (const rrb::OptionError&) {
    } catch (const std::out_of_range&) {
    }
  }
  return 0;
}
