// The report of a results document: DIR/index.md with Markdown tables and gnuplot plots (SVG and
// PNG) of per-run histories, method overlays, option sweeps, cross-problem statistics (shifted
// geometric means, Dolan-More performance profiles), scaling with the number of joints, and the
// paper's Tables 1 and 2 beside the paper's printed values.
#pragma once

#include <nlohmann/json.hpp>

#include "bench/record/run_record.hpp"
#include <string>

namespace rrb {

// Writes out_dir/index.md, out_dir/*.svg, out_dir/*.png and the gnuplot scripts and data files
// under out_dir/data/. `results` is a document {schema_version, provenance, runs: [...]} as
// bench/results.cpp or a suite writes it; missing or partial fields of failed runs are tolerated.
// `results_name` names the input in the report's heading. Throws std::runtime_error when gnuplot
// is missing or fails, or a file cannot be written.
void write_report(const ResultsDocument& results, const std::string& results_name, const std::string& out_dir);

}  // namespace rrb
