// What the report's tests share: a bare record to build a synthetic document from, and reading the
// written report, its tables and its plots (every plot linked from index.md exists as an SVG and as
// a PNG that decodes to the SVG's size and is not blank).
#pragma once

#include <gtest/gtest.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "bench/record/run_record.hpp"

namespace rrb::testing {

// A record of one run on a synthetic problem: identity and status, nothing measured.
inline RunRecord synthetic_record(const std::string& problem, int dof, const std::string& label, Status status) {
  RunRecord r;
  r.problem = problem;
  r.problem_sha256 = "sha-" + problem;
  r.dof = dof;
  r.method = label;
  r.label = label;
  r.status = status;
  return r;
}

namespace fs = std::filesystem;

inline std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("rrb_test_report_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// RRB_KEEP_TEST_REPORT=1 keeps the rendered reports for a look.
inline void remove_unless_kept(const fs::path& d) {
  if (std::getenv("RRB_KEEP_TEST_REPORT")) {
    std::printf("report kept in %s\n", d.c_str());
    return;
  }
  fs::remove_all(d);
}

// The cells of the Markdown table whose header line follows `marker`, by the first cell of each row.
inline std::map<std::string, std::vector<std::string>> table_after(const std::string& md, const std::string& marker) {
  std::map<std::string, std::vector<std::string>> rows;
  const auto at = md.find(marker);
  if (at == std::string::npos) return rows;
  std::istringstream in(md.substr(at));
  std::string line;
  bool header = false, separator = false;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      if (header) break;
      continue;
    }
    if (!header) {
      header = true;
      continue;
    }
    if (!separator) {
      separator = true;
      continue;
    }
    std::vector<std::string> cells;
    std::string cell;
    for (std::size_t i = 1; i < line.size(); ++i) {
      if (line[i] == '|' && line[i - 1] != '\\') {
        const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
        cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
        cell.clear();
      } else {
        cell += line[i];
      }
    }
    if (!cells.empty()) rows[cells[0]] = cells;
  }
  return rows;
}

struct Png {
  unsigned width = 0, height = 0;
  std::vector<unsigned char> rgb;
};

inline bool decode_png(const fs::path& file, Png& out) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&image, file.c_str())) return false;
  image.format = PNG_FORMAT_RGB;
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) return false;
  out.width = image.width;
  out.height = image.height;
  return true;
}

// Plots linked from index.md: the stem of every inline PNG, with whether its SVG is linked too.
inline std::map<std::string, bool> linked_plots(const std::string& md) {
  std::map<std::string, bool> plots;
  const std::regex png(R"(!\[[^\]]*\]\(([^)]+)\.png\))"), svg(R"(\[SVG\]\(([^)]+)\.svg\))");
  for (auto it = std::sregex_iterator(md.begin(), md.end(), png); it != std::sregex_iterator(); ++it)
    plots[(*it)[1]] = false;
  for (auto it = std::sregex_iterator(md.begin(), md.end(), svg); it != std::sregex_iterator(); ++it)
    if (plots.count((*it)[1])) plots[(*it)[1]] = true;
  return plots;
}

// Every plot linked exists in both forms; the PNG decodes to the SVG's size and shows a drawing.
inline void check_plots(const fs::path& dir, const std::map<std::string, bool>& plots) {
  for (const auto& [stem, svg_linked] : plots) {
    SCOPED_TRACE(stem);
    EXPECT_TRUE(svg_linked) << "the SVG of " << stem << " is not linked";
    EXPECT_EQ(stem.find('/'), std::string::npos) << "links are relative, in the report folder";
    const std::string svg = read(dir / (stem + ".svg"));
    ASSERT_NE(svg.find("<svg"), std::string::npos);
    std::smatch m;
    ASSERT_TRUE(std::regex_search(svg, m, std::regex(R"(viewBox="0 0 (\d+) (\d+)\")")));
    Png png;
    ASSERT_TRUE(decode_png(dir / (stem + ".png"), png));
    EXPECT_EQ(png.width, static_cast<unsigned>(std::stoi(m[1])));
    EXPECT_EQ(png.height, static_cast<unsigned>(std::stoi(m[2])));
    EXPECT_GE(png.width, 800u);
    EXPECT_GE(png.height, 500u);
    // The plot area (the middle 80 %): several colours, and data drawn. Axes, grid and text are black
    // or grey; every plot draws its first line in colour, so coloured pixels mean data.
    std::set<unsigned> colours;
    std::size_t coloured = 0;
    for (unsigned y = png.height / 10; y < png.height * 9 / 10; ++y)
      for (unsigned x = png.width / 10; x < png.width * 9 / 10; ++x) {
        const unsigned char* p = &png.rgb[3 * (static_cast<std::size_t>(y) * png.width + x)];
        colours.insert(unsigned(p[0]) << 16 | unsigned(p[1]) << 8 | p[2]);
        coloured += std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60 ? 1 : 0;
      }
    EXPECT_GE(colours.size(), 4u);
    EXPECT_GE(coloured, 300u);
  }
  // And every plot in the folder is linked.
  for (const auto& e : fs::directory_iterator(dir)) {
    const auto ext = e.path().extension();
    if (ext != ".png" && ext != ".svg") continue;
    EXPECT_TRUE(plots.count(e.path().stem().string())) << e.path().filename() << " is not linked from index.md";
  }
}

}  // namespace rrb::testing
