// The corpus of malformed inputs in tests/bad_inputs/ (expected.json maps each file to the JSON
// pointer its message must name; "" for the document) and malformed method options: each exits
// with status 2 and one line naming the file or option, what was expected and what was found, and
// leaves no results file.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "bench/record/results_io.hpp"
#include "run_rrbench.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

using rrb::testing::Output;
using rrb::testing::rrbench;

const fs::path kCorpus = fs::path(RRB_SOURCE_DIR) / "tests" / "bad_inputs";

TEST(BadInput, EveryProblemFileInTheCorpusIsRefusedWithItsField) {
  std::ifstream in(kCorpus / "expected.json");
  const auto expected = nlohmann::json::parse(in);
  const fs::path out = fs::temp_directory_path() / "rrb_bad_input_results.json";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    const std::string name = entry.path().filename().string();
    if (name == "expected.json") continue;
    ASSERT_TRUE(expected.contains(name)) << name << " has no expected field in expected.json";
    ++files;
    fs::remove(out);
    const Output o = rrbench("run --problem-file " + entry.path().string() + " -s hs-pinv --out " + out.string());
    EXPECT_EQ(o.status, 2) << name << ": " << o.text;
    const std::string pointer = expected[name].get<std::string>();
    const std::string where = entry.path().string() + ": " + (pointer.empty() ? "(document)" : pointer) + ": expected ";
    EXPECT_NE(o.text.find(where), std::string::npos) << name << ": " << o.text;
    EXPECT_NE(o.text.find(", found "), std::string::npos) << name << ": " << o.text;
    EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << name << ": one line\n" << o.text;
    EXPECT_FALSE(fs::exists(out)) << name;
  }
  EXPECT_EQ(files, static_cast<int>(expected.size()));
  RecordProperty("files", files);
}

TEST(BadInput, MalformedMethodOptionsAreRefused) {
  const fs::path out = fs::temp_directory_path() / "rrb_bad_option_results.json";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"tma:k=1", "option k"},
      {"tma:k=0", "option k"},
      {"tma:r=0", "option r"},
      {"tma:r=-0.1", "option r"},
      {"weighted-pinv:w=0", "option w"},
      {"weighted-pinv:w=-2", "option w"},
      {"tma:kk=0.5", "option kk"},
      {"tma:pairs=random", "option pairs"},
      {"tma:max_iterations=0", "option max_iterations"},
      {"hs-pinv:min_rcond=abc", "option min_rcond"},
      {"no-such-method", "no-such-method"},
      {"tma:r", "tma:r"},
  };
  for (const auto& [spec, names] : cases) {
    fs::remove(out);
    const Output o = rrbench("run -s " + spec + " --out " + out.string());
    EXPECT_EQ(o.status, 2) << spec << ": " << o.text;
    EXPECT_NE(o.text.find("command line: -m " + spec + ": expected"), std::string::npos) << o.text;
    EXPECT_NE(o.text.find(names), std::string::npos) << o.text;
    EXPECT_FALSE(fs::exists(out)) << spec;
  }
}

// The corpus of malformed suite files in tests/bad_suites/ (expected.json: the pointer, or the
// file and pointer when the fault is in a problem file the suite names): `rrbench suite` exits 2
// with one line, and neither creates nor changes the results file.
TEST(BadInput, EverySuiteFileInTheCorpusIsRefusedWithItsField) {
  const fs::path corpus = fs::path(RRB_SOURCE_DIR) / "tests" / "bad_suites";
  std::ifstream in(corpus / "expected.json");
  const auto expected = nlohmann::json::parse(in);
  const fs::path out = fs::temp_directory_path() / "rrb_bad_suite_results.json";
  const std::string untouched = "{\"runs\": []}\n";
  int files = 0;
  for (const auto& entry : fs::directory_iterator(corpus)) {
    const std::string name = entry.path().filename().string();
    if (name == "expected.json") continue;
    ASSERT_TRUE(expected.contains(name)) << name << " has no expected field in expected.json";
    ++files;
    const auto& e = expected[name];
    const fs::path file = e.is_object() ? corpus / e["file"].get<std::string>() : entry.path();
    const std::string pointer = e.is_object() ? e["pointer"].get<std::string>() : e.get<std::string>();
    for (bool existing : {false, true}) {
      fs::remove(out);
      if (existing) std::ofstream(out) << untouched;
      const Output o = rrbench("suite " + entry.path().string() + " --out " + out.string());
      EXPECT_EQ(o.status, 2) << name << ": " << o.text;
      const std::string where = file.string() + ": " + (pointer.empty() ? "(document)" : pointer) + ": expected ";
      EXPECT_NE(o.text.find(where), std::string::npos) << name << ": " << o.text;
      EXPECT_NE(o.text.find(", found "), std::string::npos) << name << ": " << o.text;
      EXPECT_EQ(std::count(o.text.begin(), o.text.end(), '\n'), 1) << name << ": one line\n" << o.text;
      if (existing) {
        std::ifstream back(out);
        std::stringstream s;
        s << back.rdbuf();
        EXPECT_EQ(s.str(), untouched) << name;
      } else {
        EXPECT_FALSE(fs::exists(out)) << name;
      }
    }
  }
  EXPECT_EQ(files, static_cast<int>(expected.size()));
  RecordProperty("files", files);
}

TEST(BadInput, MalformedSuiteArgumentsAreRefused) {
  for (const auto& [args, says] : std::vector<std::pair<std::string, std::string>>{
           {"suite no-such-suite", "a suite name (one of"},
           {"suite paper --shard 0/4", "--shard: expected I/N"},
           {"suite paper --shard 5/4", "--shard: expected I/N"},
           {"suite paper --shard x", "--shard: expected I/N"},
           {"merge no-such.json -o x.json", "no-such.json"},
           {"suite paper --out /no/such/folder/r.json", "no folder /no/such/folder"},
           {"suite paper --shard 1/-3", "--shard: expected I/N"},
           {"merge " + std::string(RRB_SOURCE_DIR) + "/results/paper.json -o /no/such/folder/m.json",
            "-o /no/such/folder/m.json: expected a file in an existing folder"},
           {"gen chain --n 5 --out /no/such/folder/c.json", "no folder /no/such/folder"},
           {"paper-note --out /no/such/folder/n.md", "no folder /no/such/folder"},
           // Not regular files: read with a bound, never replaced.
           {"run -m hs-pinv --problem-file /dev/zero",
            "/dev/zero: (document): expected a regular file, found a special"},
           {"run -m hs-pinv --out /dev/null",
            "--out /dev/null: expected a regular file or a new name, found a special"},
           {"run -m hs-pinv --out /tmp", "--out /tmp: expected a regular file or a new name, found a folder"},
           {"suite paper --out /dev/null", "--out /dev/null: expected a regular file or a new name"}}) {
    const Output o = rrbench(args);
    EXPECT_EQ(o.status, 2) << args << ": " << o.text;
    EXPECT_NE(o.text.find(says), std::string::npos) << args << ": " << o.text;
  }
}

// Writes `text` to f and checks that merge, report and a resuming suite refuse it with `says`.
void run_case(const fs::path& f, const std::string& text, const std::string& says) {
  const fs::path dir = f.parent_path();
  {
    std::ofstream(f) << text;
    for (const std::string& args :
         {"merge " + f.string() + " -o " + (dir / "m.json").string(),
          "report " + f.string() + " --out " + (dir / "rep").string(), "suite paper --out " + f.string()}) {
      const Output o = rrbench(args);
      EXPECT_EQ(o.status, 2) << args << ": " << o.text;
      EXPECT_NE(o.text.find(f.string() + ": " + says), std::string::npos) << args << ": " << o.text;
      std::ifstream back(f);
      std::stringstream now;
      now << back.rdbuf();
      EXPECT_EQ(now.str(), text);
    }
    EXPECT_FALSE(fs::exists(dir / "m.json"));
  }
}

// Malformed results files given to merge, report or a resuming suite: exit 2 naming the file and
// the run's field, and the file is left as it was.
TEST(BadInput, MalformedResultsFilesAreRefused) {
  const fs::path dir = fs::temp_directory_path() / "rrb_bad_results";
  fs::remove_all(dir);
  fs::create_directories(dir);
  // A run that measured nothing (a crashed cell) needs no summary; schema 1 calls the method "solver".
  const std::string key(64, 'a');
  const nlohmann::json good = {{"problem", "paper-3r"},
                               {"solver", "hs-pinv"},
                               {"status", "crash"},
                               {"program_version", "0.1.0+x"},
                               {"cell", {{"key", key}, {"index", 0}}}};
  std::vector<std::pair<nlohmann::json, std::string>> cases;
  cases.push_back({nlohmann::json::array({3}), "/runs/0: expected a run object"});
  for (const char* k : {"problem", "solver", "status"}) {
    nlohmann::json r = good;
    r[k] = nullptr;
    std::string says = "/runs/0/";
    says.append(k).append(": expected a string");
    cases.push_back({nlohmann::json::array({r}), says});
  }
  {
    nlohmann::json r = good;
    r["cell"]["key"] = 12;
    cases.push_back({nlohmann::json::array({r}), "/runs/0/cell/key: expected a string"});
    r = good;
    r["cell"]["index"] = -1;
    cases.push_back({nlohmann::json::array({r}), "/runs/0/cell/index: expected an integer"});
    r = good;
    r["provenance"] = "yesterday";
    cases.push_back({nlohmann::json::array({r}), "/runs/0/provenance: expected a provenance object"});
    r = good;
    r["cell"]["key"] = "ab";
    cases.push_back({nlohmann::json::array({r}), "/runs/0/cell/key: expected a SHA-256 key"});
    r = good;
    r["status"] = "bogus";
    cases.push_back({nlohmann::json::array({r}), "/runs/0/status: expected a status (one of ok, "});
    r = good;
    r["status"] = "ok";
    cases.push_back({nlohmann::json::array({r}), "/runs/0: expected an ok run with a summary"});
  }
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& [runs, says] = cases[i];
    const fs::path f = dir / std::string("r").append(std::to_string(i)).append(".json");
    const std::string text = nlohmann::json{{"schema_version", 1}, {"runs", runs}}.dump();
    run_case(f, text, says);
  }
  // The document itself: no, or another, schema version.
  const std::size_t n = cases.size();
  run_case(dir / "v-missing.json", nlohmann::json{{"runs", nlohmann::json::array({good})}}.dump(),
           "/schema_version: expected this required field");
  run_case(dir / "v-99.json", nlohmann::json{{"schema_version", 99}, {"runs", nlohmann::json::array({good})}}.dump(),
           "/schema_version: expected an integer in [" + std::to_string(rrb::kOldestSchemaVersion) + ", " +
               std::to_string(rrb::kSchemaVersion) + "]");
  EXPECT_GT(n, 0u);
  fs::remove_all(dir);
}

}  // namespace
