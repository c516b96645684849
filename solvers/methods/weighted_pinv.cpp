// weighted-pinv: the paper's algorithm 1 (Sadigh and Tahmasian, eq. 11; docs/methods.md). All n - 1
// load-distribution equations |tau'_1| = ... = |tau'_n|, made linear with the sign pattern of the
// current torques, stacked under the path rows weighted by w, solved in the least-squares sense.
// Neither the path nor the share is met exactly: small w shares better and tracks worse.
#include <cmath>

#include "solvers/kernels/linalg.hpp"
#include "solvers/method.hpp"

namespace rrb {
namespace {

struct WeightedPinvOptions {
  double w = 1.0;           // weight of the two path rows against the n - 1 load rows
  double min_rcond = 1e-9;  // the stacked system is singular when its rank, at this relative threshold, is below n

  static void declare(OptionBinder<WeightedPinvOptions>& b) {
    b.real("w", &WeightedPinvOptions::w, "weight of the path rows (large: tracking, small: load sharing)",
           Range::positive());
    b.real("min_rcond", &WeightedPinvOptions::min_rcond, "relative rank threshold of the stacked least-squares system",
           Range::open(0.0, 1.0));
  }
};

class WeightedPinv final : public LocalMethod {
 public:
  using Options = WeightedPinvOptions;
  static constexpr MethodFamily kFamily = MethodFamily::paper;
  static constexpr bool kExactTracking = false;  // the path rows are only weighted, not imposed
  explicit WeightedPinv(const Options& o) : options_(o) {}

  void reset(const Problem& p) override {
    const int n = p.robot.dof();
    const int m = p.task_dim();
    robot_ = &p.robot;
    sign_ = VectorXd::Zero(n);
    A_.resize(m + n - 1, n);
    rhs_.resize(m + n - 1);
    u_.resize(n);
    qdd_.resize(n);
    tau_.resize(n);
    lq_.resize(n, p.task_dim());
    qr_.resize(m + n - 1, n);
    work_.resize(m + n - 1);
    sign_changes_ = 0;
  }

  StepResult begin_step(const StageData& s, EventLog& events) override {
    // The sign pattern of the current torques: at the start those of the minimum-norm solution,
    // afterwards those the method gives at this state with the previous pattern.
    if (sign_.isZero()) {
      if (!(lq_.factorise(s.J) > 0.0)) return StepResult::failure(Status::singular, "J has lost rank");
      lq_.min_norm_solve(s.b, qdd_);
      tau_.noalias() = s.M * qdd_;
      tau_ += s.h;
      for (Eigen::Index i = 0; i < tau_.size(); ++i) sign_[i] = tau_[i] < 0.0 ? -1.0 : 1.0;
      return {};
    }
    if (StepResult r = solve(s, qdd_, tau_); !r.ok()) return r;
    bool changed = false;
    for (Eigen::Index i = 0; i < tau_.size(); ++i) {
      // A torque exactly at zero keeps its sign, so the pattern does not chatter.
      const double si = tau_[i] < 0.0 ? -1.0 : (tau_[i] > 0.0 ? 1.0 : sign_[i]);
      changed = changed || si != sign_[i];
      sign_[i] = si;
    }
    if (changed) {
      ++sign_changes_;
      events.push_back(
          {s.t, "sign_change", {{"signs", std::vector<double>(sign_.data(), sign_.data() + sign_.size())}}});
    }
    return {};
  }

  StepResult evaluate(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) override { return solve(s, qdd, tau); }

  nlohmann::json counters() const override { return {{"sign_changes", sign_changes_}}; }

 private:
  StepResult solve(const StageData& s, Ref<VectorXd> qdd, Ref<VectorXd> tau) {
    const VectorXd &hi = robot_->tau_max(), &lo = robot_->tau_min();
    const Eigen::Index n = s.q.size();
    // Load rows: s_i tau_i / lim_i - s_{i+1} tau_{i+1} / lim_{i+1} = 0 (alpha = 0), lim on the sign's
    // side. Row i of L is u_i e_i - u_(i+1) e_(i+1), u_i = s_i / lim_i, so L M and L h are formed
    // from two rows of M and two entries of h each rather than by a dense (n-1) x n product.
    for (Eigen::Index i = 0; i < n; ++i) u_[i] = sign_[i] / (sign_[i] > 0 ? hi[i] : -lo[i]);
    // [w J; L M] q_ddot ~= [w b; -L h]  (eq. 11, with B = I).
    A_.topRows(s.m) = options_.w * s.J;
    rhs_.head(s.m) = options_.w * s.b;
    for (Eigen::Index i = 0; i + 1 < n; ++i) {
      A_.row(s.m + i) = u_[i] * s.M.row(i) - u_[i + 1] * s.M.row(i + 1);
      rhs_[s.m + i] = u_[i + 1] * s.h[i + 1] - u_[i] * s.h[i];
    }
    // Full column rank is required, so the least-squares solution is that of the column-pivoted QR
    // (a complete orthogonal decomposition adds nothing at full rank).
    qr_.compute(A_);
    const Eigen::Index rank = qr_.rank(options_.min_rcond);
    if (rank < n)
      return StepResult::failure(Status::singular,
                                 "the stacked system [w J; L M] has rank " + std::to_string(rank) + " < n");
    qr_.least_squares(rhs_, work_, qdd);
    tau.noalias() = s.M * qdd;
    tau += s.h;
    return {};
  }

  Options options_;
  const Robot* robot_ = nullptr;
  VectorXd sign_;
  MatrixXd A_;
  VectorXd u_;  // n, s_i / lim_i: the load rows' coefficients
  VectorXd rhs_, qdd_, tau_, work_;
  TaskLQ lq_;
  PivotedQR qr_;
  int sign_changes_ = 0;
};

}  // namespace

RRB_REGISTER_LOCAL_METHOD(WeightedPinv, "weighted-pinv",
                          "Paper algorithm 1: weighted pseudo-inverse of the path rows and all n-1 load-sharing rows");

}  // namespace rrb
