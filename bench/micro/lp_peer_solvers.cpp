#include "bench/micro/lp_peer_solvers.hpp"

#include <glpk.h>

#include <coin/ClpSimplex.hpp>

#include <algorithm>
#include <cmath>

#include "solvers/method.hpp"

namespace rrb::lp_peers {

const std::vector<std::pair<Kind, std::string>> kSolvers = {{Kind::lp, "lp-inf-local"},
                                                            {Kind::glpk_primal, "glpk-primal"},
                                                            {Kind::glpk_dual, "glpk-dual"},
                                                            {Kind::clp_primal, "clp-primal"},
                                                            {Kind::clp_dual, "clp-dual"}};

namespace {

// Pivots per solve: at n = 64 a cold start takes about n, more than the method's default cap.
constexpr const char* kLpMaxIterations = "1000";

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
  const VectorXd* point() const override { return &qdd_; }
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

}  // namespace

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

}  // namespace rrb::lp_peers
