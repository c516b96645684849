// --optimise-start: with the path's start point X0 fixed, the start configuration q0 has a
// d-dimensional self-motion manifold. Parametrised by the first d joint angles (the last two
// joints solved by two-link inverse kinematics on the branch of the given q0), it is searched with
// an NLopt global algorithm for the q0 minimising an objective, and the problem is rebuilt from it.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "problems/problem.hpp"

namespace rrb {

struct StartSearch {
  std::string objective = "beta0";  // beta0: beta of the method's torque at t = 0; peak: max |tau'| of its rollout
  std::string method = "hs-pinv";   // the method whose torque or rollout is measured, NAME[:k=v,...]
  std::string algorithm = "GN_DIRECT_L";  // NLopt global algorithm (deterministic by default)
  int max_evaluations = 400;              // objective evaluations of the search
};

struct StartResult {
  Problem problem;      // the problem from the chosen start (validated like a file)
  nlohmann::json info;  // objective, method, algorithm, evaluations, value at the given and chosen q0, both q0
};

// Throws InputError for a bad objective, or a method name that is not a local method's: the checks
// optimise_start makes first, for a caller to make before any work.
void check_start_search(const StartSearch& search);

// Throws InputError as check_start_search does, or for an arm that is not redundant; the search
// itself never throws.
StartResult optimise_start(const Problem& p, const StartSearch& search);

}  // namespace rrb
