// Writing output files: whole or not at all, where the user asked.
#pragma once

#include <string>

namespace rrb {

// Writes to a temporary file in the same folder, flushes, then renames over PATH: a reader never
// sees a half-written file. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text);

// A file to be written at `path` (given on the command line as `option`) must be in an existing
// folder: an InputError (exit status 2) before any work, not a failure after it.
void check_output_folder(const std::string& option, const std::string& path);

}  // namespace rrb
