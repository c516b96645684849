// Shared by lp-inf-local's tests (test_lp_inf_local.cpp, test_lp_warm_start.cpp,
// test_lp_cold_start.cpp): the checks every answer must pass, and the catalogue problems they run
// on (a method made and reset, and one evaluation: local_method_tests.hpp).
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "local_method_tests.hpp"
#include "random_states.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb::testing {

// Checks what every answer must satisfy and returns its peak |tau'|.
inline double checked_peak(const Problem& p, const StageData& s, const Evaluated& e, const std::string& what) {
  EXPECT_TRUE(e.result.ok()) << what << ": " << e.result.message;
  EXPECT_LT((s.J * e.qdd - s.b).norm(), 1e-10 * (1 + s.b.norm())) << what;
  EXPECT_LT((e.tau - (s.M * e.qdd + s.h)).norm(), 1e-12 * (1 + e.tau.norm())) << what;
  return peak(p.robot, e.tau);
}

inline double rel(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

inline long counter(const LocalMethod& m, const char* name) { return m.counters()[name].get<long>(); }

inline constexpr const char* kLpProblems[] = {"paper-3r", "chain-4-gravity", "chain-8-gravity"};

}  // namespace rrb::testing
