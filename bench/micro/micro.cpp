// Google Benchmark micro-benchmarks (issue #7): the model's pieces, one RK4 step of every registered
// local method, and a "floor" (what any method's stage must at least do: evaluate M, h, J and
// J_dot q_dot, and factorise one n x n matrix), on generated chains (problems/generate.hpp) and,
// for the steps and the floor, on the Panda's panda-line ("step/M/panda", "dyn/floor/panda").
//
// A step is what the rollout does in one step (bench/rollout.cpp) and times as the method's step:
// four stages, each evaluate_stage then the method's evaluate, begin_step before the first, with
// the stage states of classic RK4. It starts every iteration from the same state, so a stateful
// method keeps its mode: the state is a node of an hs-pinv rollout where the minimum-norm torques
// lie in TMA's default band (r = 0.23), so TMA plans there without a modification and stays in its
// band. Every change of mode logs an event; the events logged in the timed loop are reported (the
// counter "mode_changes": TMA re-plans at every step at n = 16 and 32, where eq. 7 is that
// ill-conditioned at this state, and the summary says so).
//
// Each method is timed twice: "step/M/n" with the model, as the rollout times a step, and
// "method/M/n", begin_step and the four evaluate calls alone on the stages' data evaluated
// beforehand. After the runs the main prints the pieces' CPU times, each method at n = 3 against the
// floor (per stage: step / (4 floor), the floor being one stage's least work) and the fitted
// exponent p of CPU time ~ n^p of each piece and method, then lp-inf-local against GLPK and CLP
// ("lp/...", bench/micro/lp_peers.cpp). Usual Google Benchmark flags apply
// (--benchmark_filter, --benchmark_repetitions: with repetitions the medians are used).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "bench/micro/lp_peers.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/generate.hpp"
#include "problems/io/problem_file.hpp"
#include "problems/load_measures.hpp"
#include "solvers/kernels/linalg.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

const std::vector<int> kSizes = {3, 4, 8, 16, 32};
// The Panda's case (panda-line, a position task), keyed apart from the chains' sizes.
constexpr int kPanda = -7;
constexpr double kPandaT = 1.0;  // s: its state is hs-pinv's node here, mid-path and in motion
constexpr double kBandR = 0.23;   // TMA's default band half-width
constexpr double kLatestT = 0.3;  // s, the state is the latest in-band node up to this time

// A generated problem and the state its benchmarks start from.
struct Case {
  Problem p;
  VectorXd q, qd, qdd;  // qdd: hs-pinv's acceleration there (for inverse dynamics)
  double t = 0.0, h = 0.0;
  int piece = 0;
};

const Case& case_for(int n) {
  static std::map<int, std::unique_ptr<Case>> cache;
  auto& c = cache[n];
  if (c) return *c;
  c = std::make_unique<Case>(
      Case{n == kPanda ? load_catalogue_problem("panda-line") : generate_chain(n), {}, {}, {}, 0.0, 0.0, 0});
  const Problem& p = c->p;
  RolloutOptions o;
  o.record_series = true;
  const RunRecord r = run_local(p, MethodSpec{"hs-pinv", "hs-pinv", {}}, o);
  Eigen::Index k = 0;
  for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(r.series.t.size()) - 1; ++j) {
    const double t = r.series.t[static_cast<std::size_t>(j)];
    if (n == kPanda) {  // the node nearest kPandaT
      if (t <= kPandaT) k = j;
      continue;
    }
    if (t > kLatestT) break;
    if (in_band(r.series.tau_norm.col(j), kBandR)) k = j;
  }
  const auto kk = static_cast<std::size_t>(k);
  c->q = r.series.q.col(k);
  c->qd = r.series.qd.col(k);
  c->qdd = r.series.qdd.col(k);
  c->t = r.series.t[kk];
  c->h = r.series.t[kk + 1] - c->t;
  c->piece = p.path->piece_at(c->t + 0.5 * c->h);
  return *c;
}

// ---- the model's pieces -----------------------------------------------------------------------

enum class Piece { J, Jdqd, M, h, inverse_dynamics, four_calls, stage, floor };
const std::vector<std::pair<Piece, std::string>> kPieces = {{Piece::J, "J"},
                                                            {Piece::Jdqd, "Jdot_qdot"},
                                                            {Piece::M, "M"},
                                                            {Piece::h, "h"},
                                                            {Piece::inverse_dynamics, "inverse_dynamics"},
                                                            {Piece::four_calls, "J_Jdqd_M_h_apart"},
                                                            {Piece::stage, "evaluate_stage"},
                                                            {Piece::floor, "floor"}};

// The Panda's floor: its one-pass stage (M, h, J, J_dot q_dot) and the Cholesky factor of M (the
// methods' Cholesky, solvers/kernels/linalg.hpp).
void bm_panda_floor(benchmark::State& state) {
  const Case& c = case_for(kPanda);
  RobotWorkspace ws(c.p.robot);
  StageData s(c.p);
  Cholesky llt(c.p.robot.dof());
  for (auto _ : state) {
    evaluate_stage(c.p, c.t, c.piece, c.q, c.qd, ws, s);
    llt.compute(s.M);
    benchmark::DoNotOptimize(llt.matrixLLT().data());
    benchmark::DoNotOptimize(s.h.data());
    benchmark::DoNotOptimize(s.J.data());
    benchmark::ClobberMemory();
  }
}

void bm_piece(benchmark::State& state, Piece piece, int n) {
  const Case& c = case_for(n);
  const PlanarChain& robot = *c.p.robot.planar();
  ChainWorkspace ws(robot);
  RobotWorkspace stage_ws(c.p.robot);
  StageData s(c.p);
  Matrix2Xd J(2, n);
  MatrixXd M(n, n);
  VectorXd h(n), tau(n);
  Vector2d x, a;
  Cholesky llt(n);
  for (auto _ : state) {
    switch (piece) {
      case Piece::J:
        jacobian(robot, c.q, ws, J, &x);
        benchmark::DoNotOptimize(J.data());
        break;
      case Piece::Jdqd:
        a = jacobian_dot_times_qd(robot, c.q, c.qd, ws);
        benchmark::DoNotOptimize(a);
        break;
      case Piece::M:
        mass_matrix(robot, c.q, ws, M);
        benchmark::DoNotOptimize(M.data());
        break;
      case Piece::h:
        bias_forces(robot, c.q, c.qd, ws, h);
        benchmark::DoNotOptimize(h.data());
        break;
      case Piece::inverse_dynamics:
        inverse_dynamics(robot, c.q, c.qd, c.qdd, ws, tau);
        benchmark::DoNotOptimize(tau.data());
        break;
      case Piece::four_calls:  // the stage's model part as four calls, each with its own kinematics
        jacobian(robot, c.q, ws, J, &x);
        a = jacobian_dot_times_qd(robot, c.q, c.qd, ws);
        mass_matrix(robot, c.q, ws, M);
        bias_forces(robot, c.q, c.qd, ws, h);
        benchmark::DoNotOptimize(M.data());
        benchmark::DoNotOptimize(h.data());
        benchmark::DoNotOptimize(J.data());
        benchmark::DoNotOptimize(a);
        break;
      case Piece::stage:
        evaluate_stage(c.p, c.t, c.piece, c.q, c.qd, stage_ws, s);
        benchmark::DoNotOptimize(s.M.data());
        break;
      case Piece::floor:
        planar_stage(robot, c.q, c.qd, ws, x, J, a, M, h);
        llt.compute(M);
        benchmark::DoNotOptimize(llt.matrixLLT().data());
        benchmark::DoNotOptimize(h.data());
        benchmark::DoNotOptimize(J.data());
        benchmark::DoNotOptimize(a);
        break;
    }
    benchmark::ClobberMemory();
  }
}

// ---- one step of a method ---------------------------------------------------------------------

class Stepper {
 public:
  Stepper(const Case& c, LocalMethod& m)
      : c_(c),
        m_(m),
        ws_(c.p.robot),
        s_(c.p),
        stages_{StageData(c.p), StageData(c.p), StageData(c.p), StageData(c.p)},
        a1_(dof()),
        a2_(dof()),
        a3_(dof()),
        a4_(dof()),
        tau_(dof()),
        tau_stage_(dof()),
        qs_(dof()),
        qds_(dof()) {}

  // One step as the rollout takes it, without advancing the state; with record, it keeps the four
  // stages' data for method_step(). Returns the first failure.
  StepResult step(bool record = false) {
    const double t0 = c_.t, h = c_.h;
    const int piece = c_.piece;
    evaluate_stage(c_.p, t0, piece, c_.q, c_.qd, ws_, s_);
    if (record) stages_[0] = s_;
    if (StepResult r = m_.begin_step(s_, events_); !r.ok()) return r;
    if (StepResult r = m_.evaluate(s_, a1_, tau_); !r.ok()) return r;
    qs_ = c_.q + 0.5 * h * c_.qd;
    qds_ = c_.qd + 0.5 * h * a1_;
    evaluate_stage(c_.p, t0 + 0.5 * h, piece, qs_, qds_, ws_, s_);
    if (record) stages_[1] = s_;
    if (StepResult r = m_.evaluate(s_, a2_, tau_stage_); !r.ok()) return r;
    qs_ = c_.q + 0.5 * h * qds_;
    qds_ = c_.qd + 0.5 * h * a2_;
    evaluate_stage(c_.p, t0 + 0.5 * h, piece, qs_, qds_, ws_, s_);
    if (record) stages_[2] = s_;
    if (StepResult r = m_.evaluate(s_, a3_, tau_stage_); !r.ok()) return r;
    qs_ = c_.q + h * qds_;
    qds_ = c_.qd + h * a3_;
    evaluate_stage(c_.p, t0 + h, piece, qs_, qds_, ws_, s_);
    if (record) stages_[3] = s_;
    return m_.evaluate(s_, a4_, tau_stage_);
  }
  // The method's own part of the step: begin_step and the four evaluate calls on the recorded stages.
  StepResult method_step() {
    if (StepResult r = m_.begin_step(stages_[0], events_); !r.ok()) return r;
    if (StepResult r = m_.evaluate(stages_[0], a1_, tau_); !r.ok()) return r;
    if (StepResult r = m_.evaluate(stages_[1], a2_, tau_stage_); !r.ok()) return r;
    if (StepResult r = m_.evaluate(stages_[2], a3_, tau_stage_); !r.ok()) return r;
    return m_.evaluate(stages_[3], a4_, tau_stage_);
  }
  const VectorXd& tau() const { return tau_; }
  std::size_t events() const { return events_.size(); }

 private:
  int dof() const { return c_.p.robot.dof(); }
  const Case& c_;
  LocalMethod& m_;
  RobotWorkspace ws_;
  StageData s_;
  std::array<StageData, 4> stages_;
  EventLog events_;
  VectorXd a1_, a2_, a3_, a4_, tau_, tau_stage_, qs_, qds_;
};

// with_model: the step as the rollout times it (evaluate_stage at every stage); otherwise the
// method's own part on the stages' data evaluated beforehand.
void bm_step(benchmark::State& state, const std::string& method, int n, bool with_model) {
  const Case& c = case_for(n);
  MadeMethod m = method_registry().make(method, {});
  m.method->reset(c.p);
  Stepper stepper(c, *m.method);
  // The first step plans (TMA) or sets a sign pattern (weighted-pinv): not timed.
  if (const StepResult r = stepper.step(true); !r.ok()) {
    state.SkipWithError((std::string(to_string(r.status)) + ": " + r.message).c_str());
    return;
  }
  const std::size_t events_before = stepper.events();
  StepResult last;
  for (auto _ : state) {
    last = with_model ? stepper.step() : stepper.method_step();
    benchmark::DoNotOptimize(stepper.tau().data());
    benchmark::ClobberMemory();
  }
  if (!last.ok()) {
    state.SkipWithError((std::string(to_string(last.status)) + ": " + last.message).c_str());
    return;
  }
  // Every change of mode (a TMA modification, plan or re-plan, a sign change) logs an event.
  state.counters["mode_changes"] = static_cast<double>(stepper.events() - events_before);
  if (const nlohmann::json k = m.method->counters(); k.contains("modifications"))
    state.counters["modifications"] = k["modifications"].get<double>();
}

// ---- reporting --------------------------------------------------------------------------------

struct Key {
  std::string group, item;  // "dyn", "step" or "method", and the piece or method
  int n = 0;
};

std::map<std::string, Key>& keys() {
  static std::map<std::string, Key> k;
  return k;
}

// Collects the CPU time per iteration (ns; the median aggregate when repetitions are asked for):
// on a shared machine it is far less disturbed than wall time. Passes everything on to the console.
class Collector final : public benchmark::ConsoleReporter {
 public:
  struct Result {
    double ns = std::nan("");
    bool median = false, error = false;
    double mode_changes = 0.0;
  };
  std::map<std::string, Result> results;  // by benchmark name

  void ReportRuns(const std::vector<Run>& runs) override {
    lp_peers::collect(runs);
    for (const Run& r : runs) {
      const std::string name = r.run_name.str();
      if (!keys().count(name)) continue;
      Result& res = results[name];
      if (r.error_occurred) {
        res.error = true;
        continue;
      }
      const bool is_median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type == Run::RT_Aggregate && !is_median) continue;
      if (res.median && !is_median) continue;
      res.ns = r.GetAdjustedCPUTime() * to_ns(r.time_unit);
      res.median = is_median;
      if (const auto it = r.counters.find("mode_changes"); it != r.counters.end())
        res.mode_changes = std::max(res.mode_changes, static_cast<double>(it->second));
    }
    ConsoleReporter::ReportRuns(runs);
  }

 private:
  static double to_ns(benchmark::TimeUnit u) {
    switch (u) {
      case benchmark::kNanosecond:
        return 1.0;
      case benchmark::kMicrosecond:
        return 1e3;
      case benchmark::kMillisecond:
        return 1e6;
      case benchmark::kSecond:
        return 1e9;
    }
    return 1.0;
  }
};

// Least-squares slope of log t against log n.
double exponent(const std::vector<std::pair<int, double>>& v) {
  if (v.size() < 2) return std::nan("");
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [n, t] : v) {
    const double x = std::log(n), y = std::log(t);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  const double k = static_cast<double>(v.size());
  return (k * sxy - sx * sy) / (k * sxx - sx * sx);
}

std::string full_name(const std::string& group, const std::string& item, int n) {
  return group + "/" + item + "/" + (n == kPanda ? std::string("panda") : std::to_string(n));
}

void print_summary(const Collector& col) {
  const auto result = [&](const std::string& group, const std::string& item, int n) {
    const auto it = col.results.find(full_name(group, item, n));
    return it == col.results.end() ? Collector::Result{} : it->second;
  };
  // CPU ns, NaN when missing or failed.
  const auto time = [&](const std::string& group, const std::string& item, int n) {
    const Collector::Result r = result(group, item, n);
    return r.error ? std::nan("") : r.ns;
  };
  const auto fits = [&](const std::string& group, const std::string& item) {
    std::vector<std::pair<int, double>> all, large;
    for (int n : kSizes)
      if (const double t = time(group, item, n); std::isfinite(t) && t > 0) {
        all.push_back({n, t});
        if (n >= 8) large.push_back({n, t});
      }
    return std::pair{exponent(all), exponent(large)};
  };
  // Sizes at which a method changed mode during its timed loop (its step then includes that work).
  const auto mode_note = [&](const std::string& group, const std::string& item) {
    std::string s;
    for (int n : kSizes)
      if (const auto r = result(group, item, n); r.mode_changes > 0) {
        if (!s.empty()) s += ',';
        s += std::to_string(n);
      }
    if (s.empty()) return s;
    std::string note = " [changed mode at n = ";
    note += s;
    note += ']';
    return note;
  };

  std::printf("\n== The model's pieces, CPU ns per call ==\n  %-18s", "n");
  for (int n : kSizes) std::printf(" %10d", n);
  std::printf("\n");
  for (const auto& [piece, name] : kPieces) {
    std::printf("  %-18s", name.c_str());
    for (int n : kSizes) std::printf(" %10.1f", time("dyn", name, n));
    std::printf("\n");
  }

  std::printf("\n== The stage's model part in one pass (evaluate_stage) against four calls (J, J_dot q_dot, M, h\n"
              "   each with its own kinematics), CPU ns per call and the ratio ==\n");
  for (int n : kSizes)
    std::printf("  n = %2d  one pass %8.1f  four calls %8.1f  ratio %5.2f\n", n, time("dyn", "evaluate_stage", n),
                time("dyn", "J_Jdqd_M_h_apart", n), time("dyn", "evaluate_stage", n) / time("dyn", "J_Jdqd_M_h_apart", n));

  const double floor3 = time("dyn", "floor", 3);
  std::printf(
      "\n== Methods at n = 3 against the floor (M, h, J, J_dot q_dot and the Cholesky factor of M: %.1f ns) ==\n",
      floor3);
  std::printf(
      "  A step is one RK4 step as the rollout times it: four stages, each evaluate_stage and the\n"
      "  method's evaluate (begin_step before the first). The floor is one stage's least work, so a\n"
      "  step is compared per stage: step / (4 floor), target <= 3 for hs-pinv, hs-min-torque,\n"
      "  weighted-pinv and tma (without a modification). \"method\" is begin_step and the four\n"
      "  evaluate calls alone, on the stages' data evaluated beforehand: the method's own part.\n");
  std::printf("  %-22s %12s %14s %12s %16s\n", "method", "step (ns)", "step/(4 floor)", "method (ns)",
              "method/(4 floor)");
  const std::vector<std::string> targeted = {"hs-pinv", "hs-min-torque", "weighted-pinv", "tma"};
  for (const auto& info : method_registry().list()) {
    if (info.kind != MethodKind::local) continue;
    const double t = time("step", info.name, 3), tm = time("method", info.name, 3);
    std::string note;
    if (result("step", info.name, 3).mode_changes > 0 || result("method", info.name, 3).mode_changes > 0)
      note += " [changed mode in the timed loop]";
    if (!std::isfinite(t / floor3))
      note += " (not run, or failed)";
    else if (std::find(targeted.begin(), targeted.end(), info.name) != targeted.end())
      note += t / (4 * floor3) <= 3.0 ? " target met" : " TARGET MISSED";
    std::printf("  %-22s %12.1f %14.2f %12.1f %16.2f%s\n", info.name.c_str(), t, t / (4 * floor3), tm,
                tm / (4 * floor3), note.c_str());
  }

  // The Panda on panda-line (position task, m = 3): the same comparison, and lp-inf-local in us.
  const double floor7 = time("dyn", "floor", kPanda);
  std::printf(
      "\n== Methods on the Panda (panda-line at t = %.1f s) against its floor (one-pass stage and the\n"
      "   Cholesky of M: %.1f ns); targets: closed-form methods <= 3 floors a stage, lp-inf-local <= 10 us ==\n",
      kPandaT, floor7);
  std::printf("  %-22s %12s %14s\n", "method", "step (ns)", "step/(4 floor)");
  const std::vector<std::string> closed_form = {"hs-pinv",       "hs-inertia-pinv", "hs-min-torque", "hs-min-torque-range",
                                                "nk-inv-inertia", "weighted-pinv",  "tma"};
  for (const auto& info : method_registry().list()) {
    if (info.kind != MethodKind::local) continue;
    const double t = time("step", info.name, kPanda);
    std::string note;
    if (result("step", info.name, kPanda).mode_changes > 0) note += " [changed mode in the timed loop]";
    if (!std::isfinite(t / floor7))
      note += " (not run, or failed)";
    else if (std::find(closed_form.begin(), closed_form.end(), info.name) != closed_form.end())
      note += t / (4 * floor7) <= 3.0 ? " target met" : " TARGET MISSED";
    else if (info.name == "lp-inf-local")
      note += t <= 10e3 ? " target met" : " TARGET MISSED";
    std::printf("  %-22s %12.1f %14.2f%s\n", info.name.c_str(), t, t / (4 * floor7), note.c_str());
  }

  std::printf("\n== Fitted exponent p of CPU time ~ n^p, over n = 3..32 and n = 8..32 ==\n");
  for (const auto& [piece, name] : kPieces) {
    const auto [all, large] = fits("dyn", name);
    std::printf("  %-28s %6.2f %6.2f\n", name.c_str(), all, large);
  }
  for (const std::string group : {"step", "method"})
    for (const auto& info : method_registry().list()) {
      if (info.kind != MethodKind::local) continue;
      const auto [all, large] = fits(group, info.name);
      std::printf("  %-28s %6.2f %6.2f%s\n", (group + " " + info.name).c_str(), all, large,
                  mode_note(group, info.name).c_str());
    }
}

void register_all() {
  for (const auto& [piece, name] : kPieces)
    for (int n : kSizes) {
      const std::string full = full_name("dyn", name, n);
      keys()[full] = {"dyn", name, n};
      const Piece pc = piece;
      benchmark::RegisterBenchmark(full.c_str(), [pc, n](benchmark::State& s) {
        bm_piece(s, pc, n);
      })->Unit(benchmark::kNanosecond);
    }
  {
    const std::string full = full_name("dyn", "floor", kPanda);
    keys()[full] = {"dyn", "floor", kPanda};
    benchmark::RegisterBenchmark(full.c_str(), bm_panda_floor)->Unit(benchmark::kNanosecond);
  }
  std::vector<int> step_cases = kSizes;
  step_cases.push_back(kPanda);
  for (const bool with_model : {true, false})
    for (const auto& info : method_registry().list()) {
      if (info.kind != MethodKind::local) continue;  // whole-path methods have no step
      for (int n : with_model ? step_cases : kSizes) {
        const std::string group = with_model ? "step" : "method";
        const std::string full = full_name(group, info.name, n);
        keys()[full] = {group, info.name, n};
        const std::string method = info.name;
        benchmark::RegisterBenchmark(full.c_str(), [method, n, with_model](benchmark::State& s) {
          bm_step(s, method, n, with_model);
        })->Unit(benchmark::kNanosecond);
      }
    }
}

}  // namespace
}  // namespace rrb

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  rrb::register_all();
  rrb::lp_peers::register_all();
  rrb::Collector collector;
  benchmark::RunSpecifiedBenchmarks(&collector);
  rrb::print_summary(collector);
  rrb::lp_peers::print_summary();
  benchmark::Shutdown();
  return 0;
}
