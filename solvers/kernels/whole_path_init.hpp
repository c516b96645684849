// Initial node positions for the whole-path transcription (transcription.hpp): a local method's
// rollout sampled at the node times and put back on the path, q0 carried along the path, and the
// checks that choose among rollouts (ipopt-inf-global's init=auto).
#pragma once

#include <vector>

#include "problems/problem.hpp"
#include "solvers/method.hpp"

namespace rrb {

// Positions at the node times t (n x t.size(), column 0 = q0) from a rollout: cubic Hermite
// interpolation of (q, q_dot) between the rollout's nodes (O(dt^4)), then projected onto the path:
// the tip point (project_to_point), or on a pose task the tip pose (Gauss-Newton on the
// transcription's residual, TranscriptionModel::project).
MatrixXd sample_rollout(const Problem& p, const Trajectory& tr, const std::vector<double>& t);

// A whole-path answer's node positions (q_from at the times t_from, a grid whose path breakpoints
// are nodes) at other times t of the same path: on each piece between breakpoints the cubic through
// the four nearest nodes of that piece (Lagrange, O(h^4), from positions alone: no velocity, so no
// kink of the interpolant where the scheme has none), on the path's first interval the cubic
// through q_0 with slope qd0, q_1 and q_2 (the scheme's start), then projected onto the path as
// above. The mesh check measures the answer's own motion on the finer grid with it.
MatrixXd refine_nodes(const Problem& p, const std::vector<double>& t_from, const MatrixXd& q_from,
                      const std::vector<double>& t);

// q0 carried along the path: each node's positions projected from the previous node's (kept where
// a projection fails).
MatrixXd carry_start(const Problem& p, const std::vector<double>& t);

// Every node of tr within the robot's joint ranges (always true for a robot without ranges).
bool within_ranges(const Robot& r, const Trajectory& tr);

}  // namespace rrb
