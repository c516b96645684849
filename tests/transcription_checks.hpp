// Shared by the whole-path transcription's tests (test_inf_global*.cpp): its derivatives against
// central differences, and node positions from a local method's rollout as a feasible guess.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "bench/run/rollout.hpp"
#include "solvers/kernels/transcription.hpp"
#include "solvers/method.hpp"

namespace rrb::testing {

struct FdCheck {
  double max_rel_error = 0.0;   // over declared entries: |fd - exact| / max(1, |exact|)
  double max_outside = 0.0;     // largest |fd| at an entry the structure does not declare
  double max_grad_error = 0.0;  // objective gradient, same measure
};

// Every entry of dg/dx and of df/dx against central differences with step 1e-6; a structure entry
// declared twice fails the test.
inline FdCheck check_derivatives(const Transcription& tr, const VectorXd& x) {
  const NlpProblem nlp = tr.nlp();
  const auto& st = nlp.jacobian_structure;
  VectorXd values(static_cast<Eigen::Index>(st.size()));
  nlp.jacobian(x, values);
  MatrixXd exact = MatrixXd::Zero(nlp.m, nlp.n);
  std::set<std::pair<int, int>> declared;
  for (std::size_t k = 0; k < st.size(); ++k) {
    EXPECT_TRUE(declared.insert(st[k]).second) << "duplicate entry " << st[k].first << ", " << st[k].second;
    exact(st[k].first, st[k].second) = values[static_cast<Eigen::Index>(k)];
  }
  VectorXd grad(nlp.n);
  nlp.grad_f(x, grad);
  const double step = 1e-6;
  FdCheck c;
  VectorXd gp(nlp.m), gm(nlp.m);
  for (int j = 0; j < nlp.n; ++j) {
    VectorXd xp = x, xm = x;
    xp[j] += step;
    xm[j] -= step;
    nlp.g(xp, gp);
    nlp.g(xm, gm);
    const VectorXd fd = (gp - gm) / (2 * step);
    for (int i = 0; i < nlp.m; ++i) {
      if (declared.count({i, j}))
        c.max_rel_error =
            std::max(c.max_rel_error, std::abs(fd[i] - exact(i, j)) / std::max(1.0, std::abs(exact(i, j))));
      else
        c.max_outside = std::max(c.max_outside, std::abs(fd[i]));
    }
    const double gfd = (nlp.f(xp) - nlp.f(xm)) / (2 * step);
    c.max_grad_error = std::max(c.max_grad_error, std::abs(gfd - grad[j]) / std::max(1.0, std::abs(grad[j])));
  }
  return c;
}

// A recorded run's positions at the transcription's node times: each the nearest rollout node's.
inline MatrixXd nearest_node_positions(const RunRecord& r, const Transcription& tr) {
  MatrixXd q(r.series.q.rows(), static_cast<Eigen::Index>(tr.times().size()));
  for (std::size_t k = 0; k < tr.times().size(); ++k) {
    std::size_t best = 0;
    for (std::size_t j = 0; j < r.series.t.size(); ++j)
      if (std::abs(r.series.t[j] - tr.times()[k]) < std::abs(r.series.t[best] - tr.times()[k])) best = j;
    q.col(static_cast<Eigen::Index>(k)) = r.series.q.col(static_cast<Eigen::Index>(best));
  }
  return q;
}

// Node positions near a feasible guess: hs-pinv's rollout at the nearest rollout node.
inline MatrixXd hs_pinv_positions(const Problem& p, const Transcription& tr) {
  MadeMethod m = method_registry().make("hs-pinv", {});
  m.method->reset(p);
  RolloutOptions o;
  o.record_series = true;
  const RunRecord r = rollout(p, *m.method, o);
  EXPECT_EQ(r.status, Status::ok) << r.message;
  return nearest_node_positions(r, tr);
}

}  // namespace rrb::testing
