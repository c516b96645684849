// Shared by the local methods' tests (test_inf_local.cpp, the lp-inf-local tests through
// lp_tests.hpp): a method made by name and reset on a problem, and one evaluation at a stage with
// its q_ddot and tau.
#pragma once

#include <string>

#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb::testing {

inline MadeMethod make(const std::string& name, const Problem& p, const OptionText& opts = {}) {
  MadeMethod m = method_registry().make(name, opts);
  m.method->reset(p);
  return m;
}

struct Evaluated {
  StepResult result;
  VectorXd qdd, tau;
};
inline Evaluated evaluate(LocalMethod& m, const StageData& s) {
  const auto n = s.M.rows();
  Evaluated e{{}, VectorXd::Zero(n), VectorXd::Zero(n)};
  e.result = m.evaluate(s, e.qdd, e.tau);
  return e;
}

}  // namespace rrb::testing
