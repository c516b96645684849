// ipopt-inf-global and ipopt-l2-global: the whole-path torque minimisations (docs/methods.md,
// "Infinity-norm formulations", "Whole path") by direct transcription, solved by Ipopt through its
// adapter. ipopt-inf-global minimises the peak:
//   min s  s.t.  q_0 = q0, q_dot(0) = qd0,  f(q_k) = X_des(t_k) at every node,
//                -s |tau_min_i| <= tau_{k,i} <= s tau_max_i,  tau_k = M(q_k) qdd_k + h(q_k, qd_k);
// ipopt-l2-global the sum over the torque points of |tau'_k|^2 under the same constraints (the
// whole-path counterpart of hs-min-torque; its old spelling, ipopt-inf-global:objective=sum-squares,
// is still accepted). The grid, the difference scheme (second order everywhere, one-sided at the
// ends and at path breakpoints, which are always nodes) and the derivatives are in transcription.hpp.
// The Hessian is Ipopt's L-BFGS or exact (second-order dual numbers), option hessian; by default
// (auto) L-BFGS, and where it has not converged to tol within lbfgs_iterations (not converged, or
// only to Ipopt's acceptable level), the exact Hessian from L-BFGS's last iterate, and from the
// original start too if that does poorly (of two answers the one in hand is kept unless the other
// is ok and lower by more than 1e-8 relative: so an acceptable L-BFGS answer stands only where the
// exact Hessian's is not ok or higher), on a planar chain or a spatial arm (position task, m = 3,
// or pose task, m = 6: the tip point's 3 rows and 3 orientation rows, transcription_model.hpp).
// Why, and how the two compare: docs/performance-inf-global.md. The optimum
// bounds the peak |tau'| (or the integral of |tau'|^2) any exactly tracking method can reach on the
// path, at this discretisation (torques are constrained at the nodes only, with O(h^2) difference
// errors).
//
// Initialisation: a local method's rollout (option init) interpolated at the nodes by cubic Hermite
// interpolation of its (q, q_dot) and projected onto the path (the tip point, 2 or 3 coordinates;
// on a pose task the tip pose, by Gauss-Newton on the transcription's residual:
// solvers/kernels/whole_path_init.hpp); if that rollout fails, hs-pinv's; if that fails too, q0
// carried along the path node by node (minimum-norm Gauss-Newton steps). init=auto (issue #15)
// rolls out every candidate (kAutoCandidates) and takes the one whose positions, so sampled, have
// the lowest peak |tau'| on the grid among those that finished ok with every joint in range; if
// none did, the old default (hs-min-torque-range on a planar chain, hs-pinv on an arm), then
// hs-pinv, whichever finished; the event init_auto records every candidate and the choice, the
// counter init the choice. If the solve from that start does not converge, it is run once more
// from the next candidate in range (event init_retry; the counter init then names it). The
// initial s is the peak |tau'| of the initial positions under the
// transcription's own scheme.
//
// Pose task: the orientation residual 1/2 vee(E - E^T) is sin(angle) times the axis, so it also
// vanishes at an angle of pi. The solve starts on the right branch (every node projected to within
// 1e-6 rad of R_des) and stays there in practice, since the constraint is then far from that root;
// a returned ok optimum with a node more than pi/2 off the desired orientation (the angle of
// rotation_angle_between, independent of the residual: about |r_o| on the right branch, about
// pi - |r_o| on the wrong one) is reported as a solver_error all the same.
//
// Mesh check (option mesh_check, on by default): after an ok solve at N intervals, a second solve at
// 2N started from the first's trajectory; the change of the minimised measure (the peak, absolute;
// the integral of |tau'|^2, relative) is the counter mesh_check, passed when at most 1e-3. The
// answer is the solve at N either way. The check also measures N's answer on the 2N grid
// (value_N_on_2N: its node positions interpolated at the 2N nodes, refine_nodes, and differenced
// by the same scheme), and a failed check names its cause: coarse_grid where that motion already
// moves the measure the same way, by at least half the change (the coarse differences hide how
// the motion moves between and at its nodes), moved_optimum where it does not (the 2N solve went
// to another optimum), fine_solve_failed where the 2N solve did not end ok.
//
// The run's stop flag and time limit (PathContext) are checked between these stages and at every
// Ipopt iteration, so an interrupt or the limit ends the solve one iteration later.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "problems/load_measures.hpp"
#include "solvers/backends/ipopt_adapter.hpp"
#include "solvers/backends/ipopt_options.hpp"
#include "solvers/kernels/transcription.hpp"
#include "solvers/kernels/whole_path_init.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

enum class HessianKind { automatic, lbfgs, exact };
const ChoiceTable<PathObjective> kObjectives{{"peak", PathObjective::peak},
                                             {"sum-squares", PathObjective::sum_squares}};
const ChoiceTable<HessianKind> kHessians{
    {"auto", HessianKind::automatic}, {"lbfgs", HessianKind::lbfgs}, {"exact", HessianKind::exact}};

// The options both methods share. tol, max_iter and linear_solver: IpoptOptions (defaults 1e-8,
// 3000, mumps).
struct WholePathOptions : IpoptOptions {
  WholePathOptions() : IpoptOptions{1e-8, 3000} {}
  int nodes = 0;                                 // N: intervals of the grid (N + 1 nodes); 0: from the duration
  std::string init = "auto";                     // local method whose rollout starts the solve ("none": q0)
  double max_cpu_time = 600.0;                   // s, Ipopt max_cpu_time
  int print_level = 0;                           // Ipopt print_level (0: silent)
  HessianKind hessian = HessianKind::automatic;  // auto: lbfgs, then exact if it did not converge
  int lbfgs_iterations = 500;                    // auto: the L-BFGS solve's iteration cap
  bool mesh_check = true;                        // solve again at 2N from the answer, and compare

  template <class O>
  static void declare_shared(OptionBinder<O>& b) {
    b.integer("nodes", static_cast<int O::*>(&WholePathOptions::nodes),
              "intervals N of the grid (N + 1 nodes, every path breakpoint one of them, at least 3 per path "
              "piece); 0: from the path's duration, max(100, ceil(duration / 20 ms))",
              0, 100000);
    b.choice("init", static_cast<std::string O::*>(&WholePathOptions::init),
             "local method whose rollout initialises the solve (falls back to hs-pinv, then to q0 carried "
             "along the path); none: q0 carried along the path; auto: of the local methods listed here but "
             "ipopt-inf-local, the one that finishes ok within the joint ranges with the lowest peak |tau'| on "
             "the grid (none such: hs-min-torque-range on a planar chain, hs-pinv on an arm)",
             {"auto", "hs-min-torque-range", "hs-pinv", "hs-inertia-pinv", "hs-min-torque", "ipopt-inf-local", "tma",
              "none"});
    declare_ipopt_options(b, "Ipopt iteration cap", 1000000);
    b.real("max_cpu_time", static_cast<double O::*>(&WholePathOptions::max_cpu_time), "Ipopt CPU-time limit in seconds",
           Range::positive());
    b.integer("print_level", static_cast<int O::*>(&WholePathOptions::print_level), "Ipopt print_level (0: silent)", 0,
              12);
    b.choice("hessian", static_cast<HessianKind O::*>(&WholePathOptions::hessian),
             "Hessian of the Lagrangian: lbfgs (Ipopt's limited-memory quasi-Newton), exact (second derivatives "
             "by forward-over-forward differentiation), or auto: lbfgs, and when it has not converged within "
             "lbfgs_iterations, exact from its last iterate",
             kHessians);
    b.integer("lbfgs_iterations", static_cast<int O::*>(&WholePathOptions::lbfgs_iterations),
              "hessian=auto: the iteration cap of the L-BFGS solve before the exact Hessian takes over", 1, 1000000);
    b.boolean("mesh_check", static_cast<bool O::*>(&WholePathOptions::mesh_check),
              "after an ok solve, solve again at twice the intervals from its answer and record the change of "
              "the minimised measure (counter mesh_check; passed when within 1e-3, relative for the 2-norm)");
  }
};

struct IpoptInfGlobalOptions : WholePathOptions {
  PathObjective objective = PathObjective::peak;  // peak: max |tau'| (epigraph); sum-squares: ipopt-l2-global's

  static void declare(OptionBinder<IpoptInfGlobalOptions>& b) {
    declare_shared(b);
    b.choice("objective", &IpoptInfGlobalOptions::objective,
             "peak: minimise max |tau'| over the nodes; sum-squares: the old spelling of ipopt-l2-global (the "
             "sum over nodes of |tau'|^2)",
             kObjectives);
  }
};

struct IpoptL2GlobalOptions : WholePathOptions {
  static void declare(OptionBinder<IpoptL2GlobalOptions>& b) { declare_shared(b); }
};

// Beyond this angle (rad) from R_des a node's small orientation residual is sin's wrong root.
constexpr double kWrongBranchAngle = 1.5707963267948966;  // pi / 2

// init=auto's candidates: the init choices but ipopt-inf-local, whose rollout alone costs more than
// most solves (8 ms a step on the Panda, results/).
const char* const kAutoCandidates[] = {"hs-min-torque-range", "hs-pinv", "hs-inertia-pinv", "hs-min-torque", "tma"};

// The solve both methods share: transcribe, initialise, hand to Ipopt, and read the result back.
class WholePathIpopt {
 public:
  WholePathIpopt(const WholePathOptions& o, PathObjective objective, const char* name)
      : options_(o), objective_(objective), name_(name) {}

  // The solve at the options' grid, then (mesh_check) again at twice the intervals from its answer.
  PathResult solve(const Problem& p, const PathContext& context) const {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    PathResult res = solve_from(p, context, nullptr);
    if (!options_.mesh_check || res.status != Status::ok || res.trajectory.t.size() < 2) return res;
    if (context.stop && context.stop->load()) return res;
    PathContext fine_context = context;
    if (context.time_limit_s > 0.0) {
      fine_context.time_limit_s = context.time_limit_s - std::chrono::duration<double>(Clock::now() - start).count();
      if (fine_context.time_limit_s <= 0.0) return res;
    }
    WholePathOptions twice = options_;
    twice.nodes = 2 * res.counters.at("intervals").get<int>();
    // The Hessian that converged at N (auto's L-BFGS would spend its iterations again first).
    if (res.counters.at("hessian") == "exact") twice.hessian = HessianKind::exact;
    const WholePathIpopt fine_solver(twice, objective_, name_);
    // N's answer measured on the 2N grid: what the finer grid sees of the same motion, before it
    // optimises.
    const double on_fine_grid = fine_solver.measure_on_grid(p, res.trajectory);
    const PathResult fine = fine_solver.solve_from(p, fine_context, &res.trajectory);
    nlohmann::json check = {{"intervals", twice.nodes}, {"status", std::string(to_string(fine.status))}};
    // The 2N solve's own events (its Hessian fallback, if any), so that its path can be read back.
    nlohmann::json fine_events = nlohmann::json::array();
    for (const Event& e : fine.events) fine_events.push_back({{"type", e.type}, {"data", e.data}});
    check["events"] = fine_events;
    const double coarse_value = measure(p, res.trajectory);
    check["value"] = coarse_value;
    if (std::isfinite(on_fine_grid)) check["value_N_on_2N"] = on_fine_grid;
    if (fine.status == Status::ok) {
      const double fine_value = measure(p, fine.trajectory);
      const double change = difference(fine_value, coarse_value, coarse_value);
      check["value_2N"] = fine_value;
      check["change"] = change;
      check["passed"] = change <= kMeshTolerance;
      if (change > kMeshTolerance && std::isfinite(on_fine_grid)) {
        // Why: the answer's own motion, measured on the finer grid, already moves the same way by
        // at least half the change (the coarse differences hide it), or the change is not its
        // motion's (the 2N solve went to another optimum).
        const double seen = on_fine_grid - coarse_value, moved = fine_value - coarse_value;
        const bool explained = seen * moved > 0.0 && std::abs(seen) >= 0.5 * std::abs(moved);
        check["cause"] = explained ? "coarse_grid" : "moved_optimum";
      }
    } else {
      check["message"] = fine.message;
      check["passed"] = false;
      check["cause"] = "fine_solve_failed";
    }
    res.counters["mesh_check"] = check;
    res.events.push_back({0.0, "mesh_check", check});
    return res;
  }

 private:
  // The largest change of the minimised measure from N to 2N intervals that passes the mesh check.
  static constexpr double kMeshTolerance = 1e-3;
  // Two ok objectives closer than this (relative) are one answer: the one in hand is kept
  // (improves_on, ipopt_adapter.hpp).
  static constexpr double kSameObjective = 1e-8;

  // The change from `from` to `to` of the minimised measure: absolute for the peak (it is
  // normalised), relative to `scale` for the integral of |tau'|^2.
  double difference(double to, double from, double scale) const {
    return objective_ == PathObjective::peak ? std::abs(to - from) : std::abs(to - from) / scale;
  }

  // The measure of a whole-path answer's motion on this solver's grid: its node positions
  // interpolated at this grid's nodes and put on the path (refine_nodes), velocities,
  // accelerations and torques from the transcription's scheme. NaN where the grid cannot be built
  // or the interpolation fails.
  double measure_on_grid(const Problem& p, const Trajectory& t) const {
    try {
      const Transcription grid(p, options_.nodes, objective_);
      return measure(p, grid.trajectory(grid.pack(refine_nodes(p, t.t, t.q, grid.times()))));
    } catch (const std::exception&) {
      return std::numeric_limits<double>::quiet_NaN();
    }
  }

  // What the method minimises, on a trajectory: max |tau'| over its points, or the integral of
  // |tau'|^2 over time by the trapezoidal rule (the runner's measures).
  double measure(const Problem& p, const Trajectory& t) const {
    VectorXd tn(p.robot.dof());
    double peak = 0.0, integral = 0.0, last = 0.0;
    for (std::size_t k = 0; k < t.t.size(); ++k) {
      normalised_torque(p.robot, t.tau.col(static_cast<Eigen::Index>(k)), tn);
      peak = std::max(peak, tn.cwiseAbs().maxCoeff());
      const double sq = tn.squaredNorm();
      if (k > 0) integral += 0.5 * (t.t[k] - t.t[k - 1]) * (sq + last);
      last = sq;
    }
    return objective_ == PathObjective::peak ? peak : integral;
  }

  // One solve at the options' grid, from `start` (a trajectory to interpolate) when given, else
  // from the init method's rollout.
  PathResult solve_from(const Problem& p, const PathContext& context, const Trajectory* start_from) const {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    PathResult res;
    // Between the stages of the set-up, and at every Ipopt iteration: the run's stop and limit.
    const auto stopped = [&] { return context.stop && context.stop->load(); };
    const auto left_s = [&] {  // of the time limit; > 0 (0 would mean none)
      return std::max(1e-9, context.time_limit_s - std::chrono::duration<double>(Clock::now() - start).count());
    };
    const auto out_of_time = [&] { return context.time_limit_s > 0.0 && left_s() <= 1e-9; };
    const auto stop_early = [&](const std::string& stage) {
      if (stopped()) {
        res.status = Status::solver_error;
        res.message = "interrupted " + stage;
      } else {
        res.status = Status::time_limit;
        res.message = "the time limit of " + format_number(context.time_limit_s) + " s was reached " + stage;
      }
      return res;
    };
    // The transcription, with the exact Hessian's structure only when a solve will use it.
    const auto transcribe = [&](bool exact) {
      std::unique_ptr<Transcription> t;
      try {
        t = std::make_unique<Transcription>(p, options_.nodes, objective_, exact);
      } catch (const std::exception& e) {
        res.status = Status::solver_error;
        res.message = std::string("transcription: ") + e.what();
      }
      return t;
    };
    std::unique_ptr<Transcription> tr = transcribe(options_.hessian == HessianKind::exact);
    if (!tr) return res;

    // Initial positions: the trajectory given, else the requested rollout (auto: the best candidate's),
    // then hs-pinv's, then q0 carried along the path.
    // auto's fallback: hs-min-torque-range's rollout on a planar chain; on the arms it leaves the
    // joint ranges and peaks far above hs-pinv's (docs/performance-inf-global.md, "The arms").
    const std::string fallback_init = p.robot.planar() ? "hs-min-torque-range" : "hs-pinv";
    const std::string init = options_.init != "auto" ? options_.init : fallback_init;
    const auto roll = [&](const std::string& spec) {
      try {
        return context.rollout_local(spec);
      } catch (const std::exception&) {  // e.g. a method this build does not register
        return Trajectory{};
      }
    };
    std::string used = "none";
    Trajectory guess;
    // auto: the finished candidates, and those in range by their peak on this grid, lowest first.
    std::map<std::string, Trajectory> finished;
    std::vector<std::pair<double, std::string>> ranked;
    if (start_from) {
      guess = *start_from;
      used = "the solve at " + std::to_string((guess.t.size() - 1)) + " intervals";
    } else if (options_.init == "auto" && context.rollout_local) {
      nlohmann::json tried = nlohmann::json::array();
      double best = std::numeric_limits<double>::infinity();
      for (const char* spec : kAutoCandidates) {
        if (stopped() || out_of_time()) break;
        Trajectory t = roll(spec);
        nlohmann::json c = {{"method", spec}, {"finished", t.t.size() >= 2}};
        if (t.t.size() >= 2) {
          // Scored where the solve starts: its positions sampled onto this grid (a rollout's own
          // peak misleads for non-smooth self-motion, which the grid's differences amplify).
          const bool in_range = within_ranges(p.robot, t);
          const double pk = tr->peak(tr->pack(sample_rollout(p, t, tr->times())));
          c["in_range"] = in_range;
          c["peak"] = pk;
          if (in_range && pk < best) {
            best = pk;
            used = spec;
          }
          if (in_range) ranked.emplace_back(pk, spec);
          finished.emplace(spec, std::move(t));
        }
        tried.push_back(c);
      }
      bool fell_back = false;
      if (used == "none")
        for (const std::string& spec : {fallback_init, std::string("hs-pinv")})
          if (finished.count(spec)) {
            used = spec;
            fell_back = true;
            break;
          }
      std::sort(ranked.begin(), ranked.end());
      if (used != "none") guess = finished.at(used);
      res.events.push_back({0.0, "init_auto", {{"candidates", tried}, {"used", used}, {"fallback", fell_back}}});
    } else if (init != "none" && context.rollout_local) {
      std::vector<std::string> specs{init};
      if (init != "hs-pinv") specs.push_back("hs-pinv");
      for (const std::string& spec : specs) {
        guess = roll(spec);
        if (guess.t.size() >= 2) {
          used = spec;
          break;
        }
      }
      if (used != init) res.events.push_back({0.0, "init_fallback", {{"requested", init}, {"used", used}}});
    }
    if (stopped() || out_of_time()) return stop_early("while initialising");
    const MatrixXd q_init = guess.t.size() >= 2 ? sample_rollout(p, guess, tr->times()) : carry_start(p, tr->times());

    VectorXd x0 = tr->pack(q_init);
    double initial_peak = tr->peak(x0);
    IpoptSettings st = ipopt_settings(options_);
    st.max_cpu_time = options_.max_cpu_time;
    st.print_level = options_.print_level;
    // Ipopt picks the adaptive barrier update with L-BFGS and the monotone one with an exact Hessian;
    // the exact Hessian needs the adaptive one too (docs/performance-inf-global.md), so it is set
    // explicitly: the L-BFGS default is unchanged.
    st.mu_strategy = "adaptive";
    if (stopped() || out_of_time()) return stop_early("before the solve");
    st.stop = context.stop;
    const auto solve_with = [&](const Transcription& t, int max_iter) {
      NlpProblem q = t.nlp();
      q.x0 = x0;
      st.max_iter = max_iter;
      if (context.time_limit_s > 0.0) st.max_wall_time = left_s();
      IpoptSolver solver(st);
      return solver.solve(q);
    };
    // Whether the solve may go on after an outcome: not at the time limit, after an interrupt or at
    // the run's stop.
    const auto may_go_on = [&](const IpoptOutcome& o) {
      return o.status != Status::time_limit && !o.interrupted && !stopped() && !out_of_time();
    };
    std::string hessian_used = options_.hessian == HessianKind::exact ? "exact" : "lbfgs";
    // auto caps L-BFGS at lbfgs_iterations before the exact Hessian takes over.
    const int first_cap = options_.hessian == HessianKind::automatic
                              ? std::min(options_.max_iter, options_.lbfgs_iterations)
                              : options_.max_iter;
    IpoptOutcome out = solve_with(*tr, first_cap);
    int iterations = out.iterations;
    // auto: L-BFGS did not converge within its share of iterations, or stopped at Ipopt's acceptable
    // level only: the exact Hessian from L-BFGS's last iterate, which converges (or polishes an
    // acceptable answer to tol). A backend failure, the time limit or an interrupt end the solve as
    // they are.
    const bool fallback_wanted =
        options_.hessian == HessianKind::automatic && (out.status != Status::ok || out.acceptable) && may_go_on(out);
    if (fallback_wanted) {
      res.events.push_back({0.0,
                            "hessian_fallback",
                            {{"lbfgs_status", std::string(to_string(out.status))},
                             {"lbfgs_message", out.message},
                             {"lbfgs_iterations", out.iterations},
                             {"lbfgs_objective", out.objective}}});
      std::unique_ptr<Transcription> exact = transcribe(true);
      if (!exact) return res;
      IpoptOutcome lbfgs_out = std::move(out);
      std::unique_ptr<Transcription> lbfgs_tr = std::move(tr);
      tr = std::move(exact);
      // From L-BFGS's last iterate first: from the original start the exact Hessian can wander to a
      // far worse stationary point (chain-8-gravity's sum of squares at N = 150: 705144 from the
      // start, 91.97 from the iterate, where L-BFGS alone reaches 92.25 in 1425 iterations). From
      // the iterate it can too (chain-4-gravity's peak at N = 200, from the N = 100 optimum: 7244
      // against 0.7088 from the start), so a solve that is not ok or ends more than 1 % above
      // L-BFGS's last objective is followed by one from the original start, and the lower ok answer
      // is kept.
      const VectorXd start_x = x0;
      const bool have_iterate = lbfgs_out.x.size() == x0.size() && lbfgs_out.x.allFinite();
      if (have_iterate) x0 = lbfgs_out.x;
      out = solve_with(*tr, options_.max_iter);
      iterations += out.iterations;
      hessian_used = "exact";
      const bool poor = out.status != Status::ok || !(out.objective <= 1.01 * lbfgs_out.objective + 1e-12);
      if (have_iterate && poor && may_go_on(out)) {
        x0 = start_x;
        IpoptOutcome again = solve_with(*tr, options_.max_iter);
        iterations += again.iterations;
        const bool better = improves_on(again, out, kSameObjective);
        res.events.push_back({0.0,
                              "hessian_fallback_restart",
                              {{"from_iterate_status", std::string(to_string(out.status))},
                               {"from_iterate_objective", out.objective},
                               {"from_start_status", std::string(to_string(again.status))},
                               {"from_start_objective", again.objective},
                               {"from_start_iterations", again.iterations},
                               {"kept", better ? "from_start" : "from_iterate"}}});
        if (better) out = std::move(again);
      }
      // An acceptable-level L-BFGS answer stands where the exact Hessian does no better (not ok, or
      // higher beyond kSameObjective).
      if (improves_on(lbfgs_out, out, kSameObjective)) {
        res.events.push_back({0.0,
                              "hessian_fallback_discarded",
                              {{"exact_status", std::string(to_string(out.status))},
                               {"exact_message", out.message},
                               {"exact_iterations", out.iterations},
                               {"exact_objective", out.objective}}});
        out = std::move(lbfgs_out);
        tr = std::move(lbfgs_tr);
        hessian_used = "lbfgs";
      }
    }

    // auto: the solve from the best start did not converge (the time limit and an interrupt end it as
    // they are): once more from the next candidate in range, as a lower starting peak is no promise
    // of convergence (on iiwa-line L-BFGS stalls from hs-inertia-pinv's start and converges
    // from hs-pinv's).
    if (options_.init == "auto" && !start_from && ranked.size() >= 2 && out.status != Status::ok && may_go_on(out)) {
      const std::string next = ranked[1].second;
      res.events.push_back({0.0,
                            "init_retry",
                            {{"from", used},
                             {"status", std::string(to_string(out.status))},
                             {"message", out.message},
                             {"iterations", out.iterations},
                             {"to", next}}});
      x0 = tr->pack(sample_rollout(p, finished.at(next), tr->times()));
      initial_peak = tr->peak(x0);
      used = next;
      out = solve_with(*tr, options_.max_iter);
      iterations += out.iterations;
    }

    res.status = out.status;
    res.message = "Ipopt: " + out.message;
    if (out.status == Status::time_limit && context.time_limit_s > 0.0)  // Ipopt had what was left of it
      res.message = "the time limit of " + format_number(context.time_limit_s) + " s was reached in the solve (" +
                    res.message + ")";
    const bool have_x = out.x.size() == tr->num_variables() && out.x.allFinite();
    if (have_x)
      res.trajectory = tr->trajectory(out.x);
    else if (res.status == Status::ok)
      res.status = Status::solver_error;
    res.counters = {{"ipopt_iterations", iterations},       {"constraint_violation", out.constraint_violation},
                    {"objective", out.objective},           {"nodes", tr->intervals() + 1},
                    {"intervals", tr->intervals()},         {"variables", tr->num_variables()},
                    {"constraints", tr->num_constraints()}, {"init", used},
                    {"initial_peak", initial_peak},         {"hessian", hessian_used}};
    if (have_x) {
      // Both sides of every breakpoint (the trajectory carries only the right-hand side).
      res.counters["peak_all_points"] = tr->peak(out.x);
      res.counters["node_path_error_max"] = tr->max_path_error(out.x);
      if (p.task == TaskKind::pose) {
        const double angle = tr->max_orientation_error(out.x);
        res.counters["node_orientation_error_max"] = angle;
        // The wrong root of sin(angle) (header): converged, but not onto the path's orientation.
        if (res.status == Status::ok && !(angle <= kWrongBranchAngle)) {
          res.status = Status::solver_error;
          res.message += "; but a node's orientation is " + format_number(angle) +
                         " rad off the path's (the orientation residual also vanishes at an angle of pi)";
        }
      }
    }
    return res;
  }

  WholePathOptions options_;
  PathObjective objective_;
  const char* name_;
};

class IpoptInfGlobal final : public PathMethod {
 public:
  using Options = IpoptInfGlobalOptions;
  static constexpr MethodFamily kFamily = MethodFamily::optimisation;
  explicit IpoptInfGlobal(const Options& o) : solver_(o, o.objective, "ipopt-inf-global") {}
  PathResult solve(const Problem& p, const PathContext& context) override { return solver_.solve(p, context); }

 private:
  WholePathIpopt solver_;
};

class IpoptL2Global final : public PathMethod {
 public:
  using Options = IpoptL2GlobalOptions;
  static constexpr MethodFamily kFamily = MethodFamily::optimisation;
  explicit IpoptL2Global(const Options& o) : solver_(o, PathObjective::sum_squares, "ipopt-l2-global") {}
  PathResult solve(const Problem& p, const PathContext& context) override { return solver_.solve(p, context); }

 private:
  WholePathIpopt solver_;
};

}  // namespace

RRB_REGISTER_PATH_METHOD(IpoptInfGlobal, "ipopt-inf-global",
                         "Whole-path infinity-norm torque minimisation (the peak of |tau'| over the path) by direct "
                         "transcription (finite differences in q, exact tracking at the nodes), Ipopt");
RRB_REGISTER_PATH_METHOD(IpoptL2Global, "ipopt-l2-global",
                         "Whole-path 2-norm torque minimisation (the sum over the nodes of |tau'|^2, the whole-path "
                         "counterpart of hs-min-torque) by direct transcription, Ipopt");

}  // namespace rrb
