// The robot of a problem: a planar chain or a spatial chain read from URDF, behind the one interface
// the rollout, the methods and the measures use (dof, limits, workspace, tip kinematics). The stage
// evaluation (solvers/stage.hpp) dispatches on the kind once per stage; nothing else needs to know.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <variant>

#include "problems/model/planar_chain.hpp"
#include "problems/model/spatial_chain.hpp"
#include "problems/path/path.hpp"

namespace rrb {

class Robot {
 public:
  Robot() = default;
  Robot(PlanarChain c) : model_(std::move(c)) {}   // NOLINT: a planar chain is a robot
  Robot(SpatialChain c) : model_(std::move(c)) {}  // NOLINT: so is a spatial one

  int dof() const;
  const VectorXd& tau_max() const;  // N m (or N), > 0
  const VectorXd& tau_min() const;  // N m (or N), < 0
  // Position limits (rad or m); empty for a planar chain, which has none. A continuous joint's are +-inf.
  const VectorXd& q_min() const;
  const VectorXd& q_max() const;
  bool has_position_limits() const { return q_min().size() == dof(); }

  // The model, when it is of that kind (nullptr otherwise).
  const PlanarChain* planar() const { return std::get_if<PlanarChain>(&model_); }
  const SpatialChain* spatial() const { return std::get_if<SpatialChain>(&model_); }
  PlanarChain* planar() { return std::get_if<PlanarChain>(&model_); }  // to vary a problem's chain
  // Coordinates of the tip point: 2 in the plane, 3 in space.
  int point_dim() const { return planar() ? 2 : 3; }

 private:
  std::variant<PlanarChain, SpatialChain> model_;
};

// Buffers for one robot's model functions, sized once.
struct RobotWorkspace {
  explicit RobotWorkspace(const Robot& r);
  std::optional<ChainWorkspace> planar;
  std::optional<SpatialWorkspace> spatial;
  std::optional<SpatialStage> spatial_stage;  // M, h, J (6 x n), J_dot q_dot from one pass
};

// The tip point (2 or 3 coordinates) and, for a spatial robot, the tip rotation R (identity in the
// plane); J (point_dim x n) is the tip point's Jacobian when not null.
void tip_point(const Robot& r, const Ref<const VectorXd>& q, RobotWorkspace& ws, PointVector& x,
               Eigen::Matrix3d* R = nullptr, MatrixXd* J = nullptr);

// Normalised torque tau'_i = tau_i / tau_max_i for tau_i >= 0, tau_i / |tau_min_i| otherwise.
void normalised_torque(const Robot& r, const Ref<const VectorXd>& tau, Ref<VectorXd> out);

}  // namespace rrb
