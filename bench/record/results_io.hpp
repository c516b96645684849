// The results file format, in both directions: the one place where a RunRecord becomes JSON and
// JSON becomes a RunRecord (qpbenchmark's Results class owns its table the same way). Everything
// read is validated, naming the file, the run and the field (an InputError, exit status 2).
//
// A results file F.json holds {schema_version, provenance, runs: [...]} (plus suite, jobs,
// merged_from, duplicates_dropped where they apply; README, "Results JSON"). Per-node series are
// not in it: each run that recorded them names a series id, and the series is the file
// F.series/ID.json beside it (written by store_series), so that a results file stays small and a
// report finds the series when they are there. Schema version 1 (the field "solver" where 2 has
// "method", series inline) is still read.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/record/run_record.hpp"
#include "problems/io/json_input.hpp"

namespace rrb {

// 2: "method" for what ran (1: "solver"); series in a folder beside the file (1: inline).
inline constexpr int kSchemaVersion = 2;
inline constexpr int kOldestSchemaVersion = 1;

// One run as JSON. inline_series puts the series into the run (for passing a run between processes;
// results files keep series beside them).
nlohmann::json run_to_json(const RunRecord& r, bool inline_series = false);
// One run from JSON of the given schema version, validated; every error names field's file and pointer.
RunRecord run_from_json(const JsonField& run, int schema_version = kSchemaVersion);

nlohmann::json series_to_json(const Series& s);
Series series_from_json(const JsonField& s, int dof);

// A document of the current schema with this program's provenance.
ResultsDocument new_document(std::vector<RunRecord> runs);
nlohmann::json document_to_json(const ResultsDocument& doc);
ResultsDocument document_from_json(const nlohmann::json& doc, const std::string& file);

// Reads and validates F.json; with_series also loads each run's series from F.series/ (a run whose
// series file is missing keeps an empty series).
ResultsDocument read_results_file(const std::string& file, bool with_series = false);
// Writes F.json atomically (the runs' series must already be stored, see store_series).
void write_results_file(const std::string& file, const ResultsDocument& doc);

// F.series for F.json: the folder of the series of F's runs.
std::string series_folder(const std::string& results_file);
// Writes r's series to series_folder(results_file)/ID.json (atomically), sets r.series_id to ID and
// empties r.series. ID is the cell key, or the SHA-256 of the run's identity. Nothing to do for a
// run without series.
void store_series(const std::string& results_file, RunRecord& r);
// Copies the stored series of r from one results file's folder to another's (merge).
void copy_series(const std::string& from_results_file, const std::string& to_results_file, const RunRecord& r);

// True for 64 lower-case hex digits (a SHA-256 as this program writes it).
bool is_sha256_hex(const std::string& s);

}  // namespace rrb
