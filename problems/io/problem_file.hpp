// Reading problems: a problem file (JSON, checked field by field), the catalogue of named problems,
// and the content hash that identifies a problem in the results.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/problem.hpp"

namespace rrb {

// Parses and checks a problem; every error is an InputError naming `file` and the field.
Problem parse_problem(const nlohmann::json& content, const std::string& file);
Problem read_problem_file(const std::string& file);

// The catalogue: problems/catalogue/NAME.json (the folder can be moved with RRB_CATALOGUE_DIR).
std::string catalogue_dir();
std::vector<std::string> catalogue_names();
Problem load_catalogue_problem(const std::string& name);

// Lower-case hex SHA-256 of a byte string.
std::string sha256_hex(const std::string& bytes);

}  // namespace rrb
