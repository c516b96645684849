// The Markdown comparison table of runs, as `rrbench run` and `rrbench suite` print it.
#pragma once

#include <string>
#include <vector>

#include "bench/record/run_record.hpp"

namespace rrb {

std::string markdown_table(const std::vector<RunRecord>& runs);

}  // namespace rrb
