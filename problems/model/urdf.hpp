// Reading a SpatialChain from a URDF file with urdfdom: the chain of joints from a base link to a
// tip link, fixed joints merged into their parent body (docs/spatial-model.md).
#pragma once

#include <Eigen/Core>
#include <string>

#include "problems/model/spatial_chain.hpp"

namespace rrb {

// The chain from `base_link` (the world frame) to `tip_link`; the tip point is `tip_offset` (m) in
// the tip link's frame. Bad input throws InputError (problems/json_input.hpp) with one line naming
// the file and the link or joint at fault ("joint panda_joint4", "link panda_link3").
SpatialChain read_urdf_chain(const std::string& file, const std::string& base_link, const std::string& tip_link,
                             const Eigen::Vector3d& tip_offset, const Eigen::Vector3d& gravity);

// The same from URDF text; `file` names it in errors.
SpatialChain parse_urdf_chain(const std::string& xml, const std::string& file, const std::string& base_link,
                              const std::string& tip_link, const Eigen::Vector3d& tip_offset,
                              const Eigen::Vector3d& gravity);

}  // namespace rrb
