#include "solvers/options.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace rrb {

OptionError::OptionError(std::string option, std::string expected, std::string found)
    : std::runtime_error("option " + option + ": expected " + expected + ", found " + found),
      option_(std::move(option)),
      expected_(std::move(expected)),
      found_(std::move(found)) {}

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  std::ostringstream s;
  const bool lo_inf = std::isinf(lo), hi_inf = std::isinf(hi);
  if (lo_inf && hi_inf) return "(any finite)";
  if (hi_inf) {
    s << (lo_open ? "> " : ">= ") << lo;
  } else if (lo_inf) {
    s << (hi_open ? "< " : "<= ") << hi;
  } else {
    s << "in " << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  }
  return s.str();
}

namespace detail {

double parse_real_text(const std::string& name, const std::string& text, const std::string& range) {
  double v = 0.0;
  const auto* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
    throw OptionError(name, "a number " + range, text.empty() ? "nothing" : text);
  return v;
}

long long parse_integer_text(const std::string& name, const std::string& text, const std::string& accepted) {
  long long v = 0;
  const auto* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, v);
  if (text.empty() || r.ec != std::errc() || r.ptr != end)
    throw OptionError(name, "an integer in " + accepted, text.empty() ? "nothing" : text);
  return v;
}

}  // namespace detail

std::pair<std::string, OptionText> split_method_spec(const std::string& spec) {
  const auto colon = spec.find(':');
  std::pair<std::string, OptionText> r;
  r.first = spec.substr(0, colon);
  if (colon == std::string::npos) return r;
  std::stringstream items(spec.substr(colon + 1));
  std::string item;
  while (std::getline(items, item, ',')) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw OptionError(item.empty() ? "(empty)" : item, "name=value", item.empty() ? "an empty item" : item);
    const std::string key = item.substr(0, eq);
    if (r.second.count(key)) throw OptionError(key, "each option once", "it twice");
    r.second[key] = item.substr(eq + 1);
  }
  return r;
}

}  // namespace rrb
