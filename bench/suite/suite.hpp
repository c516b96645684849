// Benchmark suites: a JSON file of experiments (problems x methods, option grids, repetitions, a
// time limit per cell, series on or off), expanded into cells. Each cell has a key, a hash of the
// problem content, the method, every option value and the program version, by which results are
// resumed and shards merged. Running the cells is bench/suite_run.hpp.
//
// Suite file (bench/suites/NAME.json):
//   {"name": "paper", "description": "...",
//    "defaults": {"repeat": 1, "time_limit_s": 120, "series": true},     (optional)
//    "experiments": [
//      {"problems": ["paper-3r", {"file": "my.json"}, {"generate": "chain", "n": 8}] | ["*"],
//       "methods": ["tma:r=[0.15,0.2,0.3]", "weighted-pinv:w=[1,2],path_rows=..."] | ["*"],
//       "repeat": 3, "time_limit_s": 60, "series": false}                 (each optional)
//    ]}
// "*" is every catalogue problem or every registered method. A value in brackets is a grid: the
// cells take the product of all grids of a method entry. A file is relative to the suite file.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench/run/method_spec.hpp"
#include "problems/problem.hpp"

namespace rrb {

struct SuiteCell {
  std::size_t index = 0;    // position in the expanded suite (0-based), stable for sharding
  std::size_t problem = 0;  // into Suite::problems
  MethodSpec spec;          // label "tma:r=0.15", method, options as written
  nlohmann::json options;   // every option value, defaults included (as the method reports them)
  int repeat = 1;
  bool series = false;
  double time_limit_s = 0;  // wall clock of the whole cell (all repetitions); 0: none
  std::string key;          // hex SHA-256 of {program version, problem sha256, method, options, repeat, series}
};

struct Suite {
  std::string name, file, sha256;  // sha256 of the suite file's bytes
  std::vector<Problem> problems;
  std::vector<SuiteCell> cells;
};

// Loads NAME (bench/suites/NAME.json: the source tree, then the installed share folder, or
// RRB_SUITE_DIR) or a path to a suite file. Every problem is loaded and every method spec is
// validated here, so bad input fails before anything runs (InputError naming file and pointer).
Suite load_suite(const std::string& name_or_file);
// The same from a parsed document; `file` names it in errors and resolves relative problem files.
Suite parse_suite(const nlohmann::json& doc, const std::string& file, const std::string& sha256);
std::string suite_dir();
std::vector<std::string> suite_names();

// "I/N" (1 <= I <= N): the cells whose index % N == I - 1. Throws InputError on bad text.
struct Shard {
  std::size_t index = 1, count = 1;
};
Shard parse_shard(const std::string& text);
bool in_shard(const SuiteCell& c, const Shard& s);

}  // namespace rrb
