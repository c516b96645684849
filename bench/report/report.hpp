// The report of a results document: DIR/index.md with Markdown tables and gnuplot plots (SVG and
// PNG) of per-run histories, method overlays, option sweeps, cross-problem statistics (shifted
// geometric means, Dolan-More performance profiles), scaling with the number of joints, and the
// paper's Tables 1 and 2 beside the paper's printed values.
#pragma once

#include <string>

#include "bench/record/run_record.hpp"

namespace rrb {

// Writes out_dir/index.md, out_dir/*.svg, out_dir/*.png and the gnuplot scripts and data files
// under out_dir/data/, from the document's records (bench/record/run_record.hpp; the report reads
// no results JSON). Runs that measured nothing (crashed or killed suite cells) and runs without
// series are reported as they are. Every string of the document reaches gnuplot as data
// (gnuplot::quote), and every file name is made by the program. `results_name` names the input in
// the report's heading. Throws std::runtime_error when gnuplot is missing or fails, or a file
// cannot be written.
void write_report(const ResultsDocument& results, const std::string& results_name, const std::string& out_dir);

}  // namespace rrb
