#include "bench/run/child_run.hpp"

#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "bench/record/results_io.hpp"
#include "problems/io/json_input.hpp"
#include "problems/io/text.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string signal_text(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return std::to_string(sig) + (abbrev ? std::string(" (SIG") + abbrev + ")" : "");
}

// The child's side: never returns.
[[noreturn]] void child_main(const std::function<RunRecord()>& work, const std::string& result_file, pid_t parent) {
  std::signal(SIGINT, SIG_IGN);
  std::signal(SIGTERM, SIG_IGN);
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != parent) std::_Exit(5);  // the parent died before we asked to be told: stop now
  int rc = 0;
  std::string text;
  try {
    text = run_to_json(work()).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  } catch (const std::exception& e) {
    text = std::string("exception: ") + e.what();
    rc = 4;
  } catch (...) {
    text = "exception: an exception of unknown type";
    rc = 4;
  }
  std::ofstream out(result_file, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out && rc == 0) rc = 3;
  std::_Exit(rc);
}

}  // namespace

PrivateFolder::PrivateFolder() {
  std::string t = (fs::temp_directory_path() / "rrbench-cells-XXXXXX").string();
  if (!mkdtemp(t.data()))
    throw std::runtime_error("cannot create a temporary folder: " + std::string(std::strerror(errno)));
  path = t;
}

PrivateFolder::~PrivateFolder() {
  std::error_code ec;
  fs::remove_all(path, ec);
}

pid_t start_child_run(const std::function<RunRecord()>& work, const std::string& result_file) {
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) child_main(work, result_file, parent);
  return pid;
}

ChildResult collect_child_run(const std::string& result_file, int wait_status) {
  std::string text;
  {
    std::ifstream in(result_file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    text = s.str();
  }
  std::error_code ec;
  fs::remove(result_file, ec);
  ChildResult r;
  if (WIFSIGNALED(wait_status)) {
    r.message = "the run's process was killed by signal " + signal_text(WTERMSIG(wait_status));
    return r;
  }
  const int code = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : -1;
  if (code == 4 && text.rfind("exception: ", 0) == 0) {
    r.status = Status::solver_error;
    r.message = text;
    return r;
  }
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (code == 0 && j.is_object()) {
    try {
      r.run = run_from_json(JsonField(j, "the run's result"));
      return r;
    } catch (const InputError& e) {
      r.message = std::string("the run's result is malformed: ") + e.what();
      return r;
    }
  }
  r.message = "the run's process exited with status " + std::to_string(code) + " and left no result";
  return r;
}

double kill_after_s(double time_limit_s, double grace_fraction) {
  return time_limit_s + std::max(1.0, grace_fraction * time_limit_s);
}

std::optional<RunRecord> run_in_child(const std::function<RunRecord()>& work,
                                      const std::function<RunRecord(Status, const std::string&)>& failed,
                                      double time_limit_s, double grace_fraction, const std::atomic<bool>* stop) {
  const PrivateFolder folder;
  const std::string file = (folder.path / "run.json").string();
  const Clock::time_point start = Clock::now();
  const pid_t pid = start_child_run(work, file);
  const double deadline = kill_after_s(time_limit_s, grace_fraction);
  for (;;) {
    int st = 0;
    const pid_t w = waitpid(pid, &st, WNOHANG);
    if (w == pid) {
      ChildResult r = collect_child_run(file, st);
      if (r.run) return std::move(*r.run);
      return failed(r.status, r.message);
    }
    if (w < 0) return failed(Status::crash, std::string("lost the run's process: waitpid: ") + std::strerror(errno));
    const bool interrupted = stop && stop->load();
    if (interrupted || (time_limit_s > 0 && seconds_since(start) > deadline)) {
      kill(pid, SIGKILL);
      waitpid(pid, &st, 0);
      if (interrupted) return std::nullopt;
      // It may have finished just before the kill: then its result stands.
      if (WIFEXITED(st)) {
        ChildResult r = collect_child_run(file, st);
        if (r.run) return std::move(*r.run);
        return failed(r.status, r.message);
      }
      return failed(Status::time_limit, "killed after " + format_number(seconds_since(start)) +
                                            " s: the run's limit is " + format_number(time_limit_s) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace rrb
