// ipopt-inf-global: the whole-path infinity-norm problem (docs/methods.md, "Infinity-norm formulations",
// "Whole path") by direct transcription, solved by Ipopt through its adapter:
//   min s  s.t.  q_0 = q0, q_dot(0) = qd0,  f(q_k) = X_des(t_k) at every node,
//                -s |tau_min_i| <= tau_{k,i} <= s tau_max_i,  tau_k = M(q_k) qdd_k + h(q_k, qd_k).
// The grid, the difference scheme (second order everywhere, one-sided at the ends and at path
// breakpoints, which are always nodes) and the derivatives are in transcription.hpp. The Hessian is
// Ipopt's L-BFGS by default, or exact (second-order dual numbers) with hessian=exact; how the two
// compare is measured in docs/performance-inf-global.md. The optimum bounds the peak |tau'| any
// exactly tracking method can reach on the path, at this discretisation (torques are constrained at
// the nodes only, with O(h^2) difference errors).
//
// Initialisation: a local method's rollout (option init) interpolated at the nodes by cubic Hermite
// interpolation of its (q, q_dot) and projected onto the path; if that rollout fails, hs-pinv's;
// if that fails too, q0 carried along the path node by node (minimum-norm Gauss-Newton steps). The
// initial s is the peak |tau'| of the initial positions under the transcription's own scheme.
//
// The run's stop flag and time limit (PathContext) are checked between these stages and at every
// Ipopt iteration, so an interrupt or the limit ends the solve one iteration later.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "problems/model/inverse_kinematics.hpp"
#include "solvers/backends/ipopt_adapter.hpp"
#include "solvers/backends/ipopt_options.hpp"
#include "solvers/kernels/transcription.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

enum class HessianKind { lbfgs, exact };
const ChoiceTable<PathObjective> kObjectives{{"peak", PathObjective::peak},
                                             {"sum-squares", PathObjective::sum_squares}};
const ChoiceTable<HessianKind> kHessians{{"lbfgs", HessianKind::lbfgs}, {"exact", HessianKind::exact}};

// tol, max_iter and linear_solver: IpoptOptions (defaults 1e-8, 3000, mumps).
struct IpoptInfGlobalOptions : IpoptOptions {
  IpoptInfGlobalOptions() : IpoptOptions{1e-8, 3000} {}
  int nodes = 100;                                // N: intervals of the grid (N + 1 nodes); 0: one per problem dt
  PathObjective objective = PathObjective::peak;  // peak: max |tau'| (epigraph); sum-squares: sum of |tau'|^2
  std::string init = "hs-min-torque-range";       // local method whose rollout starts the solve ("none": q0)
  double max_cpu_time = 600.0;                    // s, Ipopt max_cpu_time
  int print_level = 0;                            // Ipopt print_level (0: silent)
  HessianKind hessian = HessianKind::lbfgs;       // lbfgs: Ipopt's limited-memory approximation; exact

  static void declare(OptionBinder<IpoptInfGlobalOptions>& b) {
    b.integer("nodes", &IpoptInfGlobalOptions::nodes,
              "intervals N of the grid (N + 1 nodes, every path breakpoint one of them, at least 3 per path "
              "piece); 0: one interval per problem dt",
              0, 100000);
    b.choice("objective", &IpoptInfGlobalOptions::objective,
             "peak: minimise max |tau'| over the nodes; sum-squares: minimise the sum over nodes of |tau'|^2",
             kObjectives);
    b.choice("init", &IpoptInfGlobalOptions::init,
             "local method whose rollout initialises the solve (falls back to hs-pinv, then to q0 carried "
             "along the path); none: q0 carried along the path",
             {"hs-min-torque-range", "hs-pinv", "hs-inertia-pinv", "hs-min-torque", "ipopt-inf-local", "tma", "none"});
    declare_ipopt_options(b, "Ipopt iteration cap", 1000000);
    b.real("max_cpu_time", &IpoptInfGlobalOptions::max_cpu_time, "Ipopt CPU-time limit in seconds", Range::positive());
    b.integer("print_level", &IpoptInfGlobalOptions::print_level, "Ipopt print_level (0: silent)", 0, 12);
    b.choice("hessian", &IpoptInfGlobalOptions::hessian,
             "Hessian of the Lagrangian: lbfgs (Ipopt's limited-memory quasi-Newton) or exact (second "
             "derivatives by forward-over-forward differentiation)",
             kHessians);
  }
};

// Positions at the node times from a rollout: cubic Hermite interpolation of (q, q_dot) between the
// rollout's nodes (O(dt^4)), then projected onto the path.
MatrixXd sample(const Problem& p, const Trajectory& tr, const std::vector<double>& t) {
  const int n = p.robot.dof();
  const PlanarChain& chain = *p.robot.planar();
  ChainWorkspace ws(chain);
  MatrixXd q(n, static_cast<Eigen::Index>(t.size()));
  const auto& rt = tr.t;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const auto it = std::upper_bound(rt.begin(), rt.end(), t[k]);
    std::size_t b = static_cast<std::size_t>(it - rt.begin());
    b = std::clamp<std::size_t>(b, 1, rt.size() - 1);
    const std::size_t a = b - 1;
    const double H = rt[b] - rt[a];
    const double s = H > 0.0 ? std::clamp((t[k] - rt[a]) / H, 0.0, 1.0) : 0.0;
    const double s2 = s * s, s3 = s2 * s;
    const auto ca = static_cast<Eigen::Index>(a), cb = static_cast<Eigen::Index>(b);
    VectorXd qk = (2 * s3 - 3 * s2 + 1) * tr.q.col(ca) + (s3 - 2 * s2 + s) * H * tr.qd.col(ca) +
                  (-2 * s3 + 3 * s2) * tr.q.col(cb) + (s3 - s2) * H * tr.qd.col(cb);
    project_to_point(chain, p.path->eval(t[k]).x, qk, ws);
    q.col(static_cast<Eigen::Index>(k)) = qk;
  }
  q.col(0) = p.q0;
  return q;
}

// q0 carried along the path: each node's positions projected from the previous node's.
MatrixXd carried(const Problem& p, const std::vector<double>& t) {
  const PlanarChain& chain = *p.robot.planar();
  ChainWorkspace ws(chain);
  MatrixXd q(p.robot.dof(), static_cast<Eigen::Index>(t.size()));
  VectorXd qk = p.q0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k > 0) {
      VectorXd trial = qk;
      if (project_to_point(chain, p.path->eval(t[k]).x, trial, ws)) qk = trial;
    }
    q.col(static_cast<Eigen::Index>(k)) = qk;
  }
  return q;
}

class IpoptInfGlobal final : public PathMethod {
 public:
  using Options = IpoptInfGlobalOptions;
  static constexpr MethodFamily kFamily = MethodFamily::optimisation;
  explicit IpoptInfGlobal(const Options& o) : options_(o) {}

  PathResult solve(const Problem& p, const PathContext& context) override {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    PathResult res;
    if (!p.robot.planar()) {  // the transcription's derivatives are the planar model's
      res.status = Status::solver_error;
      res.message = "ipopt-inf-global runs on planar chains only (spatial arms are not transcribed yet)";
      return res;
    }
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
    std::unique_ptr<Transcription> tr;
    try {
      tr = std::make_unique<Transcription>(p, options_.nodes, options_.objective,
                                           options_.hessian == HessianKind::exact);
    } catch (const std::exception& e) {
      res.status = Status::solver_error;
      res.message = std::string("transcription: ") + e.what();
      return res;
    }

    // Initial positions: the requested rollout, then hs-pinv's, then q0 carried along the path.
    std::string used = "none";
    Trajectory guess;
    if (options_.init != "none" && context.rollout_local) {
      std::vector<std::string> specs{options_.init};
      if (options_.init != "hs-pinv") specs.push_back("hs-pinv");
      for (const std::string& spec : specs) {
        try {
          guess = context.rollout_local(spec);
        } catch (const std::exception&) {  // e.g. a method this build does not register
          guess = Trajectory{};
        }
        if (guess.t.size() >= 2) {
          used = spec;
          break;
        }
      }
      if (used != options_.init)
        res.events.push_back({0.0, "init_fallback", {{"requested", options_.init}, {"used", used}}});
    }
    if (stopped() || out_of_time()) return stop_early("while initialising");
    const MatrixXd q_init = guess.t.size() >= 2 ? sample(p, guess, tr->times()) : carried(p, tr->times());

    NlpProblem nlp = tr->nlp();
    nlp.x0 = tr->pack(q_init);
    const double initial_peak = tr->peak(nlp.x0);
    IpoptSettings st = ipopt_settings(options_);
    st.max_cpu_time = options_.max_cpu_time;
    st.print_level = options_.print_level;
    // Ipopt picks the adaptive barrier update with L-BFGS and the monotone one with an exact Hessian;
    // the exact Hessian needs the adaptive one too (docs/performance-inf-global.md), so it is set
    // explicitly: the L-BFGS default is unchanged.
    st.mu_strategy = "adaptive";
    if (stopped() || out_of_time()) return stop_early("before the solve");
    st.stop = context.stop;
    if (context.time_limit_s > 0.0) st.max_wall_time = left_s();
    IpoptSolver solver(st);
    const IpoptOutcome out = solver.solve(nlp);

    res.status = out.status;
    res.message = "Ipopt: " + out.message;
    if (out.status == Status::time_limit && context.time_limit_s > 0.0)  // Ipopt had what was left of it
      res.message = "the time limit of " + format_number(context.time_limit_s) + " s was reached in the solve (" +
                    res.message + ")";
    const bool have_x = out.x.size() == nlp.n && out.x.allFinite();
    if (have_x)
      res.trajectory = tr->trajectory(out.x);
    else if (res.status == Status::ok)
      res.status = Status::solver_error;
    res.counters = {{"ipopt_iterations", out.iterations},   {"constraint_violation", out.constraint_violation},
                    {"objective", out.objective},           {"nodes", tr->intervals() + 1},
                    {"intervals", tr->intervals()},         {"variables", tr->num_variables()},
                    {"constraints", tr->num_constraints()}, {"init", used},
                    {"initial_peak", initial_peak}};
    if (have_x) {
      // Both sides of every breakpoint (the trajectory carries only the right-hand side).
      res.counters["peak_all_points"] = tr->peak(out.x);
      res.counters["node_path_error_max"] = tr->max_path_error(out.x);
    }
    return res;
  }

 private:
  Options options_;
};

}  // namespace

RRB_REGISTER_PATH_METHOD(IpoptInfGlobal, "ipopt-inf-global",
                         "Whole-path infinity-norm torque minimisation by direct transcription (finite "
                         "differences in q, exact tracking at the nodes), Ipopt with L-BFGS");

}  // namespace rrb
