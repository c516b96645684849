// A small gnuplot writer for reports: a figure (one panel or a grid of panels) of lines read from
// whitespace-separated data files, written as a script and drawn by gnuplot, run as a child process,
// as SVG and PNG (libgd's `png` terminal, which Debian's gnuplot-nox has; no cairo needed).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace rrb::gnuplot {

struct Line {
  std::string file;            // data file, relative to the data folder (the script's folder)
  std::string using_;          // gnuplot `using` columns, e.g. "1:3"
  std::string function;        // instead of a file: a function of x, e.g. "1" for a limit line
  std::string title;           // legend entry; empty: none
  std::string with = "lines";  // gnuplot `with` clause, e.g. "linespoints pt 7 lc rgb '#1f77b4'"
};

struct Panel {
  std::string title, xlabel, ylabel;  // labels with units; shown literally (no enhanced text)
  int logx = 0, logy = 0;             // logarithmic axis with this base (0: linear)
  std::vector<std::string> settings;  // further gnuplot commands, e.g. "set yrange [0:*]"
  std::vector<Line> lines;
};

struct Figure {
  std::string name;               // file stem: NAME.svg and NAME.png in the output folder, data/NAME.gp
  std::string title;              // above a grid of panels (unused for a single panel, whose title shows)
  int width = 960, height = 560;  // pixels, the same for both terminals
  int rows = 1, cols = 1;
  std::vector<Panel> panels;
};

// `text` as a gnuplot string literal that gnuplot takes as data, never as code: every string that
// reaches a script (titles, labels, keys, file names) goes through here. Single-quoted literals:
// gnuplot does no backquote (`...`) command substitution and no @macro expansion inside single
// quotes, and treats backslashes literally there. A quote in the text is the double-quoted "'"
// joined on ('a' . "'" . 'b'): the doubled '' escape fails at a string's start (gnuplot 5.4 reads
// ''' as an empty string and a quote). A newline would end the command (and let the rest run as a
// new one), so control characters become spaces. The result is a string expression, accepted
// wherever a script takes a title or label. Verified with gnuplot 5.4: tests/test_report.cpp runs
// gnuplot on quoted strings and on a report of hostile names.
std::string quote(const std::string& text);

// True for a figure or data file name the program made: [A-Za-z0-9._-] only, not starting with '.'
// or '-'. render() refuses any other name, so no input string becomes a file name or script text.
bool safe_name(const std::string& name);

// Writes columns (equal lengths) as a data file with a commented header line; non-finite values
// are written as NaN, which gnuplot leaves out (a gap in a line).
void write_data(const std::filesystem::path& file, const std::vector<std::string>& header,
                const std::vector<std::vector<double>>& columns);

// Writes data_dir/NAME.gp and runs gnuplot on it with data_dir as its working folder, drawing
// data_dir/../NAME.svg and data_dir/../NAME.png. gnuplot's messages go to data_dir/NAME.log (removed
// when empty). Throws std::runtime_error when gnuplot is not on PATH, exits with an error, or leaves
// either file missing or empty.
void render(const Figure& figure, const std::filesystem::path& data_dir);

}  // namespace rrb::gnuplot
