#include "bench/run/start_optimiser.hpp"
#include "problems/io/problem_file.hpp"

#include <cmath>
#include <numbers>

#include "bench/run/rollout.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/json_input.hpp"
#include "problems/load_measures.hpp"
#include "problems/model/inverse_kinematics.hpp"
#include "solvers/backends/nlopt_adapter.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

constexpr double kInfeasible = 1e6;  // objective where the last two links cannot reach X0

// The problem from start q (and the minimum-norm rates for the path's start velocity).
Problem with_start(const Problem& p, const VectorXd& q) {
  ChainWorkspace ws(*p.robot.planar());
  const VectorXd qd = min_norm_rates(*p.robot.planar(), q, p.path->eval(0.0).xd, ws);
  nlohmann::json content = p.content;
  content["initial"] = {{"q", std::vector<double>(q.data(), q.data() + q.size())},
                        {"qd", std::vector<double>(qd.data(), qd.data() + qd.size())}};
  return parse_problem(content, p.source + " (optimised start)");
}

double objective(const Problem& p, const MethodSpec& spec, const std::string& kind) {
  if (kind == "peak") {
    const RunRecord r = run_local(p, spec);
    return r.status == Status::ok ? r.summary.tau_norm_peak : kInfeasible;
  }
  MadeMethod m = make_method(spec);
  m.method->reset(p);
  // beta0: the method's torque at t = 0, after its first begin_step.
  RobotWorkspace ws(p.robot);
  StageData s(p);
  evaluate_stage(p, 0.0, 0, p.q0, p.qd0, ws, s);
  EventLog events;
  VectorXd qdd(p.robot.dof()), tau(p.robot.dof()), tn(p.robot.dof());
  if (!m.method->begin_step(s, events).ok() || !m.method->evaluate(s, qdd, tau).ok()) return kInfeasible;
  normalised_torque(p.robot, tau, tn);
  return load_deviation(tn);
}

}  // namespace

void check_start_search(const StartSearch& search) {
  if (search.objective != "beta0" && search.objective != "peak")
    throw InputError("command line", "--start-objective", "beta0 or peak", "\"" + search.objective + "\"");
  const MethodSpec spec = parse_method_spec(search.method, "command line", "--start-method " + search.method);
  if (!make_method(spec).method)
    throw InputError("command line", "--start-method " + search.method, "a local method (one that runs step by step)",
                     "the whole-path method " + spec.method);
}

StartResult optimise_start(const Problem& p, const StartSearch& search) {
  check_start_search(search);
  const MethodSpec spec = parse_method_spec(search.method, "command line", "--start-method " + search.method);
  if (!p.robot.planar())
    throw InputError(p.source, "/robot", "a planar chain for --optimise-start (its inverse kinematics is planar)",
                     "a spatial arm");
  const PlanarChain& chain = *p.robot.planar();
  const int n = p.robot.dof(), d = n - 2;
  if (d < 1)
    throw InputError(p.source, "/robot/links", "a redundant arm (n > 2) for --optimise-start",
                     std::to_string(n) + " links");
  const Vector2d x0 = p.path->eval(0.0).x;
  const double elbow = p.q0[n - 1];
  const double before = objective(p, spec, search.objective);

  NloptProblem np;
  np.n = d;
  np.x_lo = VectorXd::Constant(d, -std::numbers::pi);
  np.x_hi = VectorXd::Constant(d, std::numbers::pi);
  np.x0 = p.q0.head(d);
  int evaluations = 0;
  VectorXd q(n);
  np.f = [&](const Eigen::Ref<const VectorXd>& x, Eigen::Ref<VectorXd>) {
    ++evaluations;
    if (!complete_last_two(chain, x, x0, elbow, q)) return kInfeasible;
    try {
      return objective(with_start(p, q), spec, search.objective);
    } catch (const InputError&) {
      return kInfeasible;  // e.g. a singular start the loader refuses
    }
  };
  NloptSettings settings;
  settings.algorithm = search.algorithm;
  settings.maxeval = search.max_evaluations;
  settings.xtol_rel = 0.0;
  settings.ftol_rel = 0.0;
  settings.budget_is_success = true;
  settings.seed = 1;
  NloptSolver solver(settings);
  const NloptOutcome out = solver.solve(np);

  StartResult result{p, {}};
  double after = before;
  if (out.status == Status::ok && out.objective < before && complete_last_two(chain, out.x, x0, elbow, q)) {
    result.problem = with_start(p, q);
    after = out.objective;
  }
  const auto vec = [](const VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); };
  result.info = {{"objective", search.objective},
                 {"method", search.method},
                 {"algorithm", search.algorithm},
                 {"evaluations", evaluations},
                 {"nlopt", out.message},
                 {"value_given", before},
                 {"value_chosen", after},
                 {"q0_given", vec(p.q0)},
                 {"q0_chosen", vec(result.problem.q0)},
                 {"qd0_chosen", vec(result.problem.qd0)}};
  return result;
}

}  // namespace rrb
