#include "bench/record/atomic_file.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "problems/io/json_input.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;

std::string errno_text() { return std::strerror(errno); }

// write(2) until done, across short writes and EINTR.
bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    done += static_cast<std::size_t>(w);
  }
  return true;
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& text) {
  const fs::path target(path);
  const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(folder))
    throw std::runtime_error(path + ": cannot write: the folder " + folder.string() + " does not exist");
  // An existing target that is not a regular file (a device, a FIFO, a folder) is never replaced.
  struct stat st {};
  if (lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode))
    throw std::runtime_error(path + ": not a regular file: refusing to replace it");
  // mkstemp creates a fresh file of a unique name exclusively (O_CREAT | O_EXCL), so a link planted
  // at a predictable temporary name cannot redirect the write.
  std::string name = ".";  // (built in steps: GCC 12 warns falsely on "." + string under -O2)
  name += target.filename().string();
  name += ".XXXXXX";
  std::string tmp = (folder / name).string();
  const int fd = mkstemp(tmp.data());
  if (fd < 0) throw std::runtime_error(path + ": cannot create a temporary file beside it: " + errno_text());
  fchmod(fd, 0644);
  const bool written = write_all(fd, text) && fsync(fd) == 0;
  const int saved = errno;
  if (close(fd) != 0 || !written) {
    ::unlink(tmp.c_str());
    errno = saved;
    throw std::runtime_error(path + ": write failed: " + errno_text());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = errno_text();
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place: " + why);
  }
}

void check_output_folder(const std::string& option, const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  if (!dir.empty() && !fs::is_directory(dir))
    throw InputError("command line", option + " " + path, "a file in an existing folder", "no folder " + dir.string());
  std::error_code ec;
  const auto st = fs::symlink_status(path, ec);
  if (!ec && fs::exists(st) && !fs::is_regular_file(st) && !fs::is_symlink(st))
    throw InputError("command line", option + " " + path, "a regular file or a new name",
                     fs::is_directory(st) ? "a folder" : "a special file (device, FIFO or socket)");
}

OutputLock::OutputLock(const std::string& option, const std::string& out) {
  if (out.empty()) return;
  std::error_code ec;
  const fs::path resolved = fs::weakly_canonical(out, ec);
  path_ = (ec ? fs::path(out) : resolved).string() + ".lock";
  fd_ = ::open(path_.c_str(), O_CREAT | O_RDWR | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) throw std::runtime_error(path_ + ": cannot open: " + errno_text());
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError("command line", option + " " + out, "a file no other rrbench is writing",
                     "one locked by another process (" + path_ + ")");
  }
}

void OutputLock::release() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());
  ::close(fd_);
  fd_ = -1;
}

void check_not_an_input(const std::string& option, const std::string& out, const std::vector<std::string>& inputs) {
  std::error_code ec;
  if (out.empty() || !fs::exists(out, ec)) return;
  for (const std::string& in : inputs)
    if (fs::equivalent(out, in, ec))
      throw InputError("command line", option + " " + out, "an output that is not one of the inputs",
                       "the input " + in);
}

}  // namespace rrb
