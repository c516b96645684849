// results/paper-3r.md: the analogues of the paper's Tables 1-2 and Figs. 11-12, the TMA pair-rule
// measurement, and the Hollerbach-Suh instability study, all computed when called.
#pragma once

#include <string>

namespace rrb {

std::string paper_note();

}  // namespace rrb
