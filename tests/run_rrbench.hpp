// Runs the rrbench executable of this build with arguments; its exit status and output (stdout and
// stderr together). For the command-line tests.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace rrb::testing {

struct Output {
  int status = -1;  // exit status, -1 when it did not exit normally
  std::string text;
};

inline Output rrbench(const std::string& args) {
  Output o;
  FILE* f = popen((std::string(RRB_RRBENCH) + " " + args + " 2>&1").c_str(), "r");
  if (!f) return o;
  char buf[4096];
  while (const std::size_t got = fread(buf, 1, sizeof buf, f)) o.text.append(buf, got);
  const int w = pclose(f);
  o.status = WIFEXITED(w) ? WEXITSTATUS(w) : -1;
  return o;
}

}  // namespace rrb::testing
