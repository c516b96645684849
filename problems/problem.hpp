// A problem: a robot, a path, an initial state, a duration and a step. Reading one from a file is
// problems/io/problem_file.hpp; the format is documented in the README ("Problem files").
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/model/robot.hpp"
#include "problems/path/path.hpp"

namespace rrb {

// What the tip must follow: its point in the plane (m = 2, a planar chain), its point in space
// (m = 3), or its point and orientation (m = 6, docs/methods.md).
enum class TaskKind { planar_position, position, pose };

// The task's dimension m: the number of rows of J q_ddot = b.
inline int task_dim(TaskKind k) { return k == TaskKind::planar_position ? 2 : k == TaskKind::position ? 3 : 6; }
// Its name in results files: "planar-position", "position" or "pose".
inline const char* task_name(TaskKind k) {
  return k == TaskKind::planar_position ? "planar-position" : k == TaskKind::position ? "position" : "pose";
}

struct Problem {
  std::string name;         // from the file's "name"
  std::string description;  // optional free text, e.g. where a parameter reading comes from
  std::string source;       // the file it was read from
  Robot robot;
  TaskKind task = TaskKind::planar_position;
  std::shared_ptr<const Path> path;
  VectorXd q0, qd0;        // rad, rad/s
  double duration = 0.0;   // s, the rollout covers [0, duration]
  double dt = 0.0;         // s, integration step
  nlohmann::json content;  // the parsed file
  std::string sha256;      // of content in canonical form (sorted keys, no spaces)

  int task_dim() const { return rrb::task_dim(task); }
};

// Tolerance of the start-state check: |f(q0) - X_des(0)| and |J q_dot0 - X_dot_des(0)|.
inline constexpr double kStartTolerance = 1e-6;

}  // namespace rrb
