#include "problems/io/text.hpp"

#include <cmath>
#include <cstdio>

namespace rrb {

std::string format_number(double v, int significant) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string format_cell(double v, int significant) { return std::isnan(v) ? "-" : format_number(v, significant); }

std::string format_fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

}  // namespace rrb
