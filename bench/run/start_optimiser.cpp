#include "problems/io/problem_file.hpp"
#include "bench/run/start_optimiser.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

#include "bench/run/rollout.hpp"
#include "bench/run/runner.hpp"
#include "problems/io/json_input.hpp"
#include "problems/load_measures.hpp"
#include "solvers/method.hpp"
#include "solvers/backends/nlopt_adapter.hpp"

namespace rrb {
namespace {

constexpr double kInfeasible = 1e6;  // objective where the last two links cannot reach X0

// q from the first d angles: the last two joints put the tip on x0 (elbow on the sign of `elbow`).
bool complete_ik(const PlanarChain& c, const Eigen::VectorXd& first, const Vector2d& x0, double elbow,
                 VectorXd& q) {
  const int n = c.dof(), d = n - 2;
  q.resize(n);
  double phi = 0.0;
  Vector2d p = Vector2d::Zero();
  for (int i = 0; i < d; ++i) {
    q[i] = first[i];
    phi += first[i];
    p += c.links[i].length * Vector2d(std::cos(phi), std::sin(phi));
  }
  const double a = c.links[d].length, b = c.links[d + 1].length;
  const Vector2d r = x0 - p;
  const double cos2 = (r.squaredNorm() - a * a - b * b) / (2 * a * b);
  if (!(std::abs(cos2) <= 1.0)) return false;
  const double q2 = (elbow < 0 ? -1.0 : 1.0) * std::acos(cos2);
  const double phi1 = std::atan2(r.y(), r.x()) - std::atan2(b * std::sin(q2), a + b * std::cos(q2));
  q[d] = phi1 - phi;
  q[d + 1] = q2;
  return true;
}

// The problem from start q (and the minimum-norm rates for the path's start velocity).
Problem with_start(const Problem& p, const VectorXd& q) {
  ChainWorkspace ws(p.robot);
  Matrix2Xd J(2, p.robot.dof());
  jacobian(p.robot, q, ws, J);
  const Eigen::Matrix2d JJt = J * J.transpose();
  const VectorXd qd = J.transpose() * JJt.ldlt().solve(p.path->eval(0.0).xd);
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
  ChainWorkspace ws(p.robot);
  StageData s(p.robot);
  evaluate_stage(p, 0.0, 0, p.q0, p.qd0, ws, s);
  EventLog events;
  VectorXd qdd(p.robot.dof()), tau(p.robot.dof()), tn(p.robot.dof());
  if (!m.method->begin_step(s, events).ok() || !m.method->evaluate(s, qdd, tau).ok()) return kInfeasible;
  normalised_torque(p.robot, tau, tn);
  return load_deviation(tn);
}

}  // namespace

StartResult optimise_start(const Problem& p, const StartSearch& search) {
  if (search.objective != "beta0" && search.objective != "peak")
    throw InputError("command line", "--start-objective", "beta0 or peak", "\"" + search.objective + "\"");
  const MethodSpec spec = parse_method_spec(search.method, "command line", "--start-method " + search.method);
  if (!make_method(spec).method)
    throw InputError("command line", "--start-method " + search.method, "a local method (one that runs step by step)",
                     "the whole-path method " + spec.method);
  const int n = p.robot.dof(), d = n - 2;
  if (d < 1) throw InputError(p.source, "/robot/links", "a redundant arm (n > 2) for --optimise-start", std::to_string(n) + " links");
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
    if (!complete_ik(p.robot, x, x0, elbow, q)) return kInfeasible;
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
  if (out.status == Status::ok && out.objective < before && complete_ik(p.robot, out.x, x0, elbow, q)) {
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
