// Where and how the numbers were made: program version, git commit, date, compiler, flags, build
// type, CPU model, host, library versions.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace rrb {

nlohmann::json provenance();

// The program version recorded with every run and hashed into every suite cell's key:
// "VERSION+COMMIT".
std::string program_version();

}  // namespace rrb
