// Writing output files: whole or not at all, where the user asked.
#pragma once

#include <string>
#include <vector>

namespace rrb {

// Writes to a temporary file in the same folder, flushes, then renames over PATH: a reader never
// sees a half-written file. Throws std::runtime_error naming the path on failure.
void write_file_atomically(const std::string& path, const std::string& text);

// A file to be written at `path` (given on the command line as `option`) must be in an existing
// folder: an InputError (exit status 2) before any work, not a failure after it.
void check_output_folder(const std::string& option, const std::string& path);

// Holds OUT.lock (flock) while a command writes OUT, so that two writers given the same file (a
// requeued job overlapping its predecessor, two shards with one file, a `run` and a `suite`) cannot
// interleave their results. The lock is taken on the resolved path, so two names of one file (a
// symlink) share it. A second writer gets an InputError naming `option` (exit status 2). Nothing
// is locked for an empty path.
class OutputLock {
 public:
  OutputLock(const std::string& option, const std::string& out);
  ~OutputLock() { release(); }
  // Removes and unlocks the lock now (for a process about to end without unwinding); then a no-op.
  void release();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

// Refuses an output that is one of the inputs (compared as files, through links): exit status 2.
void check_not_an_input(const std::string& option, const std::string& out, const std::vector<std::string>& inputs);

}  // namespace rrb
