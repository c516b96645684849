// lp-inf-local against GLPK and CLP on the same LPs (issue #16): rrb_micro's benchmarks "lp/...",
// registered and summarised by these (micro.cpp calls them; bench/micro/lp_peers.cpp says how).
#pragma once

#include <benchmark/benchmark.h>

#include <vector>

namespace rrb::lp_peers {

// Checks every solver against the others on every state it will time (printing any disagreement),
// then registers the benchmarks.
void register_all();
// Takes the CPU times of the "lp/..." runs (the median with repetitions); call from the reporter.
void collect(const std::vector<benchmark::BenchmarkReporter::Run>& runs);
// The table: per n, cold and warm, lp-inf-local against the best peer, their ratio and pivots.
void print_summary();

}  // namespace rrb::lp_peers
