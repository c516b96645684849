// Problem files: the documented format loads, the catalogue matches docs/methods.md, and bad input is
// refused with a message naming the file and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "bench/run/runner.hpp"
#include "problems/io/json_input.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/io/text.hpp"

namespace rrb {
namespace {

using nlohmann::json;

// The format of the foundation issue, one segment of the paper's path, in a vertical plane.
json issue_example() {
  return json::parse(R"({ "name": "example",
    "robot": { "type": "planar-chain", "gravity": [0, -9.81],
               "links": [ {"mass": 10, "length": 1, "com": 0.5, "inertia": 0.8333},
                          {"mass": 10, "length": 1, "com": 0.5, "inertia": 0.8333},
                          {"mass": 10, "length": 1, "com": 0.5, "inertia": 0.8333} ],
               "tau_max": [54, 24, 6] },
    "path": { "type": "piecewise-polynomial",
              "segments": [ {"t0": 0, "t1": 0.4472, "x": [1.41421356, 0, 0.5], "y": [0.41421356, 0, -0.5]} ] },
    "initial": { "q_deg": [45, -135, 135], "qd": [0, 0, 0] },
    "duration": 0.4472, "dt": 0.001 })");
}

// Parses `j` and returns the InputError's message, or "" when it loads.
std::string error_of(const json& j) {
  try {
    parse_problem(j, "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Problem, IssueFormatLoads) {
  const Problem p = parse_problem(issue_example(), "example.json");
  EXPECT_EQ(p.name, "example");
  ASSERT_EQ(p.robot.dof(), 3);
  EXPECT_DOUBLE_EQ(p.robot.planar()->gravity.y(), -9.81);
  EXPECT_DOUBLE_EQ(p.robot.planar()->links[2].inertia, 0.8333);
  EXPECT_NEAR(p.q0[1], -135.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_EQ(p.robot.planar()->tau_min, -p.robot.planar()->tau_max);  // symmetric when tau_min is absent
  // "q" in radians gives the same problem.
  json j = issue_example();
  j["initial"].erase("q_deg");
  j["initial"]["q"] = {std::numbers::pi / 4, -3 * std::numbers::pi / 4, 3 * std::numbers::pi / 4};
  EXPECT_LT((parse_problem(j, "r.json").q0 - p.q0).norm(), 1e-15);
}

TEST(Problem, PaperProblemMatchesMethodsPage) {
  const Problem p = load_catalogue_problem("paper-3r");
  const double T = std::sqrt(0.2), s2 = std::sqrt(2.0);
  EXPECT_NEAR(p.duration, 2 * T, 1e-12);
  EXPECT_EQ(p.robot.planar()->tau_max, Eigen::Vector3d(54, 24, 6));
  EXPECT_EQ(p.robot.planar()->gravity, Eigen::Vector2d::Zero());
  for (const Link& l : p.robot.planar()->links) {
    EXPECT_EQ(l.mass, 10.0);
    EXPECT_EQ(l.length, 1.0);
    EXPECT_NEAR(l.inertia, 10.0 / 12.0, 1e-15);
  }
  const PathPoint a = p.path->eval(0.0), e = p.path->eval(2 * T);
  EXPECT_LT((a.x - Eigen::Vector2d(s2, s2 - 1)).norm(), 1e-15);
  EXPECT_LT((e.x - Eigen::Vector2d(s2 + 0.2, s2 - 1.2)).norm(), 1e-14);
  EXPECT_LT(e.xd.norm(), 1e-14);
  EXPECT_LT((p.path->eval(0.1).xdd - Eigen::Vector2d(1, -1)).norm(), 1e-14);
  EXPECT_LT((p.path->eval(0.6).xdd - Eigen::Vector2d(-1, 1)).norm(), 1e-14);
  // The jump at T is a breakpoint, with continuous position and velocity.
  ASSERT_EQ(p.path->num_pieces(), 2);
  EXPECT_NEAR(p.path->breaks()[1], T, 1e-15);
  EXPECT_LT((p.path->eval(T, 0).x - p.path->eval(T, 1).x).norm(), 1e-15);
  EXPECT_LT((p.path->eval(T, 0).xd - p.path->eval(T, 1).xd).norm(), 1e-15);
  // The reading of tau_max is recorded in the file.
  EXPECT_NE(p.description.find("62454"), std::string::npos);
}

TEST(Problem, EveryCatalogueProblemLoadsAndStartsOnItsPath) {
  const auto names = catalogue_names();
  for (const char* must :
       {"paper-3r", "long-3r-circles", "hs-long-line", "chain-4-gravity", "chain-8-gravity", "panda-line", "iiwa-line"})
    EXPECT_NE(std::find(names.begin(), names.end(), must), names.end()) << must;
  for (const auto& name : names) {
    const Problem p = load_catalogue_problem(name);
    EXPECT_EQ(p.name, name);
    RobotWorkspace ws(p.robot);
    PointVector x0;
    tip_point(p.robot, p.q0, ws, x0);
    EXPECT_LT((x0 - p.path->eval(0).x).norm(), kStartTolerance);
  }
  EXPECT_GE(load_catalogue_problem("long-3r-circles").duration, 5.0);
  EXPECT_EQ(load_catalogue_problem("chain-8-gravity").robot.dof(), 8);
  EXPECT_NE(load_catalogue_problem("chain-4-gravity").robot.planar()->gravity.norm(), 0.0);
  for (const char* arm : {"panda-line", "iiwa-line"}) {
    const Problem p = load_catalogue_problem(arm);
    ASSERT_TRUE(p.robot.spatial()) << arm;
    EXPECT_EQ(p.robot.dof(), 7) << arm;
    EXPECT_EQ(p.task_dim(), 3) << arm;
    EXPECT_NEAR(p.robot.spatial()->gravity.z(), -9.81, 1e-12) << arm;
    // The start is well inside every joint range.
    EXPECT_TRUE(((p.q0 - p.robot.q_min()).array() > 0.1).all()) << arm;
    EXPECT_TRUE(((p.robot.q_max() - p.q0).array() > 0.1).all()) << arm;
  }
}

TEST(Problem, HollerbachSuhLongLineIsTheirPath) {
  // The arm of paper-3r at rest at q0 = (45, -135, 135) deg, a straight line from its tip to
  // (2.25, -0.4) m, bang-bang along the line with |acceleration| sqrt(2) m/s^2, rest to rest.
  const Problem p = load_catalogue_problem("hs-long-line");
  const Problem paper = load_catalogue_problem("paper-3r");
  ASSERT_TRUE(p.robot.planar());
  EXPECT_EQ(p.robot.tau_max(), paper.robot.tau_max());
  EXPECT_EQ(p.robot.tau_max(), (VectorXd(3) << 54, 24, 6).finished());
  const double d = std::numbers::pi / 180.0;
  EXPECT_LT((p.q0 - VectorXd(Eigen::Vector3d(45 * d, -135 * d, 135 * d))).norm(), 1e-12);
  EXPECT_EQ(p.qd0.norm(), 0.0);
  // The tip of q0, by hand: (cos 45 + cos(-90) + cos 45, sin 45 + sin(-90) + sin 45).
  const Eigen::Vector2d x0(std::sqrt(2.0), std::sqrt(2.0) - 1.0), x1(2.25, -0.4);
  EXPECT_LT((p.path->eval(0).x - x0).norm(), 1e-12);
  EXPECT_LT((p.path->eval(p.duration, p.path->num_pieces() - 1).x - x1).norm(), 1e-12);
  EXPECT_LT(p.path->eval(p.duration, p.path->num_pieces() - 1).xd.norm(), 1e-12);
  const Eigen::Vector2d u = (x1 - x0).normalized();
  for (double f : {0.1, 0.3, 0.49, 0.51, 0.8, 0.99}) {
    const double t = f * p.duration;
    const PathPoint pt = p.path->eval(t, p.path->piece_at(t));
    EXPECT_NEAR(pt.xdd.norm(), std::sqrt(2.0), 1e-12) << t;
    EXPECT_NEAR(std::abs(pt.xdd.dot(u)), std::sqrt(2.0), 1e-12) << "along the line, t = " << t;
    EXPECT_EQ(pt.xdd.dot(u) > 0, f < 0.5) << "accelerating, then decelerating; t = " << t;
  }
}

TEST(Problem, Sha256IsOfTheContent) {
  // FIPS 180-2 test vector.
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  const Problem a = parse_problem(issue_example(), "a.json");
  const Problem b = parse_problem(issue_example(), "b.json");
  EXPECT_EQ(a.sha256, b.sha256);  // the file name is not content
  json j = issue_example();
  j["dt"] = 0.002;
  EXPECT_NE(parse_problem(j, "a.json").sha256, a.sha256);
}

struct BadCase {
  const char* what;
  std::function<void(json&)> edit;
  const char* pointer;  // the field the message must name
};

TEST(Problem, BadInputNamesFileAndField) {
  const std::vector<BadCase> cases = {
      {"start off the path", [](json& j) { j["initial"]["q_deg"][0] = 46; }, "/initial/q_deg"},
      {"start velocity off the path",
       [](json& j) {
         j["initial"]["qd"] = {0.1, 0, 0};
       },
       "/initial/qd"},
      {"missing field", [](json& j) { j.erase("dt"); }, "/dt"},
      {"tau_max length",
       [](json& j) {
         j["robot"]["tau_max"] = {54, 24};
       },
       "/robot/tau_max"},
      {"q0 length",
       [](json& j) {
         j["initial"]["q_deg"] = {45, -135};
       },
       "/initial/q_deg"},
      {"negative mass", [](json& j) { j["robot"]["links"][1]["mass"] = -1; }, "/robot/links/1/mass"},
      {"negative inertia", [](json& j) { j["robot"]["links"][0]["inertia"] = -0.1; }, "/robot/links/0/inertia"},
      {"zero tau_max", [](json& j) { j["robot"]["tau_max"][2] = 0; }, "/robot/tau_max/2"},
      {"dt above duration", [](json& j) { j["dt"] = 1.0; }, "/dt"},
      {"dt zero", [](json& j) { j["dt"] = 0; }, "/dt"},
      {"wrong type", [](json& j) { j["duration"] = "long"; }, "/duration"},
      {"unknown field",
       [](json& j) {
         j["robot"]["gravty"] = {0, 0};
       },
       "/robot/gravty"},
      {"unknown path type", [](json& j) { j["path"]["type"] = "spline"; }, "/path/type"},
      {"path too short", [](json& j) { j["duration"] = 0.5; }, "/path"},
      {"out of reach", [](json& j) { j["path"]["segments"][0]["x"][2] = 40.0; }, "/path"},
      {"segment gap",
       [](json& j) {
         j["path"]["segments"].push_back({{"t0", 0.5}, {"t1", 0.9}, {"x", {1.5}}, {"y", {0.3}}});
         j["duration"] = 0.9;
       },
       "/path/segments/1/t0"},
      {"position jump",
       [](json& j) {
         j["path"]["segments"].push_back({{"t0", 0.4472}, {"t1", 0.9}, {"x", {1.0}}, {"y", {0.3}}});
         j["duration"] = 0.9;
       },
       "/path/segments/1"},
  };
  for (const auto& c : cases) {
    json j = issue_example();
    c.edit(j);
    const std::string msg = error_of(j);
    EXPECT_NE(msg, "") << c.what << ": accepted";
    EXPECT_EQ(msg.rfind("bad.json: " + std::string(c.pointer) + ":", 0), 0u) << c.what << ": " << msg;
    EXPECT_NE(msg.find("expected"), std::string::npos) << msg;
    EXPECT_NE(msg.find("found"), std::string::npos) << msg;
  }
}

// A spatial arm's problem file: the URDF robot, the task and 3-D paths, each bad field named. The
// problem is the catalogue's panda-line, read as the catalogue file (its URDF named relative to it).
TEST(Problem, SpatialArmBadInputNamesFileAndField) {
  const std::string file = catalogue_dir() + "/panda-line.json";
  const json good = read_json_file(file);
  ASSERT_NO_THROW(parse_problem(good, file));
  const std::vector<BadCase> cases = {
      {"no such URDF", [](json& j) { j["robot"]["file"] = "../robots/no-such.urdf"; }, ""},
      {"unknown tip link", [](json& j) { j["robot"]["tip"] = "panda_hand"; }, ""},
      {"gravity of two coordinates",
       [](json& j) {
         j["robot"]["gravity"] = {0, -9.81};
       },
       "/robot/gravity"},
      {"unknown task", [](json& j) { j["task"] = "orientation"; }, "/task"},
      {"planar line on a spatial arm",
       [](json& j) {
         j["path"]["start"] = {0.25, -0.17};
       },
       "/path/start"},
      {"start off the path", [](json& j) { j["initial"]["q"][0] = -0.5; }, "/initial/q"},
      {"circle without its plane",
       [](json& j) {
         j["path"] = {{"type", "circle"}, {"centre", {0.3, 0, 0.5}}, {"radius", 0.1}, {"revolutions", 1}};
       },
       "/path/u"},
      {"circle plane not orthonormal",
       [](json& j) {
         j["path"] = {{"type", "circle"},   {"centre", {0.3, 0, 0.5}}, {"u", {1, 0, 0}},
                      {"v", {0.6, 0.8, 0}}, {"radius", 0.1},           {"revolutions", 1}};
       },
       "/path/v"},
      {"polynomial path without z",
       [](json& j) {
         j["path"] = {{"type", "piecewise-polynomial"},
                      {"segments", {{{"t0", 0}, {"t1", 2}, {"x", {0.25}}, {"y", {-0.17}}}}}};
       },
       "/path/segments/0/z"},
  };
  for (const BadCase& c : cases) {
    json j = good;
    c.edit(j);
    try {
      parse_problem(j, file);
      ADD_FAILURE() << c.what << ": accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
      if (*c.pointer) {
        EXPECT_EQ(msg.rfind(file + ": " + c.pointer + ":", 0), 0u) << c.what << ": " << msg;
      } else {
        EXPECT_NE(msg.find(".urdf"), std::string::npos) << c.what << ": the message names the URDF file: " << msg;
      }
    }
  }
  // A planar chain has only its planar task.
  json planar = issue_example();
  planar["task"] = "pose";
  EXPECT_NE(error_of(planar).find("/task"), std::string::npos) << error_of(planar);
}

TEST(Problem, UnreadableAndTruncatedFiles) {
  const auto dir = std::filesystem::temp_directory_path() / "rrb_test_problem";
  std::filesystem::create_directories(dir);
  const std::string truncated = (dir / "truncated.json").string();
  { std::ofstream(truncated) << issue_example().dump().substr(0, 120); }
  try {
    read_problem_file(truncated);
    ADD_FAILURE() << "truncated file accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), truncated);
    EXPECT_NE(std::string(e.what()).find("valid JSON"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_problem_file((dir / "missing.json").string()), InputError);
  EXPECT_THROW(load_catalogue_problem("no-such-problem"), InputError);
  std::filesystem::remove_all(dir);
}

// docs/adding-a-problem.md's example: a six-joint arm of its own URDF, read by writing only its
// files. The loader's message gives the start point the file uses, hs-pinv tracks it within the
// joint ranges, and lp-inf-local spins the free joints out of them (what the page says).
TEST(Problem, ExampleSixJointArmFromItsFilesAlone) {
  const std::string file = std::string(RRB_SOURCE_DIR) + "/examples/six-joint-arm/line.json";
  const Problem p = read_problem_file(file);
  ASSERT_TRUE(p.robot.spatial());
  EXPECT_EQ(p.robot.dof(), 6);
  EXPECT_EQ(p.task_dim(), 3);
  nlohmann::json moved = p.content;
  moved["robot"]["file"] = std::string(RRB_SOURCE_DIR) + "/examples/six-joint-arm/arm.urdf";
  moved["path"]["start"] = {0, 0, 0};
  try {
    parse_problem(moved, "line.json");
    ADD_FAILURE() << "a start off the path was accepted";
  } catch (const InputError& e) {
    const PointVector x0 = p.path->eval(0.0).x;
    const std::string found = "found f(q0) = (" + format_number(x0[0], 10) + ", " + format_number(x0[1], 10) + ", " +
                              format_number(x0[2], 10) + ")";
    EXPECT_NE(std::string(e.what()).find(found), std::string::npos) << e.what();
  }
  const RunRecord pinv = execute_run(p, MethodSpec{"hs-pinv", "hs-pinv", {}}, {});
  EXPECT_EQ(pinv.status, Status::ok) << pinv.message;
  EXPECT_EQ(pinv.summary.joint_limit_nodes, 0);
  EXPECT_LT(pinv.summary.path_error_max, 1e-9);
  const RunRecord lp = execute_run(p, MethodSpec{"lp-inf-local", "lp-inf-local", {}}, {});
  EXPECT_GT(lp.summary.joint_limit_excursion_max, 1.0);
  EXPECT_GT(lp.summary.path_error_max, 1e-3);
}

}  // namespace
}  // namespace rrb
