#include "bench/report/gnuplot.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "problems/io/text.hpp"

namespace rrb::gnuplot {
namespace fs = std::filesystem;
namespace {

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
  out.flush();
  if (!out) throw std::runtime_error(file.string() + ": cannot write");
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The same drawing for both terminals: the loop sets the terminal, the body is written once.
// `reset` leaves the terminal and output alone, and also works between panels of a multiplot.
std::string script(const Figure& f) {
  if (!safe_name(f.name)) throw std::logic_error("gnuplot figure: not a program-made name: " + quote(f.name));
  std::ostringstream o;
  o << "# " << f.name << ": written by `rrbench report`; `gnuplot " << f.name << ".gp` in this folder draws ../"
    << f.name << ".svg and ../" << f.name << ".png again.\n"
    << "do for [term in \"svg png\"] {\n"
    << "  reset\n"
    << "  set encoding utf8\n"
    << "  if (term eq \"svg\") {\n"
    << "    set terminal svg size " << f.width << "," << f.height
    << " noenhanced font \"sans,11\" background \"#ffffff\"\n"
    << "  } else {\n"
    << "    set terminal png size " << f.width << "," << f.height
    << " noenhanced font \"sans,10\" background \"#ffffff\"\n"
    << "  }\n"
    << "  set output " << quote("../" + f.name + ".") << " . term\n";
  const bool grid = f.panels.size() > 1;
  if (grid) o << "  set multiplot layout " << f.rows << "," << f.cols << " title " << quote(f.title) << "\n";
  for (const Panel& p : f.panels) {
    if (p.lines.empty()) throw std::logic_error("gnuplot figure " + f.name + ": a panel without lines");
    o << "  reset\n  set grid\n  set key noenhanced\n"
      << "  set title " << quote(p.title) << "\n"
      << "  set xlabel " << quote(p.xlabel) << "\n"
      << "  set ylabel " << quote(p.ylabel) << "\n";
    if (p.logx) o << "  set logscale x " << p.logx << "\n";
    if (p.logy) o << "  set logscale y " << p.logy << "\n";
    for (const auto& s : p.settings) o << "  " << s << "\n";
    o << "  plot ";
    for (std::size_t i = 0; i < p.lines.size(); ++i) {
      const Line& l = p.lines[i];
      if (l.function.empty() && !safe_name(l.file))
        throw std::logic_error("gnuplot figure " + f.name + ": not a program-made data file name: " + quote(l.file));
      o << (i ? ", \\\n       " : "") << (l.function.empty() ? quote(l.file) + " using " + l.using_ : l.function)
        << " with " << l.with << " " << (l.title.empty() ? std::string("notitle") : "title " + quote(l.title));
    }
    o << "\n";
  }
  if (grid) o << "  unset multiplot\n";
  o << "  unset output\n}\n";
  return o.str();
}

// Runs `gnuplot SCRIPT` in `dir`, its messages to `log`. Returns the exit status; throws when
// gnuplot cannot be started at all (the exec error comes back through a close-on-exec pipe).
int run_gnuplot(const fs::path& dir, const std::string& script_name, const fs::path& log) {
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
  const pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid == 0) {
    close(fds[0]);
    int err = 0;
    const int logfd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (logfd < 0 || chdir(dir.c_str()) != 0) err = errno;
    if (!err) {
      dup2(logfd, STDOUT_FILENO);
      dup2(logfd, STDERR_FILENO);
      const int devnull = open("/dev/null", O_RDONLY);
      if (devnull >= 0) dup2(devnull, STDIN_FILENO);
      execlp("gnuplot", "gnuplot", script_name.c_str(), static_cast<char*>(nullptr));
      err = errno;
    }
    [[maybe_unused]] const ssize_t w = write(fds[1], &err, sizeof err);
    _exit(127);
  }
  close(fds[1]);
  int err = 0;
  ssize_t got;
  do got = read(fds[0], &err, sizeof err);
  while (got < 0 && errno == EINTR);
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (got == static_cast<ssize_t>(sizeof err)) {
    if (err == ENOENT)
      throw std::runtime_error(
          "rrbench report needs gnuplot, which is not on PATH: install gnuplot-nox (scripts/install-deps.sh)");
    throw std::runtime_error("cannot run gnuplot in " + dir.string() + ": " + std::strerror(err));
  }
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

std::string quote(const std::string& text) {
  std::string q = "'";
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f)
      q += ' ';
    else if (c == '\'')
      q += "' . \"'\" . '";  // ('' escapes a quote, but not at a string's start: 5.4 reads ''' as '' then ')
    else
      q += c;
  }
  return q + "'";
}

bool safe_name(const std::string& name) {
  if (name.empty() || name.front() == '.' || name.front() == '-') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
}

void write_data(const fs::path& file, const std::vector<std::string>& header,
                const std::vector<std::vector<double>>& columns) {
  std::ostringstream o;
  o << "#";
  for (const auto& h : header)  // one comment line, whatever the names hold
    for (char c : " " + h) o << (static_cast<unsigned char>(c) < 0x20 ? ' ' : c);
  o << "\n";
  const std::size_t rows = columns.empty() ? 0 : columns.front().size();
  for (const auto& c : columns)
    if (c.size() != rows) throw std::logic_error(file.string() + ": columns of different lengths");
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double v = columns[c][r];
      o << (c ? " " : "") << (std::isfinite(v) ? format_number(v, 9) : "NaN");
    }
    o << "\n";
  }
  write_text(file, o.str());
}

void render(const Figure& figure, const fs::path& data_dir) {
  const std::string script_name = figure.name + ".gp";
  write_text(data_dir / script_name, script(figure));
  const fs::path out_dir = data_dir.parent_path();
  for (const char* ext : {".svg", ".png"}) {
    std::error_code ec;
    fs::remove(out_dir / (figure.name + ext), ec);
  }
  const fs::path log = data_dir / (figure.name + ".log");
  const int rc = run_gnuplot(data_dir, script_name, log);
  const std::string messages = read_text(log);
  if (rc != 0)
    throw std::runtime_error("gnuplot failed on " + (data_dir / script_name).string() + " (exit status " +
                             std::to_string(rc) + "): " + messages.substr(0, 2000));
  for (const char* ext : {".svg", ".png"}) {
    const fs::path out = out_dir / (figure.name + ext);
    std::error_code ec;
    if (!fs::exists(out) || fs::file_size(out, ec) == 0)
      throw std::runtime_error("gnuplot left " + out.string() + " missing or empty (script " +
                               (data_dir / script_name).string() + "): " + messages.substr(0, 2000));
  }
  if (messages.empty()) {
    std::error_code ec;
    fs::remove(log, ec);
  }
}

}  // namespace rrb::gnuplot
