// tma: the torque modification algorithm, the paper's algorithm 2 (Sadigh and Tahmasian, sections
// 3-4; docs/methods.md). Impose d = n - m torque relations fixed at their values in a reference torque
// tau* that meets the band (eq. 12); eq. 7 is then square and tracking is exact. When a torque
// leaves the band, the modification loop (eqs. 15-17) brings the torques back into it and the
// relations are re-planned from the new tau*.
#include <Eigen/LU>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "problems/load_measures.hpp"
#include "solvers/kernels/linalg.hpp"
#include "solvers/kernels/null_space_damping.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

// The enum-like options, each with its name table (the names users type and results record).
enum class PairRule { best_rcond, consecutive, extremes };
enum class SelectRule { max, worst };
enum class StepRule { min_change, min_norm };
enum class OnNotConverged { accept, fail };
const ChoiceTable<PairRule> kPairRules{
    {"best-rcond", PairRule::best_rcond}, {"consecutive", PairRule::consecutive}, {"extremes", PairRule::extremes}};
const ChoiceTable<SelectRule> kSelectRules{{"max", SelectRule::max}, {"worst", SelectRule::worst}};
const ChoiceTable<StepRule> kStepRules{{"min-change", StepRule::min_change}, {"min-norm", StepRule::min_norm}};
const ChoiceTable<OnNotConverged> kOnNotConverged{{"accept", OnNotConverged::accept}, {"fail", OnNotConverged::fail}};

struct TmaOptions {
  double r = 0.23;  // band half-width (clearance index) of eq. 12; the paper's value
  // Reduction factor per loop iteration (the paper gives none); chosen against the paper's Table 2
  // (docs/methods.md, "The modification loop").
  double k = 0.96;
  int max_iterations = 200;   // bound of the modification loop (the paper's largest count is 28)
  int stall_iterations = 20;  // the loop also stops when this many iterations bring it no closer to the band
  double eps_min = 1e-6;      // below this mean load there is nothing to distribute: minimum-norm, no plan
  PairRule pairs = PairRule::best_rcond;  // rule choosing the d torque pairs of eq. 13 (docs/methods.md)
  double replan_rcond = 1e-3;             // in the band but eq. 7 this ill-conditioned: re-plan the relations from here
  // Which torque the loop modifies: max (the paper's eq. 14: the largest, scaled by k) or worst (the
  // torque farthest outside the band: scaled by k above it, by 1/k below it; but the largest by k
  // whenever the peak has grown past the loop's start, since the band is scale-free and raising
  // torques could otherwise climb to huge, evenly shared loads). Measured: docs/methods.md.
  SelectRule select = SelectRule::worst;
  StepRule step = StepRule::min_change;  // eq. 17 for d > 1: min-norm solution, or min-norm change from the iterate
  // accept: keep the loop's best iterate, counted; fail: status not_converged
  OnNotConverged on_not_converged = OnNotConverged::accept;
  double min_rcond = 1e-3;      // J is singular when sigma_min / sigma_max falls below this (as hs-pinv)
  double eq7_min_rcond = 1e-5;  // eq. 7 (row-equilibrated) is singular below this reciprocal condition estimate
  // Null-space damping k (1/s): -k (I - J_M^+ J) q_dot added to TMA's acceleration, which is eq. 7 with
  // alpha = L tau_d, tau_d = -k M (I - J_M^+ J) q_dot (docs/methods.md): the relations, the band and the
  // modification loop are about the torque less tau_d. 0 = the paper's algorithm.
  double damping = 0.0;

  static void declare(OptionBinder<TmaOptions>& b) {
    b.real("r", &TmaOptions::r, "band half-width: (1-r) eps <= |tau'_i| <= (1+r) eps (eq. 12)", Range::open(0.0, 1.0));
    b.real("k", &TmaOptions::k, "factor applied to the largest torque in each loop iteration (eq. 15)",
           Range::open(0.0, 1.0));
    b.integer("max_iterations", &TmaOptions::max_iterations, "bound of the modification loop", 1, 1000000);
    b.integer("stall_iterations", &TmaOptions::stall_iterations,
              "the loop gives up after this many iterations without getting closer to the band", 1, 1000000);
    b.real("eps_min", &TmaOptions::eps_min,
           "mean normalised load below which no relation is planned (the arm at rest): minimum-norm solution",
           Range::at_least(0.0));
    b.choice("pairs", &TmaOptions::pairs,
             "torque pairs of eq. 13: consecutive joints (i, i+1); extremes (largest with smallest |tau'*|); "
             "best-rcond (of all pairs when d = 1, else of those two sets, the one whose eq. 7 is best conditioned)",
             kPairRules);
    b.real("replan_rcond", &TmaOptions::replan_rcond,
           "re-plan the relations (without a modification) when eq. 7's reciprocal condition falls below this",
           Range::open(0.0, 1.0));
    b.choice("select", &TmaOptions::select,
             "torque modified in each loop iteration: max = the largest |tau'| scaled by k (the paper's "
             "example, eq. 14); worst = the torque farthest outside the band, scaled by k if above it, 1/k if below "
             "(the largest by k while the peak exceeds the loop's starting peak)",
             kSelectRules);
    b.choice("step", &TmaOptions::step,
             "eq. 15 has d - 1 free directions: min-norm takes its minimum-norm solution (eq. 17 as printed), "
             "min-change the minimum-norm change from the current iterate (the same when d = 1)",
             kStepRules);
    b.choice("on_not_converged", &TmaOptions::on_not_converged,
             "a loop that hits its bound: accept its iterate closest to the band and count it (in the counters and "
             "the event), or fail the run with status not_converged",
             kOnNotConverged);
    b.real("min_rcond", &TmaOptions::min_rcond,
           "J counts as singular when sigma_min/sigma_max of J is below this (a kinematic singularity)",
           Range::open(0.0, 1.0));
    b.real("eq7_min_rcond", &TmaOptions::eq7_min_rcond,
           "reciprocal condition estimate of the row-equilibrated eq. 7 below which it is singular",
           Range::open(0.0, 1.0));
    declare_damping(b, &TmaOptions::damping);
  }
};

class Tma final : public LocalMethod {
 public:
  using Options = TmaOptions;
  static constexpr MethodFamily kFamily = MethodFamily::paper;
  explicit Tma(const Options& o) : options_(o) {}

  void reset(const Problem& p) override {
    robot_ = &p.robot;
    const int n = p.robot.dof();
    m_ = p.task_dim();
    d_ = n - m_;
    planned_ = false;
    tau_ref_.resize(n);
    pairs_.assign(static_cast<std::size_t>(std::max(d_, 0)), {0, 0});
    L_.resize(d_, n);
    A7_.resize(n, n);
    rhs7_.resize(n);
    lu_ = Eigen::PartialPivLU<MatrixXd>(n);
    lu_rcond_.resize(n);
    A15_.resize(n + m_, 2 * n - 1);
    rhs15_.resize(n + m_);
    z_.resize(2 * n - 1);
    best_tau_.resize(n);
    best_qdd_.resize(n);
    cod_ = Eigen::CompleteOrthogonalDecomposition<MatrixXd>(n + m_, 2 * n - 1);
    qdd_.resize(n);
    tau_.resize(n);
    tn_.resize(n);
    lq_.resize(n, p.task_dim());
    damping_.resize(n, p.task_dim());
    modifications_ = 0;
    loop_iterations_ = 0;
    accepted_unconverged_ = 0;
    replans_ = 0;
    last_rcond_ = 1.0;
  }

  StepResult begin_step(const StageData& s, EventLog& events) override {
    if (d_ < 1) return StepResult::failure(Status::infeasible, "TMA needs a redundant arm (n > m)");
    // Step 1: the minimum-norm start; afterwards the torques of the current relations.
    if (!planned_) {
      if (!(lq_.factorise(s.J) >= 1e-12)) return StepResult::failure(Status::singular, "J has lost rank");
      lq_.min_norm_solve(s.b, qdd_);
      tau_.noalias() = s.M * qdd_;
      tau_ += s.h;
    } else if (StepResult r = solve_eq7(s, qdd_, tau_); !r.ok()) {
      return r;
    }
    normalised_torque(*robot_, tau_, tn_);
    if (!planned_ && load_mean(tn_) < options_.eps_min) return {};  // at rest: stay minimum-norm
    if (planned_ && in_band(tn_, options_.r)) {
      if (last_rcond_ >= options_.replan_rcond) return {};
      // Near a dynamic singularity of eq. 7: keep tau* = the current torques, choose the relations anew.
      ++replans_;
      events.push_back({s.t, "replan", {{"rcond", last_rcond_}}});
      return plan(s, events);
    }
    // Step 2: a torque is out of the band (or there is no plan yet): modify.
    if (!in_band(tn_, options_.r)) {
      Event e{s.t, "modification", {}};
      e.data["eps_before"] = load_mean(tn_);
      e.data["beta_before"] = load_deviation(tn_);
      e.data["tau_norm_before"] = std::vector<double>(tn_.data(), tn_.data() + tn_.size());
      int iterations = 0;
      const StepResult r = modification_loop(s, iterations);
      e.data["iterations"] = iterations;
      e.data["converged"] = r.ok();
      e.data["eps_after"] = load_mean(tn_);
      e.data["beta_after"] = load_deviation(tn_);
      e.data["tau_norm_after"] = std::vector<double>(tn_.data(), tn_.data() + tn_.size());
      events.push_back(std::move(e));
      ++modifications_;
      loop_iterations_ += iterations;
      if (!r.ok()) {
        if (options_.on_not_converged == OnNotConverged::fail) return r;
        ++accepted_unconverged_;
      }
    }
    return plan(s, events);
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override {
    if (planned_) {
      if (StepResult r = solve_eq7(s, qdd, tau); !r.ok()) return r;
    } else {
      // No plan yet (the load is negligible): the minimum-norm start of step 1.
      if (!(lq_.factorise(s.J) >= 1e-12)) return StepResult::failure(Status::singular, "J has lost rank");
      lq_.min_norm_solve(s.b, qdd);
    }
    // The damping term on top of TMA's own acceleration. The mode (begin_step) is decided on the
    // undamped torques, so k = 0 and k > 0 plan alike at a given state.
    if (StepResult r = damping_.add(s, options_.damping, qdd); !r.ok()) return r;
    tau.noalias() = s.M * qdd;
    tau += s.h;
    return {};
  }

  nlohmann::json counters() const override {
    return {{"modifications", modifications_},
            {"loop_iterations", loop_iterations_},
            {"accepted_unconverged", accepted_unconverged_},
            {"replans", replans_}};
  }

 private:
  // How far outside the band tau' is: max_i of the excursion beyond [(1-r) eps, (1+r) eps] over eps.
  double excursion(const VectorXd& tn) const {
    const double eps = load_mean(tn);
    if (!(eps > 0.0)) return 0.0;
    double e = 0.0;
    for (Eigen::Index i = 0; i < tn.size(); ++i) e = std::max(e, std::abs(std::abs(tn[i]) / eps - 1.0) - options_.r);
    return e;
  }

  // The modification loop (section 4): scale the selected torque (eq. 14), solve eq. 15 for q_ddot
  // and the other torques in the minimum-norm sense (eq. 17), until eq. 12 holds. On entry tau_
  // holds the torques to modify; on return tau_, tn_ and qdd_ hold the band's torques, or after a
  // loop that hit its bound, the iterate closest to the band.
  StepResult modification_loop(const StageData& s, int& iterations) {
    const Eigen::Index n = s.q.size();
    double best = excursion(tn_);
    // The band is scale-free, so an iterate closer to it may carry far larger loads: the fallback
    // only takes iterates whose peak |tau'| is no larger than the loop's start.
    const double peak0 = tn_.cwiseAbs().maxCoeff();
    best_tau_ = tau_;
    best_qdd_ = qdd_;
    int since_best = 0;
    for (iterations = 0; iterations < options_.max_iterations && since_best < options_.stall_iterations;) {
      const auto [j, factor] = select_torque(peak0);
      const double tau_j = factor * tau_[j];
      // [M, -B~; J, 0] [q_ddot; tau~] = [-h + B_j tau_j; b]  (eq. 15), B~ = I without column j.
      A15_.setZero();
      A15_.topLeftCorner(n, n) = s.M;
      for (Eigen::Index i = 0, c = n; i < n; ++i)
        if (i != j) A15_(i, c++) = -1.0;
      A15_.bottomLeftCorner(m_, n) = s.J;
      rhs15_.head(n) = -s.h;
      rhs15_[j] += tau_j;
      rhs15_.tail(m_) = s.b;
      cod_.compute(A15_);
      if (cod_.rank() < n + m_)
        return StepResult::failure(Status::singular, "eq. 15 is rank deficient in the modification loop");
      if (options_.step == StepRule::min_norm) {
        z_ = cod_.solve(rhs15_);  // minimum-norm solution (eq. 17)
      } else {
        // Minimum-norm change: z = z0 + A^+ (rhs - A z0), z0 the current iterate.
        z_.head(n) = qdd_;
        for (Eigen::Index i = 0, c = n; i < n; ++i)
          if (i != j) z_[c++] = tau_[i];
        rhs15_.noalias() -= A15_ * z_;
        z_ += cod_.solve(rhs15_);
      }
      qdd_ = z_.head(n);
      for (Eigen::Index i = 0, c = n; i < n; ++i) tau_[i] = i == j ? tau_j : z_[c++];
      normalised_torque(*robot_, tau_, tn_);
      ++iterations;
      if (in_band(tn_, options_.r)) return {};
      if (const double e = excursion(tn_); e < best && tn_.cwiseAbs().maxCoeff() <= peak0) {
        best = e;
        best_tau_ = tau_;
        best_qdd_ = qdd_;
        since_best = 0;
      } else {
        ++since_best;
      }
    }
    tau_ = best_tau_;
    qdd_ = best_qdd_;
    normalised_torque(*robot_, tau_, tn_);
    std::string state = "q = [";
    for (Eigen::Index i = 0; i < n; ++i) state += (i ? ", " : "") + format_number(s.q[i]);
    state += "], best beta = " + format_number(load_deviation(tn_));
    return StepResult::failure(Status::not_converged, "the modification loop did not reach the band (" +
                                                          std::to_string(iterations) + " iterations); " + state);
  }

  // The torque to modify and its factor (eq. 14: tau_j <- k tau_j).
  std::pair<Eigen::Index, double> select_torque(double peak0) const {
    Eigen::Index j = 0;
    if (options_.select == SelectRule::max || tn_.cwiseAbs().maxCoeff() > peak0) {
      tn_.cwiseAbs().maxCoeff(&j);
      return {j, options_.k};
    }
    // worst: the largest excursion outside [(1-r) eps, (1+r) eps], relative to eps.
    const double eps = load_mean(tn_);
    double worst = -1.0, factor = options_.k;
    for (Eigen::Index i = 0; i < tn_.size(); ++i) {
      const double a = std::abs(tn_[i]);
      const double above = a - (1.0 + options_.r) * eps, below = (1.0 - options_.r) * eps - a;
      if (above > worst) worst = above, j = i, factor = options_.k;
      if (below > worst) worst = below, j = i, factor = 1.0 / options_.k;
    }
    return {j, factor};
  }

  // Step 3: tau* = tau_, the relations of eq. 13 (reconstructed): tau_a / tau*_a - tau_b / tau*_b = 0.
  StepResult plan(const StageData& s, EventLog& events) {
    const int n = static_cast<int>(s.q.size());
    tau_ref_ = tau_;
    if (tau_ref_.cwiseAbs().minCoeff() == 0.0)
      return StepResult::failure(Status::singular, "a reference torque is zero: its ratio is undefined");
    candidates_.clear();
    if (options_.pairs != PairRule::extremes) candidates_.push_back(consecutive_pairs());
    if (options_.pairs != PairRule::consecutive) candidates_.push_back(extreme_pairs(n));
    if (options_.pairs == PairRule::best_rcond && d_ == 1) {
      candidates_.clear();
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) candidates_.push_back({{a, b}});
    }
    double best = -1.0;
    for (const auto& c : candidates_) {
      set_relations(c);
      const double rc = candidates_.size() > 1 ? eq7_rcond(s) : 1.0;
      if (rc > best) {
        best = rc;
        pairs_ = c;
      }
    }
    set_relations(pairs_);
    planned_ = true;
    Event e{s.t, "plan", {}};
    for (const auto& [a, b] : pairs_) e.data["pairs"].push_back({a, b});
    e.data["tau_ref"] = std::vector<double>(tau_ref_.data(), tau_ref_.data() + tau_ref_.size());
    events.push_back(std::move(e));
    return {};
  }

  void set_relations(const std::vector<std::pair<int, int>>& pairs) {
    L_.setZero();
    for (int p = 0; p < d_; ++p) {
      const auto [a, b] = pairs[static_cast<std::size_t>(p)];
      L_(p, a) = 1.0 / tau_ref_[a];
      L_(p, b) = -1.0 / tau_ref_[b];
      L_.row(p).normalize();  // the relation's scale is arbitrary; unit rows keep eq. 7 balanced
    }
  }

  std::vector<std::pair<int, int>> consecutive_pairs() const {
    std::vector<std::pair<int, int>> v;
    for (int p = 0; p < d_; ++p) v.push_back({p, p + 1});
    return v;
  }

  // Joints ordered by |tau'*| descending, o_0 .. o_{n-1}: pair o_i with o_{n-1-i}, then join those pairs
  // (and a middle joint) by (o_i, o_{i+1}). The d pairs form a forest, so the relations are independent.
  std::vector<std::pair<int, int>> extreme_pairs(int n) const {
    std::vector<int> o(static_cast<std::size_t>(n));
    std::iota(o.begin(), o.end(), 0);
    std::stable_sort(o.begin(), o.end(), [&](int a, int b) { return std::abs(tn_[a]) > std::abs(tn_[b]); });
    std::vector<std::pair<int, int>> v;
    for (int i = 0; i < n / 2 && static_cast<int>(v.size()) < d_; ++i) v.push_back({o[i], o[n - 1 - i]});
    for (int i = 0; i + 1 < (n + 1) / 2 && static_cast<int>(v.size()) < d_; ++i) v.push_back({o[i], o[i + 1]});
    return v;
  }

  // Reciprocal condition estimate of the row-equilibrated eq. 7 with the current L_ (factorises it).
  double eq7_rcond(const StageData& s) {
    const Eigen::Index n = s.q.size();
    A7_.topRows(m_) = s.J;
    rhs7_.head(m_) = s.b;
    A7_.bottomRows(d_).noalias() = L_ * s.M;
    rhs7_.tail(d_).noalias() = -L_ * s.h;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double norm = A7_.row(i).norm();
      if (!(norm > 0.0)) return 0.0;
      A7_.row(i) /= norm;
      rhs7_[i] /= norm;
    }
    lu_.compute(A7_);
    return lu_rcond_.estimate(lu_, A7_.cwiseAbs().colwise().sum().maxCoeff());  // lu_.rcond(), allocation-free
  }

  // [J; L M] q_ddot = [b; -L h] (eq. 7 with alpha = 0, B = I), rows scaled to unit norm.
  StepResult solve_eq7(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) {
    if (const double rj = lq_.factorise(s.J); !(rj >= options_.min_rcond))
      return StepResult::failure(Status::singular, "J is singular (sigma_min/sigma_max = " + format_number(rj) + ")");
    const double rc = eq7_rcond(s);
    last_rcond_ = rc;
    if (!(rc >= options_.eq7_min_rcond))
      return StepResult::failure(Status::singular, "eq. 7 is singular (reciprocal condition " + format_number(rc) +
                                                       "): a kinematic or dynamic singularity");
    qdd = lu_.solve(rhs7_);
    tau.noalias() = s.M * qdd;
    tau += s.h;
    return {};
  }

  Options options_;
  const Robot* robot_ = nullptr;
  int m_ = 2;  // task rows
  int d_ = 0;  // redundancy n - m: the number of torque relations
  bool planned_ = false;
  VectorXd tau_ref_;
  std::vector<std::pair<int, int>> pairs_;
  std::vector<std::vector<std::pair<int, int>>> candidates_;
  double last_rcond_ = 1.0;
  int replans_ = 0;
  MatrixXd L_, A7_, A15_;
  VectorXd rhs7_, rhs15_, z_, qdd_, tau_, tn_, best_tau_, best_qdd_;
  Eigen::PartialPivLU<MatrixXd> lu_;
  LuRcond lu_rcond_;
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod_;
  TaskLQ lq_;
  InertiaNullSpaceDamping damping_;
  int modifications_ = 0, loop_iterations_ = 0, accepted_unconverged_ = 0;
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(Tma, "tma",
                          "Paper algorithm 2: torque modification algorithm, d torque relations re-planned "
                          "when a torque leaves the band");

}  // namespace rrb
