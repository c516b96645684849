// Direct transcription of a whole path (docs/methods.md, "Infinity-norm formulations", "Whole
// path"): the nonlinear programme that ipopt-inf-global hands to Ipopt, exposed here so that tests can check its
// derivatives and its grid.
//
// Grid. The path's breakpoints inside (0, duration) cut [0, duration] into segments, and every
// segment gets its own uniform grid of K_s >= 3 intervals, K_s = round(N * length_s / duration)
// (N = `intervals`; N = 0: chosen from the duration, intervals_for below). So every breakpoint is a node and no
// difference formula reaches across one. With a single breakpoint at duration / 2 (the paper's path)
// and N even this is the plain grid t_k = k T / N.
//
// Task. The residual r(q, t_k) of the task at node k, m = problem.task_dim() rows: the tip point's
// error f(q) - X_des(t_k) (2 on a planar chain, 3 on a spatial arm), and on a spatial arm's pose
// task (m = 6) 3 orientation rows 1/2 vee(E - E^T), E = R_des(t_k)^T R(q), zero on the path. The
// model behind r, its Jacobian, the task Jacobian J (m x n; the geometric one for a pose) and tau is
// TranscriptionModel (transcription_model.hpp).
//
// Variables x = [q_1 .. q_N (n each), lambda_b (m per breakpoint), s (peak objective) or u_e (n per
// torque point, sum-squares objective)]. The start node is not a variable: q_0 = q0. On a spatial
// arm the joint ranges are bounds on every q_k.
//
// Scheme: velocities and accelerations are linear finite-difference formulas in the node positions,
// all with O(h^2) truncation error, all inside one segment:
//   interior node   qd = (q_{k+1} - q_{k-1}) / 2h,          qdd = (q_{k+1} - 2 q_k + q_{k-1}) / h^2
//   start node      qd = qd0 (imposed),  qdd = (8 q_1 - q_2 - 7 q_0 - 6 h qd0) / 2h^2
//                   (the Taylor expansions of q_1 and q_2 about t = 0 with q'(0) = qd0, the q'''
//                   terms eliminated: error -h^2 q''''/6; this is where qd0 enters: a q_1 that does
//                   not leave q_0 at qd0 costs an O(1/h) acceleration, hence torque, at node 0)
//   end node        backward three- and four-point formulas
//                   qd = (3 q_N - 4 q_{N-1} + q_{N-2}) / 2h,  qdd = (2 q_N - 5 q_{N-1} + 4 q_{N-2} - q_{N-3}) / h^2
//   breakpoint b    the backward formulas of the left segment and the forward formulas of the
//                   right one: two one-sided accelerations (the path's acceleration jumps there, so
//                   q_ddot does too), both of whose torques are constrained. Nothing in these
//                   formulas sees a kink of the joint velocity at b, which the arm cannot make with
//                   finite torque, so continuity is imposed: qd_b^- - qd_b^+ = J(q_b)^T lambda_b
//                   (n rows, lambda_b free). That forces the self-motion (null-space) part of the
//                   velocity to be continuous and leaves its task part to the tracking rows, which
//                   already make each side equal X_dot_des to O(h^2); demanding the task part equal
//                   exactly too would over-constrain the grid by m equations per breakpoint.
// Why finite differences in q rather than collocation with velocity states (trapezoidal,
// Hermite-Simpson): positions are tracked exactly at every node, and with q the only unknowns every
// derivative is a function of on-path positions, so the task part of q_ddot is a difference of the
// path itself (exact for the paper's piecewise-quadratic path up to the arm's curvature terms) and
// no node-to-node ringing of the accelerations can appear, which position constraints on an
// integrated second-order state (an index-3 system) can provoke. Central second differences have no
// zig-zag null mode, and the scheme has no free end parameter that could zero the end torque.
//
// Constraints: r(q_k, t_k) = 0 at k = 1..N (m rows each); continuity at each breakpoint (n rows);
// with the peak objective, for every torque point e (one per node, two at a breakpoint) and joint i
//   tau_{e,i} / tau_max_i - s <= 0   and   tau_{e,i} / |tau_min_i| + s >= 0,
// tau_e = M(q) qdd_e + h(q, qd_e), with gravity, by rrb::inverse_dynamics (the planar or spatial
// one, as the rollout). Objective s (peak), or the sum over
// torque points of |tau'_e|^2 (sum-squares, no s). For sum-squares the torques are lifted into
// variables u_e = tau_e / tau_max with the n equality rows tau_{e,i} / tau_max_i - u_{e,i} = 0, so
// that the objective is separable with a diagonal Hessian and the ill-conditioned 1/h^2 coupling sits
// in the exact constraint Jacobian: with the torques of q in the objective directly, L-BFGS has to
// learn that coupling and stalls (docs/performance-inf-global.md).
//
// Derivatives: exact, by forward-mode differentiation (a one-direction dual number) of the
// templated Newton-Euler recursion and of J(q)^T lambda: the planar copy (problems/model/
// planar_chain_derivatives.hpp) or the spatial templates (problems/model/spatial_templates.hpp),
// through TranscriptionModel; the tracking rows use the residual's Jacobian (J itself for the tip
// point; the orientation rows' closed form in transcription_model.hpp). The Jacobian's structure is
// declared once. The Hessian of the Lagrangian is left to L-BFGS by default; with exact_hessian
// it is computed by forward-over-forward differentiation of the same recursions (TranscriptionModel:
// hyper-dual numbers on the planar chain, nested duals through the spatial templates), its
// lower-triangle structure declared once: per torque point the (3n x 3n) Hessian of
// w^T tau(q, qd, qdd), w the multipliers over the limits, mapped onto the point's nodes through the
// (linear) stencils; per node the Hessian in q of lambda_k^T r(q_k, t_k) (m rows, the pose's
// orientation rows included); per breakpoint that of J(q)^T lambda_b against the continuity rows'
// multipliers, and the q-lambda_b cross terms.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "problems/problem.hpp"
#include "solvers/backends/ipopt_adapter.hpp"
#include "solvers/kernels/transcription_model.hpp"
#include "solvers/method.hpp"

namespace rrb {

enum class PathObjective {
  peak,        // min s, -s |tau_min_i| <= tau_{k,i} <= s tau_max_i (epigraph of max |tau'|)
  sum_squares  // min sum over torque points of |tau'|^2
};

// The grid's N chosen from the path's duration T: max(kMinIntervals, ceil(T / kMaxInterval)), so
// that no interval is longer than 20 ms (where the peak optimum on panda-line moves by 4e-4 from N
// to 2N) and short paths keep 100 (docs/performance-inf-global.md, "Intervals from the duration").
inline constexpr int kMinIntervals = 100;
inline constexpr double kMaxInterval = 0.02;  // s
int intervals_for(double duration);

class Transcription {
 public:
  // intervals: N (>= 1), or 0 for intervals_for(duration). The problem must outlive this.
  // exact_hessian: also declare and evaluate the exact Hessian of the Lagrangian (nlp() then carries
  // it, so Ipopt uses it instead of L-BFGS).
  Transcription(const Problem& problem, int intervals, PathObjective objective, bool exact_hessian = false);

  const Problem& problem() const { return *p_; }
  PathObjective objective() const { return objective_; }
  const std::vector<double>& times() const { return t_; }  // node times t_0 = 0 .. t_N = duration
  int intervals() const { return static_cast<int>(t_.size()) - 1; }
  int breakpoints() const { return static_cast<int>(cont_.size()); }
  int torque_points() const { return static_cast<int>(points_.size()); }
  int num_variables() const { return nvar_; }
  int num_constraints() const { return ncon_; }

  // The programme with callbacks bound to this object (which must outlive it); x0 is left empty.
  NlpProblem nlp() const;

  // A variable vector from node positions (n x (N+1); column 0 is ignored, q_0 = q0): lambda_b by
  // least squares of the continuity rows, s = the peak |tau'| of those positions.
  VectorXd pack(const MatrixXd& q_nodes) const;
  // Node positions (n x (N+1)) of x, column 0 = q0.
  MatrixXd positions(const VectorXd& x) const;
  // x's trajectory at the nodes: q, and qd, qdd, tau from the scheme (the right-hand side's at a
  // breakpoint; the left-hand side's torques are constrained as well but not returned).
  Trajectory trajectory(const VectorXd& x) const;
  // max |tau'| over every torque point, both sides of every breakpoint included.
  double peak(const VectorXd& x) const;
  // max |f(q_k) - X_des(t_k)| over the nodes, m (the tip point's error).
  double max_path_error(const VectorXd& x) const;
  // Pose task: the largest angle between R(q_k) and R_des(t_k) over the nodes, rad; 0 otherwise.
  double max_orientation_error(const VectorXd& x) const;

  // The programme's functions (also reachable through nlp()).
  double objective_value(const VectorXd& x) const;
  void objective_gradient(const VectorXd& x, Ref<VectorXd> grad) const;
  void constraints(const VectorXd& x, Ref<VectorXd> g) const;
  void jacobian_values(const VectorXd& x, Ref<VectorXd> values) const;
  const std::vector<std::pair<int, int>>& jacobian_structure() const { return structure_; }
  // Exact Hessian of obj_factor f + lambda^T g, lower triangle (row >= column), in the order of
  // hessian_structure(); empty structure unless constructed with exact_hessian.
  void hessian_values(const VectorXd& x, double obj_factor, const VectorXd& lambda, Ref<VectorXd> values) const;
  const std::vector<std::pair<int, int>>& hessian_structure() const { return hstructure_; }

 private:
  // A linear difference formula: sum_j w_j q_{node_j} + w_qd0 qd0.
  struct Stencil {
    std::vector<int> node;
    std::vector<double> w;
    double w_qd0 = 0.0;
  };
  // One place where torques are computed: q of `node`, velocity and acceleration from stencils.
  struct TorquePoint {
    int node = 0;
    Stencil qd, qdd;
    std::vector<int> cols;              // variable nodes (>= 1) it depends on, ascending
    std::vector<double> cq, cqd, cqdd;  // per col: d q / d q_col, d qd / d q_col, d qdd / d q_col
    int row = 0, jac = 0;               // first constraint row and first Jacobian value
    int u = -1;                         // sum-squares: first of its n torque variables u = tau / tau_max
    std::vector<int> hess;              // exact Hessian: per (a, b) of its (cols x n)^2 node entries, the
                                        // value index (lower triangle), or -1 (upper triangle)
  };
  // Velocity continuity at a breakpoint node.
  struct Continuity {
    int node = 0;
    Stencil left, right;    // the one-sided velocity formulas
    std::vector<int> cols;  // variable nodes, ascending
    std::vector<double> c;  // per col: d (qd^- - qd^+) / d q_col
    int lambda = 0;         // first of its m variables
    int row = 0, jac = 0;
    std::vector<int> hess_qq;  // exact Hessian: n x n node block (-1: upper triangle)
    std::vector<int> hess_lq;  // exact Hessian: m x n (lambda_b, q_b) values, row-major
  };

  int var(int node) const { return (node - 1) * n_; }  // first variable of q_node (node >= 1)
  void fill_q(const VectorXd& x, MatrixXd& q) const;
  void apply(const Stencil& s, const MatrixXd& q, Ref<VectorXd> out) const;
  // tau at point e of positions q; qd and qdd of the point in the given buffers.
  void point_torque(const TorquePoint& e, const MatrixXd& q, VectorXd& qd, VectorXd& qdd, VectorXd& tau) const;
  // The partial derivatives of tau (n x n each) with respect to q, qd, qdd at a point (qd_, qdd_ hold
  // the point's velocity and acceleration on return).
  void point_derivatives(const TorquePoint& e, const MatrixXd& q) const;
  void build_hessian_structure();
  double normalised(int i, double tau) const;  // tau'_i
  double limit(int i, double tau) const;       // tau_max_i or |tau_min_i| by the sign of tau
  static std::vector<int> union_of(std::initializer_list<const Stencil*> stencils, int extra);

  const Problem* p_;
  PathObjective objective_;
  int n_ = 0, m_ = 0;  // joints, task rows (2 planar, 3 spatial position, 6 pose)
  std::shared_ptr<TranscriptionModel> model_;
  std::vector<double> t_;
  std::vector<PathPoint> des_;  // per node: the path's point (and orientation) at t_k
  std::vector<TorquePoint> points_;
  std::vector<int> reported_;  // per node, the torque point returned in trajectory()
  std::vector<Continuity> cont_;
  int nvar_ = 0, ncon_ = 0, s_ = -1;  // s_: index of s (peak objective), else -1
  std::vector<std::pair<int, int>> structure_;
  std::vector<std::pair<int, int>> hstructure_;  // exact Hessian, lower triangle; empty: L-BFGS
  std::vector<std::vector<int>> hess_track_;     // per node k >= 1: its n x n block (-1: upper)
  std::vector<int> hess_u_;                      // sum-squares: per u variable, its diagonal value

  // Buffers (the programme is evaluated from one thread).
  mutable MatrixXd q_;                // n x (N+1)
  mutable VectorXd qd_, qdd_, tau_;   // n
  mutable MatrixXd dq_, dqd_, dqdd_;  // n x n: d tau / d (q, qd, qdd) at a point
  mutable MatrixXd J_;                // m x n
  mutable VectorXd tip_, jt_;         // point_dim, n
  mutable MatrixXd djt_;              // n x n: d (J^T lambda_b) / d q_b
  struct AdBuffers;                   // buffers of the exact Hessian's recursions (transcription_hessian.cpp)
  std::shared_ptr<AdBuffers> ad_;
};

}  // namespace rrb
