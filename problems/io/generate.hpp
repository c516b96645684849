// Generated problems: an n-link planar chain with gravity, for studies of how methods scale with n.
//
// The arm is one 2 m, 10 kg arm cut into n tapering uniform rods (the base link twice as long as the
// last, six times as heavy), so that problems of different n describe comparable arms. The start
// configuration curls the arm in one sense, its links' absolute angles evenly from 80 deg down to
// -60 deg: every link points to the right, so every joint carries a static gravity torque of the
// same sign, and the torque limits are 1.5 times those torques (as in the catalogue's gravity
// chains: an even share is possible at rest). The path is one revolution of a circle of radius
// 0.2 m, quintic time law over 3 s, placed so that its start point is f(q0) and it stays on the
// base's side of the start: |X| <= |f(q0)|, well inside the reach. The arm starts at rest.
#pragma once

#include <nlohmann/json.hpp>

#include "problems/io/problem_file.hpp"

namespace rrb {

inline constexpr int kGeneratedChainMinLinks = 3;
inline constexpr int kGeneratedChainMaxLinks = 64;

// The problem file (the schema parse_problem reads) of the n-link chain "chain-N-gen",
// n in [kGeneratedChainMinLinks, kGeneratedChainMaxLinks]; std::invalid_argument otherwise.
nlohmann::json generate_chain_json(int n);

// parse_problem of generate_chain_json(n), with source "generated:chain-N-gen".
Problem generate_chain(int n);

}  // namespace rrb
