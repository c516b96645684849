// Method specs as users write them: "name[:k=v,...]" on the command line and in suite files, and
// grids "name:k=[a,b],j=c" in suites. The one place where a spec is parsed and where an unknown
// method or a bad option becomes an InputError naming where the spec came from.
#pragma once

#include <string>
#include <vector>

#include "solvers/method.hpp"
#include "solvers/options.hpp"

namespace rrb {

struct MethodSpec {
  std::string label;   // as the user wrote it, e.g. "tma:r=0.3"
  std::string method;  // registered name
  OptionText options;  // name -> value text
};

// Parses and validates `text` (the method is made once, so a bad value fails now, not mid-suite).
// Every error is an InputError(file, pointer, ...): `file` and `pointer` say where the text came
// from ("command line", "-m tma:r=2"; a suite file and its JSON pointer).
MethodSpec parse_method_spec(const std::string& text, const std::string& file, const std::string& pointer);

// The method of a valid spec, with every option value (defaults included) in made.options.
MadeMethod make_method(const MethodSpec& spec);

// Expands "name:k=[a,b],j=c" into one spec text per point of the grid, in order ("name:k=a,j=c",
// "name:k=b,j=c"); a text without brackets is returned as it is. Throws OptionError for an empty,
// unclosed or too large grid.
std::vector<std::string> expand_method_grid(const std::string& text);

// The largest number of points one method entry's grid may expand to.
inline constexpr std::size_t kMaxGridPoints = 10000;

}  // namespace rrb
