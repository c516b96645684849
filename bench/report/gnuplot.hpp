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

// A quoted gnuplot string literal.
std::string quote(const std::string& text);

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
