// The paper note's TMA sections (results/paper-3r.md): Table 1 and the beta check of its
// modifications, and Table 2 under each reading of the loop's stopping rule. Each section is
// computed from the runs it is given or names (tests/test_paper_note.cpp checks them against runs
// of its own).
#pragma once

#include <string>
#include <vector>

#include "bench/record/run_record.hpp"
#include "problems/problem.hpp"
#include "solvers/options.hpp"

namespace rrb::paper {

// Table 1 from a tma run on paper-3r at its defaults (r = 0.23), with the count of modifications that
// met the band and lowered beta.
std::string table1_section(const RunRecord& tma);

// For every modification of `accepted` (tma:on_beta_rise=accept, its series recorded: the states)
// that met the band at a higher beta: the default run `tma`'s modification at that time, and a scan
// of the exactly tracking torques at that state (n = 3: a line), the lowest beta among those meeting
// the band.
std::string beta_section(const Problem& p, const RunRecord& tma, const RunRecord& accepted);

// One reading of the modification loop's stopping rule (and its select rule and k), as tma options.
struct Reading {
  std::string name;     // as printed in the note's heading
  OptionText options;   // tma options, r excepted
  std::string meaning;  // one line
};
// The readings Table 2 is measured under; the first is tma's default.
std::vector<Reading> table2_readings();

// k implied by the paper's Table 2 if the loop stops when the largest torque, scaled by k at each
// step from a fixed start, reaches (1 + r) eps at a constant eps: steps = c - ln(1 + r) / ln(1 / k).
// The least-squares fit of steps against ln(1 + r) over the paper's six rows.
double paper_k_fit();

// Table 2 (r against loop steps and beta after the first modification) under every reading, each
// beside the paper's, and which side of the band holds the default reading's loop.
std::string table2_section(const Problem& p);

}  // namespace rrb::paper
