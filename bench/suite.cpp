#include "bench/suite.hpp"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "problems/generate.hpp"
#include "problems/json_input.hpp"
#include "rrb_git.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

namespace fs = std::filesystem;

constexpr std::size_t kMaxGridPoints = 10000;
constexpr std::size_t kMaxCells = 100000;

// Splits at commas outside brackets: "r=[0.1,0.2],k=0.9" -> {"r=[0.1,0.2]", "k=0.9"}.
std::vector<std::string> split_outside_brackets(const std::string& text) {
  std::vector<std::string> parts;
  std::string cur;
  int depth = 0;
  for (char c : text) {
    if (c == '[') ++depth;
    if (c == ']') --depth;
    if (c == ',' && depth == 0) {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  parts.push_back(cur);
  return parts;
}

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
      e.fail("a catalogue problem (one of " + list + "), \"*\", {\"file\": ...} or {\"generate\": \"chain\", \"n\": N}");
    }
    out.push_back(load_catalogue_problem(name));
    return out;
  }
  if (!e.json().is_object()) e.fail("a problem name or an object {\"file\": ...} or {\"generate\": ...}");
  if (e.has("file")) {
    e.only_keys({"file"});
    fs::path p = e.at("file").string();
    if (p.is_relative()) p = suite_folder / p;
    return {load_problem_file(p.lexically_normal().string())};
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

std::string program_version() { return std::string(RRB_VERSION) + "+" + RRB_GIT_COMMIT; }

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

std::vector<std::string> expand_method_grid(const std::string& text) {
  const auto colon = text.find(':');
  if (colon == std::string::npos || text.find('[') == std::string::npos) return {text};
  const std::string name = text.substr(0, colon);
  // Each option's list of values (a single value is a list of one).
  std::vector<std::pair<std::string, std::vector<std::string>>> axes;
  for (const std::string& part : split_outside_brackets(text.substr(colon + 1))) {
    const auto eq = part.find('=');
    if (eq == std::string::npos) {
      axes.push_back({part, {}});  // left for the spec parser to reject with its own message
      continue;
    }
    const std::string key = part.substr(0, eq), value = part.substr(eq + 1);
    if (!value.empty() && value.front() == '[') {
      if (value.back() != ']' || value.size() < 3)
        throw OptionError(key, "a grid [v1,v2,...] with at least one value", value);
      const std::string inner = value.substr(1, value.size() - 2);
      if (inner.back() == ',' || inner.find('[') != std::string::npos)
        throw OptionError(key, "a grid [v1,v2,...] without empty or nested values", value);
      std::vector<std::string> values;
      std::stringstream in(inner);
      for (std::string v; std::getline(in, v, ',');) {
        if (v.empty()) throw OptionError(key, "a grid [v1,v2,...] without empty values", value);
        values.push_back(v);
      }
      axes.push_back({key, values});
    } else {
      if (value.find(']') != std::string::npos) throw OptionError(key, "a value or a grid [v1,v2,...]", value);
      axes.push_back({key, {value}});
    }
  }
  std::vector<std::string> out{name + ":"};
  for (const auto& [key, values] : axes) {
    // Checked before the product is built: a long grid of long grids must not exhaust memory.
    if (out.size() * std::max<std::size_t>(1, values.size()) > kMaxGridPoints)
      throw OptionError(key, "a grid of at most " + std::to_string(kMaxGridPoints) + " points per method entry",
                        "more");
    std::vector<std::string> next;
    for (const auto& prefix : out) {
      const std::string sep = prefix.back() == ':' ? "" : ",";
      if (values.empty()) next.push_back(prefix + sep + key);
      for (const auto& v : values) next.push_back(prefix + sep + key + "=" + v);
    }
    out = std::move(next);
  }
  return out;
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
  const bool is_path = name_or_file.find('/') != std::string::npos ||
                       fs::path(name_or_file).extension() == ".json";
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
  if (!experiments.json().is_array() || experiments.size() == 0)
    experiments.fail("a non-empty array of experiments");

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
        try {
          auto [name, options] = split_method_spec(point);
          MadeMethod made = method_registry().make(name, options);
          specs.push_back({MethodSpec{point, name, options}, std::move(made.options)});
        } catch (const OptionError& e) {
          m.fail(e.expected() + " for option " + e.option() + " of " + point, "\"" + e.found() + "\"");
        } catch (const std::out_of_range&) {
          m.fail("a registered method (rrbench list)", "\"" + point + "\"");
        }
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
