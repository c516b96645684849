// The corpus of malformed inputs in tests/bad_inputs/ (expected.json maps each file to the JSON
// pointer its message must name; "" for the document) and malformed method options: each exits
// with status 2 and one line naming the file or option, what was expected and what was found, and
// leaves no results file.
#include <gtest/gtest.h>

#include "run_rrbench.hpp"
#include <sys/wait.h>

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
      {"tma:k=1", "option k"},          {"tma:k=0", "option k"},          {"tma:r=0", "option r"},
      {"tma:r=-0.1", "option r"},       {"weighted-pinv:w=0", "option w"}, {"weighted-pinv:w=-2", "option w"},
      {"tma:kk=0.5", "option kk"},      {"tma:pairs=random", "option pairs"},
      {"tma:max_iterations=0", "option max_iterations"}, {"hs-pinv:min_rcond=abc", "option min_rcond"},
      {"no-such-method", "no-such-method"}, {"tma:r", "tma:r"},
  };
  for (const auto& [spec, names] : cases) {
    fs::remove(out);
    const Output o = rrbench("run -s " + spec + " --out " + out.string());
    EXPECT_EQ(o.status, 2) << spec << ": " << o.text;
    EXPECT_NE(o.text.find("command line: -s " + spec + ": expected"), std::string::npos) << o.text;
    EXPECT_NE(o.text.find(names), std::string::npos) << o.text;
    EXPECT_FALSE(fs::exists(out)) << spec;
  }
}

}  // namespace
