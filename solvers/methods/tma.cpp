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
#include "solvers/methods/tma_options.hpp"

namespace rrb {
namespace {

using namespace tma;  // the options and their name tables (tma_options.hpp)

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
    for (VectorXd* v : {&best_tau_, &best_qdd_, &prev_tau_, &prev_qdd_, &start_tau_, &start_qdd_, &found_tau_,
                        &found_qdd_, &scan_tau_, &scan_tn_})
      v->resize(n);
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
    if (planned_ && met(tn_)) {
      if (last_rcond_ >= options_.replan_rcond) return {};
      // Near a dynamic singularity of eq. 7: keep tau* = the current torques, choose the relations anew.
      ++replans_;
      events.push_back({s.t, "replan", {{"rcond", last_rcond_}}});
      return plan(s, events);
    }
    // Step 2: a torque is out of the band (or there is no plan yet): modify.
    if (!met(tn_)) {
      Event e{s.t, "modification", {}};
      const double beta0 = load_deviation(tn_);
      e.data["eps_before"] = load_mean(tn_);
      e.data["beta_before"] = beta0;
      e.data["tau_norm_before"] = std::vector<double>(tn_.data(), tn_.data() + tn_.size());
      start_tau_ = tau_;
      start_qdd_ = qdd_;
      int iterations = 0;
      StepResult r = modification_loop(s, options_.select, iterations);
      e.data["iterations"] = iterations;
      // The iteration from which each side of the band held to the loop's end (-1: it did not hold at
      // the end): the later one is the side that kept the loop going.
      e.data["upper_from"] = side_from_[0];
      e.data["lower_from"] = side_from_[1];
      if (r.ok() && options_.on_beta_rise == OnBetaRise::search && !(load_deviation(tn_) < beta0)) {
        int more = 0;
        r = lower_beta(s, beta0, more);
        e.data["beta_search_iterations"] = more;
        e.data["beta_search_found"] = r.ok();
        iterations += more;
      }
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
  // The reading of eq. 12 in force (option stop).
  bool met(const VectorXd& tn) const {
    const double eps = load_mean(tn);
    for (Eigen::Index i = 0; i < tn.size(); ++i) {
      const double a = std::abs(tn[i]);
      if (options_.stop != StopRule::lower && a > (1.0 + options_.r) * eps) return false;
      if (options_.stop != StopRule::upper && a < (1.0 - options_.r) * eps) return false;
    }
    return true;
  }

  // How far outside the band tau' is: max_i of the excursion beyond [(1-r) eps, (1+r) eps] over eps,
  // counting only the side(s) of the band that the stop rule reads.
  double excursion(const VectorXd& tn) const {
    const double eps = load_mean(tn);
    if (!(eps > 0.0)) return 0.0;
    double e = -options_.r;
    for (Eigen::Index i = 0; i < tn.size(); ++i) {
      const double a = std::abs(tn[i]) / eps;
      if (options_.stop != StopRule::lower) e = std::max(e, a - 1.0 - options_.r);
      if (options_.stop != StopRule::upper) e = std::max(e, 1.0 - options_.r - a);
    }
    return e;
  }

  // The modification loop (section 4): scale the selected torque (eq. 14), solve eq. 15 for q_ddot
  // and the other torques in the minimum-norm sense (eq. 17), until eq. 12 holds. On entry tau_
  // holds the torques to modify; on return tau_, tn_ and qdd_ hold the band's torques (and prev_tau_,
  // prev_qdd_ the iterate before), or after a loop that hit its bound, the iterate closest to the band.
  StepResult modification_loop(const StageData& s, SelectRule select, int& iterations) {
    const Eigen::Index n = s.q.size();
    double best = excursion(tn_);
    // The band is scale-free, so an iterate closer to it may carry far larger loads: the fallback
    // only takes iterates whose peak |tau'| is no larger than the loop's start.
    const double peak0 = tn_.cwiseAbs().maxCoeff();
    peak0_ = peak0;
    best_tau_ = tau_;
    best_qdd_ = qdd_;
    track_sides(0);
    int since_best = 0;
    for (iterations = 0; iterations < options_.max_iterations && since_best < options_.stall_iterations;) {
      const auto [j, factor] = select_torque(select, peak0);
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
      prev_tau_ = tau_;
      prev_qdd_ = qdd_;
      qdd_ = z_.head(n);
      for (Eigen::Index i = 0, c = n; i < n; ++i) tau_[i] = i == j ? tau_j : z_[c++];
      normalised_torque(*robot_, tau_, tn_);
      ++iterations;
      track_sides(iterations);
      if (met(tn_)) return {};
      if (const double e = excursion(tn_); e < best && tn_.cwiseAbs().maxCoeff() <= peak0) {
        best = e;
        best_tau_ = tau_;
        best_qdd_ = qdd_;
        since_best = 0;
      } else {
        ++since_best;
      }
    }
    for (int& f : side_from_)
      if (f > iterations) f = -1;
    tau_ = best_tau_;
    qdd_ = best_qdd_;
    normalised_torque(*robot_, tau_, tn_);
    return failure_here(s,
                        "the modification loop did not reach the band (" + std::to_string(iterations) + " iterations)");
  }

  StepResult failure_here(const StageData& s, const std::string& what) const {
    std::string state = "q = [";
    for (Eigen::Index i = 0; i < s.q.size(); ++i) state += (i ? ", " : "") + format_number(s.q[i]);
    state += "], best beta = " + format_number(load_deviation(tn_));
    return StepResult::failure(Status::not_converged, what + "; " + state);
  }

  // side_from_[0] (upper side) and [1] (lower side): one past the last iteration at which that side
  // of the band failed.
  void track_sides(int iteration) {
    if (iteration == 0) side_from_[0] = side_from_[1] = 0;
    const double eps = load_mean(tn_);
    if (tn_.cwiseAbs().maxCoeff() > (1.0 + options_.r) * eps) side_from_[0] = iteration + 1;
    if (tn_.cwiseAbs().minCoeff() < (1.0 - options_.r) * eps) side_from_[1] = iteration + 1;
  }

  // The loop met the band at a beta no lower than its start's, beta0. Every iterate tracks exactly, and
  // so does every point between two of them (the exactly tracking q_ddot are an affine set, and tau is
  // affine in q_ddot): take the point meeting the band, with a peak no larger than the start's, whose
  // beta is lowest, among the loop's end, shorter last steps and points between the loop's start and
  // end; then the same for the loop run again from its start with the other select rule. On return
  // tau_, qdd_ and tn_ hold the point taken; not_converged when no point found has a beta below beta0
  // (the lowest-beta point meeting the band is kept).
  StepResult lower_beta(const StageData& s, double beta0, int& iterations) {
    double best = load_deviation(tn_);
    found_tau_ = tau_;
    found_qdd_ = qdd_;
    scan_segment(prev_tau_, prev_qdd_, tau_, qdd_, best);
    scan_segment(start_tau_, start_qdd_, tau_, qdd_, best);
    if (!(best < beta0)) {
      tau_ = start_tau_;
      qdd_ = start_qdd_;
      normalised_torque(*robot_, tau_, tn_);
      const int sides[2] = {side_from_[0], side_from_[1]};
      const SelectRule other = options_.select == SelectRule::max ? SelectRule::worst : SelectRule::max;
      if (modification_loop(s, other, iterations).ok()) {
        if (const double b = load_deviation(tn_); b < best) {
          best = b;
          found_tau_ = tau_;
          found_qdd_ = qdd_;
        }
        scan_segment(prev_tau_, prev_qdd_, tau_, qdd_, best);
        scan_segment(start_tau_, start_qdd_, tau_, qdd_, best);
      }
      side_from_[0] = sides[0];
      side_from_[1] = sides[1];
    }
    tau_ = found_tau_;
    qdd_ = found_qdd_;
    normalised_torque(*robot_, tau_, tn_);
    if (best < beta0) return {};
    return failure_here(s, "the modification loop met the band only at a higher beta (" + format_number(best) +
                               " against " + format_number(beta0) + " before)");
  }

  // Points a + lambda (b - a), lambda = i / 64, i = 1 .. 64, and the band's edge before the first one
  // meeting it (by bisection: the shortest step): the one meeting the band with the lowest beta, if
  // below best, goes to found_tau_, found_qdd_. Peaks are bounded by the larger of the loop's start
  // and b's, as every point of the segment is.
  void scan_segment(const VectorXd& a_tau, const VectorXd& a_qdd, const VectorXd& b_tau, const VectorXd& b_qdd,
                    double& best) {
    normalised_torque(*robot_, b_tau, scan_tn_);
    const double peak = std::max(peak0_, scan_tn_.cwiseAbs().maxCoeff());
    const auto consider = [&](double l) {
      scan_tau_ = a_tau + l * (b_tau - a_tau);
      normalised_torque(*robot_, scan_tau_, scan_tn_);
      if (!met(scan_tn_) || scan_tn_.cwiseAbs().maxCoeff() > peak) return false;
      if (const double b = load_deviation(scan_tn_); b < best) {
        best = b;
        found_tau_ = scan_tau_;
        found_qdd_ = a_qdd + l * (b_qdd - a_qdd);
      }
      return true;
    };
    bool edge = false;
    for (int i = 1; i <= 64; ++i) {
      if (!consider(i / 64.0) || edge) continue;
      edge = true;
      double lo = (i - 1) / 64.0, hi = i / 64.0;  // out of the band at lo (or at a), in it at hi
      for (int k = 0; k < 50; ++k) {
        const double mid = 0.5 * (lo + hi);
        (consider(mid) ? hi : lo) = mid;
      }
    }
  }

  // The torque to modify and its factor (eq. 14: tau_j <- k tau_j).
  std::pair<Eigen::Index, double> select_torque(SelectRule select, double peak0) const {
    Eigen::Index j = 0;
    if (select == SelectRule::max || options_.stop == StopRule::upper || tn_.cwiseAbs().maxCoeff() > peak0) {
      tn_.cwiseAbs().maxCoeff(&j);
      return {j, options_.k};
    }
    // worst: the largest excursion outside [(1-r) eps, (1+r) eps], relative to eps, on the side(s)
    // the stop rule reads.
    const double eps = load_mean(tn_);
    double worst = -1.0, factor = options_.k;
    for (Eigen::Index i = 0; i < tn_.size(); ++i) {
      const double a = std::abs(tn_[i]);
      const double above = a - (1.0 + options_.r) * eps, below = (1.0 - options_.r) * eps - a;
      if (options_.stop != StopRule::lower && above > worst) worst = above, j = i, factor = options_.k;
      if (options_.stop != StopRule::upper && below > worst) worst = below, j = i, factor = 1.0 / options_.k;
    }
    return {j, factor};
  }

  // Step 3: tau* = tau_, the relations of eq. 13 (reconstructed): tau_a / tau*_a - tau_b / tau*_b = 0.
  StepResult plan(const StageData& s, EventLog& events) {
    const int n = static_cast<int>(s.q.size());
    tau_ref_ = tau_;
    candidates_.clear();
    if (options_.pairs != PairRule::extremes) candidates_.push_back(consecutive_pairs());
    if (options_.pairs != PairRule::consecutive) candidates_.push_back(extreme_pairs(n));
    if (options_.pairs == PairRule::best_rcond && d_ == 1) {
      candidates_.clear();
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) candidates_.push_back({{a, b}});
    }
    // A relation through a zero reference torque is undefined (its ratio divides by it): such sets
    // are passed over (on an arm at rest a vertical first axis carries no torque at all).
    const auto defined = [&](const std::vector<std::pair<int, int>>& c) {
      return std::all_of(c.begin(), c.end(), [&](const auto& ab) { return tau_ref_[ab.first] != 0.0 && tau_ref_[ab.second] != 0.0; });
    };
    double best = -1.0;
    for (const auto& c : candidates_) {
      if (!defined(c)) continue;
      set_relations(c);
      const double rc = candidates_.size() > 1 ? eq7_rcond(s) : 1.0;
      if (rc > best) {
        best = rc;
        pairs_ = c;
      }
    }
    if (best < 0.0)
      return StepResult::failure(Status::singular, "a reference torque of every candidate pair is zero: its ratio is undefined");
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
  // The modification loop's start and last step, and the beta search's candidate and sample.
  VectorXd prev_tau_, prev_qdd_, start_tau_, start_qdd_, found_tau_, found_qdd_, scan_tau_, scan_tn_;
  double peak0_ = 0.0;
  int side_from_[2] = {0, 0};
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
