// Shared by the whole-path transcription's tests (test_inf_global*.cpp): its first and second
// derivatives against central differences, a moving off-path start to check them at, and node
// positions from a local method's rollout as a feasible guess.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <string>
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

// Variables of positions off the path and moving (nonzero velocities and accelerations: a sine over
// the nodes plus uniform noise of 0.2 rad about q0), with the first breakpoint's m multipliers
// lambda_b perturbed too: a generic point at which to check derivatives.
inline VectorXd moving_off_path_start(const Problem& p, const Transcription& tr) {
  const int n = p.robot.dof(), N = tr.intervals(), m = p.task_dim();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  MatrixXd q(n, N + 1);
  for (int k = 0; k <= N; ++k)
    for (int j = 0; j < n; ++j) q(j, k) = p.q0[j] + 0.3 * std::sin(0.7 * k + j) + u(rng);
  VectorXd x = tr.pack(q);
  if (tr.breakpoints() > 0)
    for (int i = N * n; i < N * n + m; ++i) x[i] += u(rng);
  return x;
}

struct HessianCheck {
  std::size_t entries = 0;  // declared lower-triangle entries
  double max_rel_error = 0.0;  // over declared entries: |fd - exact| / max(1, |exact|)
  double max_outside = 0.0;    // largest |fd| at an entry the structure does not declare
};

// The exact Hessian of obj_factor f + lambda^T g against central differences (step 1e-6) of its
// gradient obj_factor grad f + J^T lambda (the Jacobian itself checked by check_derivatives); an
// upper-triangle or duplicate entry fails the test.
inline HessianCheck check_hessian(const Transcription& tr, const VectorXd& x, const VectorXd& lambda,
                                  double obj_factor) {
  const NlpProblem nlp = tr.nlp();
  const auto& hs = nlp.hessian_structure;
  VectorXd hv(static_cast<Eigen::Index>(hs.size()));
  nlp.hessian(x, obj_factor, lambda, hv);
  MatrixXd H = MatrixXd::Zero(nlp.n, nlp.n);
  std::set<std::pair<int, int>> declared;
  for (std::size_t k = 0; k < hs.size(); ++k) {
    EXPECT_GE(hs[k].first, hs[k].second) << "upper-triangle entry";
    EXPECT_TRUE(declared.insert(hs[k]).second) << "duplicate entry";
    H(hs[k].first, hs[k].second) = H(hs[k].second, hs[k].first) = hv[static_cast<Eigen::Index>(k)];
  }
  const auto& st = nlp.jacobian_structure;
  auto grad_lagrangian = [&](const VectorXd& y) {
    VectorXd jv(static_cast<Eigen::Index>(st.size())), gf(nlp.n);
    nlp.jacobian(y, jv);
    nlp.grad_f(y, gf);
    VectorXd gl = obj_factor * gf;
    for (std::size_t k = 0; k < st.size(); ++k) gl[st[k].second] += lambda[st[k].first] * jv[static_cast<Eigen::Index>(k)];
    return gl;
  };
  const double step = 1e-6;
  HessianCheck c;
  c.entries = hs.size();
  for (int j = 0; j < nlp.n; ++j) {
    VectorXd xp = x, xm = x;
    xp[j] += step;
    xm[j] -= step;
    const VectorXd fd = (grad_lagrangian(xp) - grad_lagrangian(xm)) / (2 * step);
    for (int i = 0; i < nlp.n; ++i) {
      if (declared.count({std::max(i, j), std::min(i, j)}))
        c.max_rel_error = std::max(c.max_rel_error, std::abs(fd[i] - H(i, j)) / std::max(1.0, std::abs(H(i, j))));
      else
        c.max_outside = std::max(c.max_outside, std::abs(fd[i]));
    }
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

// A local method's rollout (default options) with its series.
inline RunRecord rollout_with_series(const Problem& p, const std::string& method) {
  MadeMethod m = method_registry().make(method, {});
  m.method->reset(p);
  RolloutOptions o;
  o.record_series = true;
  return rollout(p, *m.method, o);
}

// Node positions near a feasible guess: hs-pinv's rollout at the nearest rollout node.
inline MatrixXd hs_pinv_positions(const Problem& p, const Transcription& tr) {
  const RunRecord r = rollout_with_series(p, "hs-pinv");
  EXPECT_EQ(r.status, Status::ok) << r.message;
  return nearest_node_positions(r, tr);
}

}  // namespace rrb::testing
