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

#include <glpk.h>

#include <coin/ClpSimplex.hpp>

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
constexpr double kPeerTol = 1e-12;  // the peers' primal and dual feasibility tolerances
constexpr int kRepetitions = 3;
// Pivots per solve: at n = 64 a cold start takes about n, more than the method's default cap.
constexpr const char* kLpMaxIterations = "1000";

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

// The LP's rows at a stage, dense: C x <= hi for the 2n inequalities, C x = lo = hi for the first 2.
struct Rows {
  MatrixXd C;
  VectorXd rhs;
  void set(const Problem& p, const StageData& s) {
    const int n = p.robot.dof();
    C.setZero(2 + 2 * n, n + 1);
    rhs.resize(2 + 2 * n);
    C.topLeftCorner(2, n) = s.J;
    rhs.head(2) = s.b;
    for (int i = 0; i < n; ++i) {
      const double up = p.robot.tau_max()[i], down = std::abs(p.robot.tau_min()[i]);
      C.row(2 + i).head(n) = s.M.row(i) / up;
      C(2 + i, n) = -1.0;
      rhs[2 + i] = -s.h[i] / up;
      C.row(2 + n + i).head(n) = -s.M.row(i) / down;
      C(2 + n + i, n) = -1.0;
      rhs[2 + n + i] = s.h[i] / down;
    }
  }
};

enum class Kind { lp, glpk_primal, glpk_dual, clp_primal, clp_dual };
const std::vector<std::pair<Kind, std::string>> kSolvers = {{Kind::lp, "lp-inf-local"},
                                                            {Kind::glpk_primal, "glpk-primal"},
                                                            {Kind::glpk_dual, "glpk-dual"},
                                                            {Kind::clp_primal, "clp-primal"},
                                                            {Kind::clp_dual, "clp-dual"}};

// One solver on one problem. solve(s, warm) returns the optimum t (NaN on failure); warm: from the
// previous solve's basis (if any since restart()).
class Solver {
 public:
  virtual ~Solver() = default;
  virtual double solve(const StageData& s, bool warm) = 0;
  virtual void restart() = 0;       // forget the previous basis: the next warm solve starts from scratch
  virtual long pivots() const = 0;  // since construction
};

class LpSolver final : public Solver {
 public:
  explicit LpSolver(const Problem& p) : p_(p), qdd_(p.robot.dof()), tau_(p.robot.dof()) {
    for (const char* w : {"true", "false"}) {
      MadeMethod& m = w[0] == 't' ? warm_ : cold_;
      m = method_registry().make("lp-inf-local", {{"warm_start", w}, {"max_iterations", kLpMaxIterations}});
      m.method->reset(p);
    }
  }
  double solve(const StageData& s, bool warm) override {
    LocalMethod& m = *(warm ? warm_ : cold_).method;
    if (!m.evaluate(s, qdd_, tau_).ok()) return std::nan("");
    double t = 0.0;
    for (Eigen::Index i = 0; i < tau_.size(); ++i)
      t = std::max(t, tau_[i] >= 0 ? tau_[i] / p_.robot.tau_max()[i] : -tau_[i] / std::abs(p_.robot.tau_min()[i]));
    return t;
  }
  void restart() override { warm_.method->reset(p_); }
  const VectorXd& last_qdd() const { return qdd_; }
  long pivots() const override {
    return warm_.method->counters()["iterations"].get<long>() + cold_.method->counters()["iterations"].get<long>();
  }

 private:
  const Problem& p_;
  MadeMethod warm_, cold_;
  VectorXd qdd_, tau_;
};

class GlpkSolver final : public Solver {
 public:
  GlpkSolver(const Problem& p, bool dual) : p_(p), n_(p.robot.dof()), lp_(glp_create_prob()) {
    glp_term_out(GLP_OFF);  // glp_scale_prob prints otherwise
    const int n = n_, rows = 2 + 2 * n;
    glp_set_obj_dir(lp_, GLP_MIN);
    glp_add_rows(lp_, rows);
    glp_add_cols(lp_, n + 1);
    for (int j = 1; j <= n + 1; ++j) glp_set_col_bnds(lp_, j, GLP_FR, 0.0, 0.0);
    glp_set_obj_coef(lp_, n + 1, 1.0);
    ind_.resize(static_cast<std::size_t>(n + 2));
    val_.resize(static_cast<std::size_t>(n + 2));
    for (int j = 1; j <= n + 1; ++j) ind_[static_cast<std::size_t>(j)] = j;
    glp_init_smcp(&parm_);
    parm_.msg_lev = GLP_MSG_OFF;
    parm_.presolve = GLP_OFF;
    parm_.meth = dual ? GLP_DUALP : GLP_PRIMAL;  // dual, and primal if the basis is not dual feasible
    parm_.tol_bnd = kPeerTol;
    parm_.tol_dj = kPeerTol;
    parm_.it_lim = 100000;  // bounds a stalled solve: reported as a failure (NaN) by the check
    parm_.tm_lim = 10000;   // ms
  }
  ~GlpkSolver() override { glp_delete_prob(lp_); }
  double solve(const StageData& s, bool warm) override {
    rows_.set(p_, s);
    const int n = n_;
    for (int i = 0; i < 2 + 2 * n; ++i) {
      for (int j = 0; j <= n; ++j) val_[static_cast<std::size_t>(j + 1)] = rows_.C(i, j);
      glp_set_mat_row(lp_, i + 1, n + 1, ind_.data(), val_.data());
      if (i < 2)
        glp_set_row_bnds(lp_, i + 1, GLP_FX, rows_.rhs[i], rows_.rhs[i]);
      else
        glp_set_row_bnds(lp_, i + 1, GLP_UP, 0.0, rows_.rhs[i]);
    }
    glp_scale_prob(lp_, GLP_SF_AUTO);  // without, it stops up to 2e-7 off at n >= 32
    if (!warm || fresh_) glp_std_basis(lp_);
    fresh_ = false;
    if (glp_simplex(lp_, &parm_) != 0 || glp_get_status(lp_) != GLP_OPT) return std::nan("");
    return glp_get_obj_val(lp_);
  }
  void restart() override { fresh_ = true; }
  long pivots() const override { return glp_get_it_cnt(lp_); }

 private:
  const Problem& p_;
  int n_;
  glp_prob* lp_;
  glp_smcp parm_;
  bool fresh_ = true;
  Rows rows_;
  std::vector<int> ind_;
  std::vector<double> val_;
};

class ClpSolver final : public Solver {
 public:
  ClpSolver(const Problem& p, bool dual) : p_(p), n_(p.robot.dof()), dual_(dual) {
    const int n = n_, rows = 2 + 2 * n;
    // Column-major structure: the q_ddot columns are dense, the t column has no entry in J's rows.
    for (int j = 0; j <= n; ++j) {
      start_.push_back(static_cast<CoinBigIndex>(index_.size()));
      for (int i = j < n ? 0 : 2; i < rows; ++i) index_.push_back(i);
    }
    start_.push_back(static_cast<CoinBigIndex>(index_.size()));
    value_.resize(index_.size());
    col_lo_.assign(static_cast<std::size_t>(n + 1), -COIN_DBL_MAX);
    col_hi_.assign(static_cast<std::size_t>(n + 1), COIN_DBL_MAX);
    obj_.assign(static_cast<std::size_t>(n + 1), 0.0);
    obj_[static_cast<std::size_t>(n)] = 1.0;
    row_lo_.assign(static_cast<std::size_t>(rows), -COIN_DBL_MAX);
    row_hi_.resize(static_cast<std::size_t>(rows));
    status_.resize(static_cast<std::size_t>(rows + n + 1));
  }
  double solve(const StageData& s, bool warm) override {
    rows_.set(p_, s);
    const int n = n_, rows = 2 + 2 * n;
    for (int j = 0; j <= n; ++j)
      for (CoinBigIndex k = start_[static_cast<std::size_t>(j)]; k < start_[static_cast<std::size_t>(j + 1)]; ++k)
        value_[static_cast<std::size_t>(k)] = rows_.C(index_[static_cast<std::size_t>(k)], j);
    for (int i = 0; i < rows; ++i) {
      row_hi_[static_cast<std::size_t>(i)] = rows_.rhs[i];
      row_lo_[static_cast<std::size_t>(i)] = i < 2 ? rows_.rhs[i] : -COIN_DBL_MAX;
    }
    const bool keep = warm && have_status_;
    if (keep) std::copy(model_.statusArray(), model_.statusArray() + status_.size(), status_.begin());
    model_.loadProblem(n + 1, rows, start_.data(), index_.data(), value_.data(), col_lo_.data(), col_hi_.data(),
                       obj_.data(), row_lo_.data(), row_hi_.data());
    if (keep) model_.copyinStatus(status_.data());
    model_.setLogLevel(0);
    model_.setPrimalTolerance(kPeerTol);
    model_.setDualTolerance(kPeerTol);
    // Without perturbation and scaling: with either it stops up to 1.5e-5 off at n >= 32.
    model_.setPerturbation(100);
    model_.scaling(0);
    if (dual_)
      model_.dual();
    else
      model_.primal();
    pivots_ += model_.numberIterations();
    have_status_ = model_.status() == 0;
    if (model_.status() != 0) return std::nan("");
    return model_.objectiveValue();
  }
  void restart() override { have_status_ = false; }
  long pivots() const override { return pivots_; }

 private:
  const Problem& p_;
  int n_;
  bool dual_;
  ClpSimplex model_;
  Rows rows_;
  std::vector<CoinBigIndex> start_;
  std::vector<int> index_;
  std::vector<double> value_, col_lo_, col_hi_, obj_, row_lo_, row_hi_;
  std::vector<unsigned char> status_;
  bool have_status_ = false;
  long pivots_ = 0;
};

std::unique_ptr<Solver> make_solver(Kind k, const Problem& p) {
  switch (k) {
    case Kind::lp:
      return std::make_unique<LpSolver>(p);
    case Kind::glpk_primal:
      return std::make_unique<GlpkSolver>(p, false);
    case Kind::glpk_dual:
      return std::make_unique<GlpkSolver>(p, true);
    case Kind::clp_primal:
      return std::make_unique<ClpSolver>(p, false);
    case Kind::clp_dual:
      return std::make_unique<ClpSolver>(p, true);
  }
  return nullptr;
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
        const LpCertificate cert =
            lp_duality_certificate(c.p.robot, states[k], static_cast<const LpSolver&>(*s).last_qdd());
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
