#include "bench/record/provenance.hpp"

#include <unistd.h>

#include <Eigen/Core>
#include <chrono>
#include <ctime>
#include <fstream>

#include "rrb_git.hpp"

namespace rrb {
namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto c = line.find(':');
      if (c != std::string::npos) return line.substr(line.find_first_not_of(' ', c + 1));
    }
  return "unknown";
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

std::string program_version() { return std::string(RRB_VERSION) + "+" + RRB_GIT_COMMIT; }

nlohmann::json provenance() {
  return {{"program", "rrbench"},
          {"version", RRB_VERSION},
          {"git_commit", RRB_GIT_COMMIT},
          {"date", utc_now()},
          {"compiler", RRB_COMPILER},
          {"cxx_flags", RRB_CXX_FLAGS},
          {"build_type", RRB_BUILD_TYPE},
          {"cpu_model", cpu_model()},
          {"host", host_name()},
          {"libraries",
           {{"eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                          std::to_string(EIGEN_MINOR_VERSION)},
            {"ipopt", RRB_IPOPT_VERSION},
            {"nlopt", RRB_NLOPT_VERSION}}}};
}

}  // namespace rrb
