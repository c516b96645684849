// lp-inf-local's cold start at the dual vertex of the largest lower bound (solvers/methods/
// lp_inf_local.cpp) against its feasible start (dual_vertex_start = false) on generated chains from
// n = 3 to 64: the same optimum, certified by LP duality, and fewer pivots, counted on the same
// random states.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>

#include "lp_tests.hpp"
#include "problems/io/generate.hpp"
#include "random_states.hpp"
#include "solvers/kernels/lp_certificate.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb {
namespace {

using rrb::testing::counter;
using rrb::testing::peak;
using rrb::testing::RandomStates;

TEST(LpColdStart, DualVertexReachesTheFeasibleStartsOptimumInFewerPivots) {
  for (int n : {3, 4, 5, 7, 10, 16, 24, 32, 48, 64}) {
    const Problem p = generate_chain(n);
    // Cold solves only; the feasible start takes about 2n pivots at n = 64, over the default cap.
    const OptionText common = {{"warm_start", "false"}, {"max_iterations", "1000"}};
    OptionText feasible_opts = common;
    feasible_opts["dual_vertex_start"] = "false";
    MadeMethod dual = method_registry().make("lp-inf-local", common);
    MadeMethod feasible = method_registry().make("lp-inf-local", feasible_opts);
    dual.method->reset(p);
    feasible.method->reset(p);
    RandomStates states(p, 1600u + static_cast<unsigned>(n));
    constexpr int kStates = 12;
    int certified = 0;
    double worst_t = 0, worst_cert = 0;
    for (int trial = 0; trial < kStates; ++trial) {
      const StageData& s = states.next();
      const std::string what = "n = " + std::to_string(n) + " trial " + std::to_string(trial);
      VectorXd qd(n), td(n), qf(n), tf(n);
      ASSERT_TRUE(dual.method->evaluate(s, qd, td).ok()) << what;
      ASSERT_TRUE(feasible.method->evaluate(s, qf, tf).ok()) << what;
      EXPECT_LT((s.J * qd - s.b).norm(), 1e-10 * (1 + s.b.norm())) << what;
      const double t_dual = peak(p.robot, td), t_feasible = peak(p.robot, tf);
      const double rel = std::abs(t_dual - t_feasible) / std::max(1.0, t_feasible);
      // Both are certified to 1e-10 below (M's condition grows with n on these chains, ~1e6 at 32).
      EXPECT_LT(rel, 2e-10) << what << ": dual vertex " << t_dual << ", feasible start " << t_feasible;
      worst_t = std::max(worst_t, rel);
      if (const LpCertificate c = lp_duality_certificate(p.robot, s, qd); c.generic) {
        ++certified;
        EXPECT_GE(c.min_mu, -1e-9) << what;
        const double gap = std::abs(t_dual - c.dual) / std::max(1.0, t_dual);
        EXPECT_LT(gap, 1e-10) << what << ": peak " << t_dual << ", dual " << c.dual;
        worst_cert = std::max(worst_cert, gap);
      }
    }
    EXPECT_GE(certified, kStates * 3 / 4) << "n = " << n;
    const long pivots_dual = counter(*dual.method, "iterations");
    const long pivots_feasible = counter(*feasible.method, "iterations");
    EXPECT_EQ(counter(*dual.method, "feasible_starts"), 0) << "n = " << n << ": a dual vertex was refused";
    EXPECT_EQ(counter(*feasible.method, "feasible_starts"), kStates) << "n = " << n;
    EXPECT_LE(pivots_dual, pivots_feasible) << "n = " << n;
    std::cout << "n = " << n << ": pivots a cold solve " << static_cast<double>(pivots_dual) / kStates
              << " from the dual vertex, " << static_cast<double>(pivots_feasible) / kStates
              << " from the feasible start; worst |t_dual - t_feasible| / max(1, t) " << format_number(worst_t)
              << ", " << certified << " of " << kStates << " certified, worst |peak - dual| / max(1, t) "
              << format_number(worst_cert) << "\n";
  }
}

}  // namespace
}  // namespace rrb
