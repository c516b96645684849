#include "bench/suite/suite.hpp"
#include "problems/io/problem_file.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "bench/record/provenance.hpp"
#include "problems/io/generate.hpp"
#include "problems/io/json_input.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxCells = 100000;

std::string read_bytes(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Defaults {
  int repeat = 1;
  double time_limit_s = 0;
  bool series = false;
};

Defaults read_defaults(const JsonField& f, Defaults d) {
  if (auto v = f.find("repeat")) d.repeat = v->integer(1, 1000);
  if (auto v = f.find("time_limit_s")) d.time_limit_s = v->non_negative();
  if (auto v = f.find("series")) d.series = v->boolean();
  return d;
}

// One entry of "problems": a catalogue name, "*", {"file": ...} or {"generate": "chain", "n": N}.
std::vector<Problem> read_problem_entry(const JsonField& e, const fs::path& suite_folder) {
  if (e.json().is_string()) {
    const std::string name = e.string();
    std::vector<Problem> out;
    if (name == "*") {
      for (const auto& n : catalogue_names()) out.push_back(load_catalogue_problem(n));
      return out;
    }
    const auto names = catalogue_names();
    if (std::find(names.begin(), names.end(), name) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      e.fail("a catalogue problem (one of " + list +
             "), \"*\", {\"file\": ...} or {\"generate\": \"chain\", \"n\": N}");
    }
    out.push_back(load_catalogue_problem(name));
    return out;
  }
  if (!e.json().is_object()) e.fail("a problem name or an object {\"file\": ...} or {\"generate\": ...}");
  if (e.has("file")) {
    e.only_keys({"file"});
    fs::path p = e.at("file").string();
    if (p.is_relative()) p = suite_folder / p;
    return {read_problem_file(p.lexically_normal().string())};
  }
  if (e.has("generate")) {
    e.only_keys({"generate", "n"});
    const JsonField g = e.at("generate");
    if (g.string() != "chain") g.fail("\"chain\" (the only generator)");
    const int n = e.at("n").integer(kGeneratedChainMinLinks, kGeneratedChainMaxLinks);
    return {generate_chain(n)};
  }
  e.fail("an object with \"file\" or \"generate\"");
}

}  // namespace

std::string suite_dir() {
  if (const char* d = std::getenv("RRB_SUITE_DIR"); d && *d) return d;
  std::error_code ec;
  if (!fs::is_directory(RRB_DEFAULT_SUITE_DIR, ec) && fs::is_directory(RRB_INSTALLED_SUITE_DIR, ec))
    return RRB_INSTALLED_SUITE_DIR;
  return RRB_DEFAULT_SUITE_DIR;
}

std::vector<std::string> suite_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(suite_dir(), ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

Shard parse_shard(const std::string& text) {
  // Digits only on both sides of the slash (no sign, no space), 1 <= I <= N.
  const auto slash = text.find('/');
  std::size_t i = 0, n = 0;
  auto whole = [](const std::string& part, std::size_t& v) {
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    return ec == std::errc() && end == part.data() + part.size() && !part.empty();
  };
  if (slash == std::string::npos || !whole(text.substr(0, slash), i) || !whole(text.substr(slash + 1), n) || i < 1 ||
      n < 1 || i > n)
    throw InputError("command line", "--shard", "I/N with 1 <= I <= N (e.g. 2/8)", "\"" + text + "\"");
  return {i, n};
}

bool in_shard(const SuiteCell& c, const Shard& s) { return c.index % s.count == s.index - 1; }

Suite load_suite(const std::string& name_or_file) {
  std::string file = name_or_file;
  const bool is_path = name_or_file.find('/') != std::string::npos || fs::path(name_or_file).extension() == ".json";
  if (!is_path) {
    const auto names = suite_names();
    if (std::find(names.begin(), names.end(), name_or_file) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      throw InputError("suites " + suite_dir(), "", "a suite name (one of " + list + ") or a suite file",
                       "\"" + name_or_file + "\"");
    }
    file = (fs::path(suite_dir()) / (name_or_file + ".json")).string();
  }
  return parse_suite(read_json_file(file), file, sha256_hex(read_bytes(file)));
}

Suite parse_suite(const nlohmann::json& doc, const std::string& file, const std::string& sha256) {
  const JsonField root(doc, file);
  if (!doc.is_object()) root.fail("a suite object {\"name\", \"experiments\": [...]}");
  root.only_keys({"name", "description", "defaults", "experiments"});

  Suite suite;
  suite.file = file;
  suite.sha256 = sha256;
  suite.name = root.find("name") ? root.at("name").string() : fs::path(file).stem().string();
  if (auto d = root.find("description")) d->string();
  Defaults defaults;
  if (auto d = root.find("defaults")) {
    d->only_keys({"repeat", "time_limit_s", "series"});
    defaults = read_defaults(*d, defaults);
  }
  const JsonField experiments = root.at("experiments");
  if (!experiments.json().is_array() || experiments.size() == 0) experiments.fail("a non-empty array of experiments");

  const fs::path folder = fs::path(file).parent_path();
  std::set<std::string> keys;
  for (std::size_t ei = 0; ei < experiments.size(); ++ei) {
    const JsonField ex = experiments.at(ei);
    if (!ex.json().is_object()) ex.fail("an experiment object {\"problems\": [...], \"methods\": [...]}");
    ex.only_keys({"problems", "methods", "repeat", "time_limit_s", "series", "note"});
    const Defaults d = read_defaults(ex, defaults);
    if (auto n = ex.find("note")) n->string();

    // Problems, each loaded once per suite (by content).
    std::vector<std::size_t> problem_ids;
    const JsonField ps = ex.at("problems");
    if (!ps.json().is_array() || ps.size() == 0) ps.fail("a non-empty array of problems");
    for (std::size_t i = 0; i < ps.size(); ++i)
      for (Problem& p : read_problem_entry(ps.at(i), folder)) {
        auto same = [&](const Problem& q) { return q.sha256 == p.sha256 && q.name == p.name; };
        auto it = std::find_if(suite.problems.begin(), suite.problems.end(), same);
        if (it == suite.problems.end()) {
          suite.problems.push_back(std::move(p));
          it = suite.problems.end() - 1;
        }
        problem_ids.push_back(static_cast<std::size_t>(it - suite.problems.begin()));
      }

    // Methods: "*" or specs with grids, each point validated now.
    std::vector<std::pair<MethodSpec, nlohmann::json>> specs;
    const JsonField ms = ex.at("methods");
    if (!ms.json().is_array() || ms.size() == 0) ms.fail("a non-empty array of method specs");
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const JsonField m = ms.at(i);
      const std::string text = m.string();
      std::vector<std::string> points;
      if (text == "*") {
        for (const auto& info : method_registry().list()) points.push_back(info.name);
      } else {
        try {
          points = expand_method_grid(text);
        } catch (const OptionError& e) {
          m.fail(e.expected() + " for option " + e.option(), "\"" + e.found() + "\"");
        }
      }
      for (const auto& point : points) {
        MethodSpec spec = parse_method_spec(point, m.file(), m.pointer());
        MadeMethod made = make_method(spec);
        specs.push_back({std::move(spec), std::move(made.options)});
      }
    }

    for (std::size_t pid : problem_ids)
      for (const auto& [spec, options] : specs) {
        SuiteCell c;
        c.index = suite.cells.size();
        c.problem = pid;
        c.spec = spec;
        c.options = options;
        c.repeat = d.repeat;
        c.series = d.series;
        c.time_limit_s = d.time_limit_s;
        const nlohmann::json identity = {{"version", program_version()},
                                         {"problem_sha256", suite.problems[pid].sha256},
                                         {"problem", suite.problems[pid].name},
                                         {"method", spec.method},
                                         {"options", options},
                                         {"repeat", c.repeat},
                                         {"series", c.series}};
        c.key = sha256_hex(identity.dump());
        // The same cell twice (e.g. "tma" and "tma:r=0.23") is run once.
        if (keys.insert(c.key).second) suite.cells.push_back(std::move(c));
        if (suite.cells.size() > kMaxCells) ex.fail("a suite of at most " + std::to_string(kMaxCells) + " cells");
      }
  }
  return suite;
}

}  // namespace rrb
