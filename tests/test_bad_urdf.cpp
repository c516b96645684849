// The corpus of malformed URDF files in tests/bad_urdf/ (one defect each; expected.json maps each
// file to the joint or link its message must name, "(document)" for the document, and the base
// link when it is not "base"): read_urdf_chain throws rrb::InputError with one line
// "FILE: POINTER: expected X, found Y" and prints nothing (urdfdom's console output is captured).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "problems/io/json_input.hpp"
#include "problems/model/urdf.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = fs::path(RRB_SOURCE_DIR) / "tests" / "bad_urdf";
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);

// The message of the InputError thrown by reading `file`, and what was printed meanwhile.
struct Outcome {
  bool input_error = false;
  std::string message, pointer, printed;
};

Outcome read(const std::string& file, const std::string& base, const std::string& tip) {
  Outcome o;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  try {
    rrb::read_urdf_chain(file, base, tip, Eigen::Vector3d::Zero(), kGravity);
  } catch (const rrb::InputError& e) {
    o.input_error = true;
    o.message = e.what();
    o.pointer = e.pointer();
  } catch (const std::exception& e) {
    o.message = std::string("not an InputError: ") + e.what();
  }
  o.printed = ::testing::internal::GetCapturedStdout();
  o.printed += ::testing::internal::GetCapturedStderr();
  return o;
}

TEST(BadUrdf, EveryFileInTheCorpusIsRefusedNamingItsJointOrLink) {
  std::ifstream in(kCorpus / "expected.json");
  const auto expected = nlohmann::json::parse(in);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    const std::string name = entry.path().filename().string();
    if (name == "expected.json") continue;
    ASSERT_TRUE(expected.contains(name)) << name << " has no entry in expected.json";
    ++files;
    const auto& e = expected[name];
    const std::string base = e.value("base", std::string("base"));
    const Outcome o = read(entry.path().string(), base, "tool");
    const std::string pointer = e["pointer"].get<std::string>();
    EXPECT_TRUE(o.input_error) << name << ": " << o.message;
    EXPECT_EQ(o.pointer, pointer) << name << ": " << o.message;
    const std::string where = entry.path().string() + ": " + pointer + ": expected ";
    EXPECT_EQ(o.message.rfind(where, 0), 0u) << name << ": " << o.message;
    EXPECT_NE(o.message.find(", found "), std::string::npos) << name << ": " << o.message;
    EXPECT_EQ(o.message.find('\n'), std::string::npos) << name << ": one line\n" << o.message;
    EXPECT_EQ(o.printed, "") << name << " printed something";
    RecordProperty(name, o.message);  // the messages, in --gtest_output=xml
  }
  EXPECT_EQ(files, static_cast<int>(expected.size()));
}

TEST(BadUrdf, MissingFileIsRefused) {
  const std::string file = (kCorpus / "no-such-file.urdf").string();
  const Outcome o = read(file, "base", "tool");
  EXPECT_TRUE(o.input_error) << o.message;
  EXPECT_EQ(o.message.rfind(file + ": (document): expected ", 0), 0u) << o.message;
}

// The XML error names the parser's line.
TEST(BadUrdf, XmlErrorNamesTheLine) {
  const Outcome o = read((kCorpus / "xml-error.urdf").string(), "base", "tool");
  EXPECT_NE(o.message.find("line"), std::string::npos) << o.message;
}

}  // namespace
