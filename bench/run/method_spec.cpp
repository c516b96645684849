#include "bench/run/method_spec.hpp"

#include <algorithm>
#include <sstream>

#include "problems/io/json_input.hpp"

namespace rrb {
namespace {

// Splits at commas outside brackets: "r=[0.1,0.2],k=0.9" -> {"r=[0.1,0.2]", "k=0.9"}.
std::vector<std::string> split_outside_brackets(const std::string& text) {
  std::vector<std::string> parts;
  std::string cur;
  int depth = 0;
  for (char c : text) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

}  // namespace

MethodSpec parse_method_spec(const std::string& text, const std::string& file, const std::string& pointer) {
  try {
    auto [name, options] = split_method_spec(text);
    method_registry().make(name, options);
    return {text, name, options};
  } catch (const OptionError& e) {
    throw InputError(file, pointer, e.expected() + " for option " + e.option() + " of " + text,
                     "\"" + e.found() + "\"");
  } catch (const UnknownMethodError& e) {
    throw InputError(file, pointer, "a registered method (one of " + e.known() + "; rrbench list)",
                     "\"" + e.name() + "\"");
  }
}

MadeMethod make_method(const MethodSpec& spec) { return method_registry().make(spec.method, spec.options); }

std::vector<std::string> expand_method_grid(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find('[') == std::string::npos) return {text};
  const std::string name = text.substr(0, colon);
  // Each option's list of values (a single value is a list of one).
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (const std::string& part : split_outside_brackets(text.substr(colon + 1))) {
    const auto eq = part.find('=');
    if (eq == std::string::npos) {
      axes.push_back({part, {}});  // left for the spec parser to reject with its own message
      continue;
    }
    const std::string key = part.substr(0, eq), value = part.substr(eq + 1);
    if (!value.empty() && value.front() == '[') {
      if (value.back() != ']' || value.size() < 3)
        throw OptionError(key, "a grid [v1,v2,...] with at least one value", value);
      const std::string inner = value.substr(1, value.size() - 2);
      if (inner.back() == ',' || inner.find('[') != std::string::npos)
        throw OptionError(key, "a grid [v1,v2,...] without empty or nested values", value);
      std::vector<std::string> values;
      std::stringstream in(inner);
      for (std::string v; std::getline(in, v, ',');) {
        if (v.empty()) throw OptionError(key, "a grid [v1,v2,...] without empty values", value);
        values.push_back(v);
      }
      axes.push_back({key, values});
    } else {
      if (value.find(']') != std::string::npos) throw OptionError(key, "a value or a grid [v1,v2,...]", value);
      axes.push_back({key, {value}});
    }
  }
  std::vector<std::string> out{name + ":"};
  for (const auto& [key, values] : axes) {
    // Checked before the product is built: a long grid of long grids must not exhaust memory.
    if (out.size() * std::max<std::size_t>(1, values.size()) > kMaxGridPoints)
      throw OptionError(key, "a grid of at most " + std::to_string(kMaxGridPoints) + " points per method entry",
                        "more");
    std::vector<std::string> next;
    for (const auto& prefix : out) {
      const std::string sep = prefix.back() == ':' ? "" : ",";
      if (values.empty()) next.push_back(prefix + sep + key);
      for (const auto& v : values) next.push_back(prefix + sep + key + "=" + v);
    }
    out = std::move(next);
  }
  return out;
}

}  // namespace rrb
