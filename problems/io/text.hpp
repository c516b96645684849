// Numbers as text, the same everywhere a message, a table or a note shows one.
#pragma once

#include <string>

namespace rrb {

// %.Ng form: "1.5e-09", "0.447214" (significant = 6).
std::string format_number(double v, int significant = 6);
// The same for a table cell or a plot label (4 significant digits): "-" for a missing value (NaN).
std::string format_cell(double v, int significant = 4);
// %.Nf form: "0.447" (decimals = 3); "-" for a value that is not finite.
std::string format_fixed(double v, int decimals = 3);

}  // namespace rrb
