// A problem: a robot, a path, an initial state, a duration and a step. Reading one from a file is
// problems/io/problem_file.hpp; the format is documented in the README ("Problem files").
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "problems/model/planar_chain.hpp"
#include "problems/path/path.hpp"

namespace rrb {

struct Problem {
  std::string name;         // from the file's "name"
  std::string description;  // optional free text, e.g. where a parameter reading comes from
  std::string source;       // the file it was read from
  PlanarChain robot;
  std::shared_ptr<const Path> path;
  VectorXd q0, qd0;        // rad, rad/s
  double duration = 0.0;   // s, the rollout covers [0, duration]
  double dt = 0.0;         // s, integration step
  nlohmann::json content;  // the parsed file
  std::string sha256;      // of content in canonical form (sorted keys, no spaces)
};

// Tolerance of the start-state check: |f(q0) - X_des(0)| and |J q_dot0 - X_dot_des(0)|.
inline constexpr double kStartTolerance = 1e-6;

}  // namespace rrb
