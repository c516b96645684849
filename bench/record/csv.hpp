// Runs as one flat CSV row each (`rrbench export --csv`), for pandas or a spreadsheet: identity,
// every option (a column "option.NAME" for each option any run has), status, every summary field,
// provenance.
#pragma once

#include <string>
#include <vector>

#include "bench/record/run_record.hpp"

namespace rrb {

// `document_provenance` stands in for runs that carry none of their own.
std::string runs_csv(const std::vector<RunRecord>& runs, const nlohmann::json& document_provenance);

// RFC 4180 quoting: a field with a comma, quote, CR or LF is quoted, its quotes doubled.
std::string csv_field(const std::string& text);

}  // namespace rrb
