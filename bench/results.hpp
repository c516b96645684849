// Results files: provenance, one JSON object per run, the comparison table, atomic writing.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "bench/rollout.hpp"
#include "problems/problem.hpp"

namespace rrb {

inline constexpr int kSchemaVersion = 1;

// Where and how the numbers were made: program version, git commit, date, compiler, flags, build
// type, CPU model, library versions.
nlohmann::json provenance();

// One run: problem, problem_sha256, solver, options, status, message, summary, counters, events,
// and (when recorded) series.
nlohmann::json run_to_json(const Problem& p, const std::string& solver, const nlohmann::json& options,
                           const RunRecord& r, int repeat);

// {schema_version, provenance, runs}.
nlohmann::json results_document(nlohmann::json runs);

// Writes to PATH.tmp in the same folder, flushes, then renames over PATH: a reader never sees a
// half-written file. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text);

// A file to be written at `path` (given on the command line as `option`) must be in an existing
// folder: an InputError (exit status 2) before any work, not a failure after it.
void check_output_folder(const std::string& option, const std::string& path);

// The Markdown comparison table of a results document's runs.
std::string markdown_table(const nlohmann::json& runs);

}  // namespace rrb
