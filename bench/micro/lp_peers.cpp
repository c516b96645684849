// lp-inf-local against two general LP codes on the same LPs (issue #16): GLPK (glp_simplex) and CLP
// (ClpSimplex::primal and ::dual), both without presolve, at n = 3, 7, 16, 32, 64 on generated
// chains (problems/generate.hpp). Benchmark-only: GLPK and CLP are linked to rrb_micro alone.
//
// The LP is lp-inf-local's, rows divided by the torque limits (solvers/lp_inf_local.cpp):
//   x = (q_ddot, t):  min t  s.t.  J q_ddot = b,  (M_i q_ddot + h_i) / tau_max_i <= t,
//                     -(M_i q_ddot + h_i) / |tau_min_i| <= t,   every variable free.
// Cold: 20 random states (as tests/random_states.hpp makes them: q, q_dot uniform in [-1.5, 1.5],
// t = 0.3 s on the first piece, sigma_min / sigma_max of J >= 1e-2), each solved from scratch
// (lp-inf-local with warm_start off; the peers from their slack basis, glp_std_basis and a fresh
// loadProblem). Warm: 200 consecutive nodes of an hs-pinv rollout from the middle of the run, each
// solved from the previous node's basis (lp-inf-local's warm start; GLPK keeps its basis across the
// new coefficients; CLP's status array is copied into the reloaded model). The LP's optimal active
// set hardly changes along hs-pinv's nodes, so "warm-lp" adds the first 200 nodes of lp-inf-local's
// own rollout, where it changes at one node in seven (at n = 7; the 17 cold restarts in 200
// nodes were there), at the n where that rollout lasts 200 nodes before it diverges (n = 3, 7; an
// unstable self-motion, as on chain-8-gravity). The first node of a warm sequence is solved cold and
// not timed. Each timed solve includes what it needs to take the new
// stage's data: lp-inf-local's evaluate() fills its rows, factorises J and returns the torques;
// the peers' include loading the coefficients and bounds.
//
// Tolerances: the peers' defaults stop early (GLPK's 1e-7, CLP's 1e-7: a wrong "optimal" t far
// above the optimum at n = 32 for CLP's dual), so both are set to kPeerTol on primal and dual
// feasibility. Before anything is timed, every solver solves every state it will be timed on, in
// the mode it will be timed in, and its optimum t is compared with lp-inf-local's, to kAgree
// relative; a disagreement is printed with the state, and the solver is then left out of "best
// peer" at that n (and marked), never dropped silently. lp-inf-local's answer at every state timed
// is checked by its LP-duality certificate (solvers/kernels/lp_certificate.hpp), which settles a
// disagreement: a peer above a certified t stopped off the optimum. (GLPK's rational simplex,
// glp_exact, would be a second arbiter, but tried over these states it had not finished after ten
// minutes.) Times are CPU time per solve, the median of
// kRepetitions runs; pivots per solve are counted along the same sequences (the solvers' own counts).
#include "bench/micro/lp_peers.hpp"

#include "bench/micro/lp_peer_solvers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>

#include <Eigen/SVD>

#include "bench/run/rollout.hpp"
#include "problems/io/generate.hpp"
#include "solvers/kernels/lp_certificate.hpp"
#include "solvers/method.hpp"
#include "solvers/stage.hpp"

namespace rrb::lp_peers {
namespace {

const std::vector<int> kSizes = {3, 7, 16, 32, 64};
constexpr int kColdStates = 20;
constexpr int kWarmNodes = 200;
constexpr double kAgree = 1e-9;     // relative agreement on t required of every solver
constexpr int kRepetitions = 3;

// The states of one n.
enum class Mode { cold, warm, warm_lp };
const std::vector<std::pair<Mode, std::string>> kModes = {
    {Mode::cold, "cold"}, {Mode::warm, "warm"}, {Mode::warm_lp, "warm-lp"}};

struct Case {
  Problem p;
  std::vector<StageData> cold, warm, warm_lp;
  const std::vector<StageData>& states(Mode m) const {
    return m == Mode::cold ? cold : m == Mode::warm ? warm : warm_lp;
  }
};

double sigma_ratio(const MatrixXd& A) {
  const Eigen::JacobiSVD<MatrixXd> svd(A);
  const VectorXd& sv = svd.singularValues();
  return sv[sv.size() - 1] / sv[0];
}

const Case& case_for(int n) {
  static std::map<int, std::unique_ptr<Case>> cache;
  auto& c = cache[n];
  if (c) return *c;
  c = std::make_unique<Case>(Case{generate_chain(n), {}, {}, {}});
  const Problem& p = c->p;
  RobotWorkspace ws(p.robot);
  StageData s(p);
  std::mt19937 rng(1600u + static_cast<unsigned>(n));
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  while (static_cast<int>(c->cold.size()) < kColdStates) {
    const VectorXd q = VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
    const VectorXd qd = VectorXd::NullaryExpr(n, [&](Eigen::Index) { return u(rng); });
    evaluate_stage(p, 0.3, 0, q, qd, ws, s);
    if (sigma_ratio(s.J) >= 1e-2) c->cold.push_back(s);
  }
  for (const char* method : {"hs-pinv", "lp-inf-local"}) {
    MadeMethod m = method_registry().make(method, {});
    m.method->reset(p);
    RolloutOptions o;
    o.record_series = true;
    const RunRecord r = rollout(p, *m.method, o);
    const int nodes = static_cast<int>(r.series.t.size());
    const bool hs = method[0] == 'h';
    if (!hs && nodes < kWarmNodes) continue;  // diverged before: no warm-lp at this n
    const int first = hs ? std::max(0, std::min(nodes / 2 - kWarmNodes / 2, nodes - kWarmNodes)) : 0;
    for (int k = first; k < std::min(nodes, first + kWarmNodes); ++k) {
      const double t = r.series.t[static_cast<std::size_t>(k)];
      evaluate_stage(p, t, p.path->piece_at(t), r.series.q.col(k), r.series.qd.col(k), ws, s);
      (hs ? c->warm : c->warm_lp).push_back(s);
    }
  }
  return *c;
}

// What the check before timing found, per (solver, n, mode).
struct Check {
  double worst_rel = 0.0;  // max over states of |t - t_lp| / max(|t|, |t_lp|)
  int disagreements = 0;   // states beyond kAgree (or failed)
  // A peer's disagreements at states where lp-inf-local's t is certified optimal and the peer's t
  // is above it or missing: the peer stopped off the optimum. lp-inf-local's entry: the states
  // whose t is certified, and the worst relative gap of the certificates.
  int settled = 0;
  double worst_gap = 0.0;
  double pivots = 0.0;  // per timed solve (the warm sequence's first, cold, solve excluded)
};
// lp-inf-local's t at a state is certified optimal when its LP-duality certificate
// (solvers/kernels/lp_certificate.hpp) is dual feasible and its lower bound meets the peak.
constexpr double kCertified = 1e-10;  // relative gap between the peak and the dual bound
double relative_difference(double a, double b) { return std::abs(a - b) / std::max(std::abs(a), std::abs(b)); }
std::map<std::string, Check>& checks() {
  static std::map<std::string, Check> c;
  return c;
}
std::map<std::string, double>& times() {  // CPU ns per iteration, by benchmark name
  static std::map<std::string, double> t;
  return t;
}

std::string bench_name(const std::string& solver, int n, Mode mode) {
  std::string m;
  for (const auto& [md, name] : kModes)
    if (md == mode) m = name;
  return "lp/" + m + "/" + solver + "/" + std::to_string(n);
}

// Solves every state of a mode (a warm sequence's first cold, untimed, its pivots not counted) and
// checks each peer's t against lp-inf-local's.
void check_case(int n) {
  const Case& c = case_for(n);
  for (const auto& [mode, mode_name] : kModes) {
    const std::vector<StageData>& states = c.states(mode);
    if (states.size() < 2) continue;
    const bool warm = mode != Mode::cold;
    const std::size_t from = warm ? 1 : 0;  // the timed states
    std::vector<double> ref;
    std::vector<bool> certified(states.size(), false);
    for (const auto& [kind, name] : kSolvers) {
      std::unique_ptr<Solver> s = make_solver(kind, c.p);
      std::vector<double> t(states.size(), std::nan(""));
      if (warm) {
        s->restart();
        t[0] = s->solve(states[0], true);
      }
      const long before = s->pivots();
      Check& ck = checks()[bench_name(name, n, mode)];
      for (std::size_t k = from; k < states.size(); ++k) {
        t[k] = s->solve(states[k], warm);
        if (kind != Kind::lp || !std::isfinite(t[k])) continue;
        const LpCertificate cert = lp_duality_certificate(c.p.robot, states[k], *s->point());
        if (!cert.generic || !(cert.min_mu >= -1e-9)) continue;
        const double gap = relative_difference(cert.peak, cert.dual);
        ck.worst_gap = std::max(ck.worst_gap, gap);
        certified[k] = gap <= kCertified;
        if (certified[k]) ++ck.settled;
      }
      ck.pivots = static_cast<double>(s->pivots() - before) / static_cast<double>(states.size() - from);
      if (kind == Kind::lp) {
        ref = t;
        for (std::size_t k = from; k < t.size(); ++k)
          if (!std::isfinite(t[k])) {
            ++ck.disagreements;
            std::printf("lp peers: n = %d %s state %zu: lp-inf-local failed\n", n, mode_name.c_str(), k);
          }
        continue;
      }
      for (std::size_t k = from; k < t.size(); ++k) {
        const double r = relative_difference(t[k], ref[k]);
        if (!(r <= kAgree)) {
          ++ck.disagreements;
          if (certified[k] && !(t[k] < ref[k])) ++ck.settled;
          std::printf(
              "lp peers: n = %d %s state %zu: %s t = %.17g, lp-inf-local t = %.17g (rel %.3g, %s)\n", n,
              mode_name.c_str(), k, name.c_str(), t[k], ref[k], r,
              certified[k] ? "lp-inf-local's t certified optimal" : "lp-inf-local's t not certified");
        }
        if (std::isfinite(r)) ck.worst_rel = std::max(ck.worst_rel, r);
      }
    }
  }
  std::fflush(stdout);
}

void bm(benchmark::State& state, Kind kind, int n, Mode mode) {
  const Case& c = case_for(n);
  const std::vector<StageData>& states = c.states(mode);
  std::unique_ptr<Solver> s = make_solver(kind, c.p);
  double sink = 0.0;
  for (auto _ : state) {
    if (mode != Mode::cold) {
      state.PauseTiming();
      s->restart();
      sink += s->solve(states[0], true);
      state.ResumeTiming();
      for (std::size_t k = 1; k < states.size(); ++k) sink += s->solve(states[k], true);
    } else {
      for (const StageData& st : states) sink += s->solve(st, false);
    }
    benchmark::DoNotOptimize(sink);
  }
}

}  // namespace

void register_all() {
  for (int n : kSizes) check_case(n);
  for (int n : kSizes)
    for (const auto& [mode, mode_name] : kModes) {
      if (case_for(n).states(mode).size() < 2) continue;
      for (const auto& [kind, name] : kSolvers) {
        const Kind k = kind;
        const Mode m = mode;
        benchmark::RegisterBenchmark(bench_name(name, n, mode).c_str(),
                                     [k, n, m](benchmark::State& s) { bm(s, k, n, m); })
            ->Unit(benchmark::kMicrosecond)
            ->Repetitions(kRepetitions)
            ->ReportAggregatesOnly(true);
      }
    }
}

void collect(const std::vector<benchmark::BenchmarkReporter::Run>& runs) {
  for (const auto& r : runs) {
    const std::string& name = r.run_name.function_name;
    if (name.rfind("lp/", 0) != 0 || r.error_occurred) continue;
    if (r.run_type != benchmark::BenchmarkReporter::Run::RT_Aggregate || r.aggregate_name != "median") continue;
    double unit = 1.0;
    switch (r.time_unit) {
      case benchmark::kNanosecond:
        unit = 1.0;
        break;
      case benchmark::kMicrosecond:
        unit = 1e3;
        break;
      case benchmark::kMillisecond:
        unit = 1e6;
        break;
      case benchmark::kSecond:
        unit = 1e9;
        break;
    }
    times()[name] = r.GetAdjustedCPUTime() * unit;
  }
}

void print_summary() {
  if (times().empty()) return;
  std::printf(
      "\n== lp-inf-local against GLPK and CLP (presolve off, tolerances %.0e), CPU us per solve, median of %d ==\n",
      kPeerTol, kRepetitions);
  std::printf(
      "  cold: %d random states each from scratch; warm: %d consecutive hs-pinv rollout nodes, each from\n"
      "  the previous basis; warm-lp: the first %d nodes of lp-inf-local's own rollout (where it lasts\n"
      "  that long), where the optimal active set changes. Every solver agreed with lp-inf-local to\n"
      "  %.0e relative on t at every state timed unless marked (a peer marked ! disagreed somewhere and\n"
      "  is not counted as best unless no peer agreed). Goals: cold ratio <= 0.3, warm ratios <= 0.2,\n"
      "  lp-inf-local's warm pivots <= 0.3 a solve along a rollout at n = 7.\n",
      kColdStates, kWarmNodes - 1, kWarmNodes, kAgree);
  std::printf(
      "  \"certified\": the states at which lp-inf-local's t is proved optimal by LP duality (its dual bound\n"
      "  within %.0e of it), of those timed, and the worst gap of a dual feasible certificate (a state with\n"
      "  more active rows than a vertex needs has none). Each peer's entry: its worst relative difference from\n"
      "  lp-inf-local, ! if beyond %.0e somewhere, then disagreements / those at a certified t with the\n"
      "  peer above it or failed (the peer stopped off the optimum).\n",
      kCertified, kAgree);
  std::printf("  %3s %8s %12s %12s %12s %6s %9s %9s %16s  %s\n", "n", "mode", "lp-inf-local", "best peer", "(which)",
              "ratio", "lp pivots", "peer piv", "certified", "each peer");
  bool cold_ok = true, warm_ok = true, agree = true;
  int disagreements = 0, settled = 0, timed_states = 0, certified = 0;
  double pivots7 = std::nan("");
  for (int n : kSizes)
    for (const auto& [mode, mode_name] : kModes) {
      const std::size_t states = case_for(n).states(mode).size();
      if (states < 2) continue;
      const std::size_t solves = mode == Mode::cold ? states : states - 1;
      const auto per_solve_us = [&](const std::string& solver) {
        const auto it = times().find(bench_name(solver, n, mode));
        return it == times().end() ? std::nan("") : it->second / 1e3 / static_cast<double>(solves);
      };
      const double lp = per_solve_us("lp-inf-local");
      const Check& lpc = checks()[bench_name("lp-inf-local", n, mode)];
      // The best peer among those that agreed at every state; when none did, the fastest, marked.
      double best = INFINITY, best_any = INFINITY;
      std::string who = "-", who_any = "-", rels;
      double best_pivots = std::nan(""), best_any_pivots = std::nan("");
      for (const auto& [kind, name] : kSolvers) {
        if (kind == Kind::lp) continue;
        const Check& ck = checks()[bench_name(name, n, mode)];
        char buf[96];
        std::snprintf(buf, sizeof buf, " %s %.1e%s %d/%d", name.c_str(), ck.worst_rel, ck.disagreements ? "!" : "",
                      ck.disagreements, ck.settled);
        rels += buf;
        disagreements += ck.disagreements;
        settled += ck.settled;
        const double t = per_solve_us(name);
        if (t < best_any) {
          best_any = t;
          who_any = name + "!";
          best_any_pivots = ck.pivots;
        }
        if (ck.disagreements) {
          agree = false;
          continue;
        }
        if (t < best) {
          best = t;
          who = name;
          best_pivots = ck.pivots;
        }
      }
      if (!std::isfinite(best)) {
        best = best_any;
        who = who_any;
        best_pivots = best_any_pivots;
      }
      if (lpc.disagreements) agree = false;
      timed_states += static_cast<int>(solves);
      certified += lpc.settled;
      char cert[48];
      std::snprintf(cert, sizeof cert, "%d/%zu %.0e", lpc.settled, solves, lpc.worst_gap);
      const double ratio = lp / best;
      const bool warm = mode != Mode::cold;
      if (!(ratio <= (warm ? 0.2 : 0.3))) (warm ? warm_ok : cold_ok) = false;
      if (n == 7 && mode == Mode::warm_lp) pivots7 = lpc.pivots;
      std::printf("  %3d %8s %12.3f %12.3f %12s %6.3f %9.3f %9.3f %16s %s\n", n, mode_name.c_str(), lp, best,
                  who.c_str(), ratio, lpc.pivots, best_pivots, cert, rels.c_str());
    }
  std::printf(
      "  goals: cold <= 0.3x %s, warm <= 0.2x %s, warm-lp pivots a solve at n = 7: %.3f <= 0.3 %s; agreement %s\n",
      cold_ok ? "met" : "MISSED", warm_ok ? "met" : "MISSED", pivots7, pivots7 <= 0.3 ? "met" : "MISSED",
      agree ? "at every state" : "FAILED (see above)");
  std::printf(
      "  lp-inf-local's t certified optimal at %d of %d states timed; of the peers' %d disagreements with it, %d are\n"
      "  at a certified t with the peer above it or failed\n",
      certified, timed_states, disagreements, settled);
}

}  // namespace rrb::lp_peers
