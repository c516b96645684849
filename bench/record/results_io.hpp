// The results file format, in both directions: the one place where a RunRecord becomes JSON and
// JSON becomes a RunRecord (qpbenchmark's Results class owns its table the same way). Everything
// read is validated, naming the file, the run and the field (an InputError, exit status 2).
//
// A results file F.json holds {schema_version, provenance, runs: [...]} (plus suite, jobs,
// merged_from, duplicates_dropped where they apply; README, "Results JSON"). A run's detail, its
// per-node series and its events (TMA logs thousands, with torque vectors), is not in it: each run
// that has them names them by id, and they are the files F.series/ID.json and F.events/ID.json
// beside it (written by store_detail), so that a results file stays small and a report finds the
// detail when it is there. Schema versions 1 (the field "solver" where 2 has "method", series and
// events inline), 2 (events inline), 3 (no joint-range measures) and 4 (no integral of |tau'|^2)
// are still read.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/record/run_record.hpp"
#include "problems/io/json_input.hpp"

namespace rrb {

// 2: "method" for what ran (1: "solver"); series in a folder beside the file (1: inline).
// 3: events in a folder beside the file too (1, 2: inline).
// 4: the summary's joint_limit_nodes and joint_limit_excursion_max (absent before: read as 0), and
//    the status "diverged" (filed as solver_error before).
// 5: the summary's tau_norm_sq_integral (absent before: read as 0) and each run's gap to the
//    problem's optimum, "gap" (absent before: no gap).
// 6: the summary's orientation_error_max and orientation_error_rms (absent before: read as 0, as
//    for a task without an orientation), the series' orientation_error (pose tasks) and q_range
//    (arms), and each run's "task".
inline constexpr int kSchemaVersion = 6;
inline constexpr int kOldestSchemaVersion = 1;

// One run as JSON, with the series and events the record holds (a run passed between processes
// holds them; one about to go into a results file has had them moved beside it by store_detail)
// and the ids of those stored beside a results file.
nlohmann::json run_to_json(const RunRecord& r);
// One run from JSON of the given schema version, validated; every error names field's file and pointer.
RunRecord run_from_json(const JsonField& run, int schema_version = kSchemaVersion);

nlohmann::json series_to_json(const Series& s);
Series series_from_json(const JsonField& s, int dof);
nlohmann::json events_to_json(const EventLog& events);
EventLog events_from_json(const JsonField& events);

// A document of the current schema with this program's provenance.
ResultsDocument new_document(std::vector<RunRecord> runs);
nlohmann::json document_to_json(const ResultsDocument& doc);
ResultsDocument document_from_json(const nlohmann::json& doc, const std::string& file);

// Reads and validates F.json; with_detail also loads each run's series from F.series/ and events
// from F.events/ (a run whose file is missing keeps an empty series or event log, and its id).
ResultsDocument read_results_file(const std::string& file, bool with_detail = false);
// Writes F.json atomically (the runs' detail should be stored first, see store_detail).
void write_results_file(const std::string& file, const ResultsDocument& doc);

// F.series and F.events for F.json: the folders of the series and the events of F's runs.
std::string series_folder(const std::string& results_file);
std::string events_folder(const std::string& results_file);
// Writes r's series to series_folder(results_file)/ID.json and its events to
// events_folder(results_file)/ID.json (atomically), sets r.series_id and r.events_id to ID and
// empties r.series and r.events. ID is the cell key, or the SHA-256 of the run's identity. Nothing
// is written for a run without series or events.
void store_detail(const std::string& results_file, RunRecord& r);
// Copies the stored detail of r from one results file's folders to another's.
void copy_detail(const std::string& from_results_file, const std::string& to_results_file, const RunRecord& r);

// True for 64 lower-case hex digits (a SHA-256 as this program writes it).
bool is_sha256_hex(const std::string& s);

}  // namespace rrb
