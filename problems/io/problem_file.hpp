// Reading problems: a problem file (JSON, checked field by field), the catalogue of named problems,
// and the content hash that identifies a problem in the results.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/problem.hpp"

namespace rrb {

// Bounds on a problem's size, so that a run's memory and the load's time stay reasonable (README,
// "Problem files"): a run keeps two timings per step, and with --series 5 n + 6 numbers per node for
// n joints; the reach check's work grows with the segments and the cube of their degree.
inline constexpr int kMaxLinks = 64;                 // links of a planar chain
inline constexpr double kMaxNodes = 1e6;             // nodes of a rollout: duration / dt
inline constexpr std::size_t kMaxSegments = 1000;    // pieces of a piecewise-polynomial path (each a node)
inline constexpr std::size_t kMaxCoefficients = 16;  // per coordinate of a piece (degree 15)

// Parses and checks a problem; every error is an InputError naming `file` and the field (a size
// beyond the bounds above among them).
Problem parse_problem(const nlohmann::json& content, const std::string& file);
Problem read_problem_file(const std::string& file);

// The catalogue: problems/catalogue/NAME.json (the folder can be moved with RRB_CATALOGUE_DIR).
std::string catalogue_dir();
std::vector<std::string> catalogue_names();
Problem load_catalogue_problem(const std::string& name);

// Lower-case hex SHA-256 of a byte string.
std::string sha256_hex(const std::string& bytes);

}  // namespace rrb
