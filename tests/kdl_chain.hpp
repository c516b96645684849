// A KDL chain built from a urdfdom model, as ROS's kdl_parser builds it: one segment per joint on
// the path from the base link to the tip link, fixed joints kept as fixed segments (KDL handles
// them itself, so the spatial model's merging of fixed joints is checked, not reused), each
// segment carrying its child link's inertial; then a fixed segment to the tip point.
#pragma once

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Core>
#include <kdl/chain.hpp>
#include <stdexcept>
#include <string>
#include <vector>

namespace rrb::testing {

inline KDL::Frame to_kdl(const urdf::Pose& p) {
  return KDL::Frame(KDL::Rotation::Quaternion(p.rotation.x, p.rotation.y, p.rotation.z, p.rotation.w),
                    KDL::Vector(p.position.x, p.position.y, p.position.z));
}

// KDL wants the inertia about the centre of mass in the link frame; URDF gives it in the
// inertial frame: rotate it (kdl_parser's toKdl(InertialSharedPtr)).
inline KDL::RigidBodyInertia to_kdl(const urdf::InertialSharedPtr& in) {
  if (!in) return KDL::RigidBodyInertia::Zero();
  const KDL::Frame origin = to_kdl(in->origin);
  const KDL::RotationalInertia I(in->ixx, in->iyy, in->izz, in->ixy, in->ixz, in->iyz);
  const KDL::RigidBodyInertia rotated = origin.M * KDL::RigidBodyInertia(0, KDL::Vector::Zero(), I);
  return KDL::RigidBodyInertia(in->mass, origin.p, rotated.getRotationalInertia());
}

inline KDL::Joint to_kdl(const urdf::Joint& j) {
  const KDL::Frame f = to_kdl(j.parent_to_joint_origin_transform);
  const KDL::Vector axis(j.axis.x, j.axis.y, j.axis.z);
  switch (j.type) {
    case urdf::Joint::REVOLUTE:
    case urdf::Joint::CONTINUOUS:
      return KDL::Joint(j.name, f.p, f.M * axis, KDL::Joint::RotAxis);
    case urdf::Joint::PRISMATIC:
      return KDL::Joint(j.name, f.p, f.M * axis, KDL::Joint::TransAxis);
    default:
      return KDL::Joint(j.name, KDL::Joint::Fixed);
  }
}

inline KDL::Chain kdl_chain(const std::string& xml, const std::string& base, const std::string& tip,
                            const Eigen::Vector3d& tip_offset) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw std::runtime_error("urdfdom could not parse the model");
  std::vector<urdf::LinkConstSharedPtr> links;  // tip to base, excluding the base
  for (urdf::LinkConstSharedPtr l = model->getLink(tip); l && l->name != base; l = l->getParent()) links.push_back(l);
  KDL::Chain chain;
  for (auto it = links.rbegin(); it != links.rend(); ++it) {
    const urdf::Link& l = **it;
    chain.addSegment(KDL::Segment(l.name, to_kdl(*l.parent_joint),
                                  to_kdl(l.parent_joint->parent_to_joint_origin_transform), to_kdl(l.inertial)));
  }
  chain.addSegment(KDL::Segment("tip_point", KDL::Joint(KDL::Joint::Fixed),
                                KDL::Frame(KDL::Vector(tip_offset.x(), tip_offset.y(), tip_offset.z()))));
  return chain;
}

}  // namespace rrb::testing
