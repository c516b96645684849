// libFuzzer target for the problem loader, the suite loader and the method-spec parser. Bad input must end as an
// InputError; anything else escaping, a crash, or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "bench/run/method_spec.hpp"
#include "bench/suite/suite.hpp"
#include "problems/io/json_input.hpp"
#include "problems/io/problem_file.hpp"
#include "solvers/method.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // As a problem file.
  // As the loaders read files: bounded depth, no NUL, no duplicate keys.
  nlohmann::json j;
  bool parsed = true;
  try {
    j = rrb::parse_json_text(text, "fuzz.json");
  } catch (const rrb::InputError&) {
    parsed = false;
  }
  if (parsed) {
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
      rrb::parse_method_spec(text, "fuzz", "method");
    } catch (const rrb::InputError&) {
    }
  }
  return 0;
}
