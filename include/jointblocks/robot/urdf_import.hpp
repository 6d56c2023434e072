// URDF import: the serial chain between two links of a URDF robot, with fixed joints folded
// into their neighbours, so that every JointModel is one movable joint and the link it moves.
#pragma once

#include <string>

#include "jointblocks/robot/chain.hpp"

namespace jb {

struct UrdfChainOptions {
  std::string base_link;  ///< default: the URDF's root link
  std::string tip_link;   ///< default: the one leaf of the tree (an error if there are several)
};

/// Loads the chain from `path`. F_0 is the base link's frame and F_n the tip link's frame: fixed
/// joints before the first movable joint fold into its origin, those after the last one into
/// the flange. The mass of links attached by fixed joints is added to the moving link they ride
/// on. Branches that leave the chain through a movable joint are not part of it (their mass is
/// ignored). Visual and collision geometry (and the meshes they name) are never read.
///
/// Errors name the file and the joint or link: a file that is not URDF, an unknown base or tip,
/// a tip that is not below the base, a tree with several leaves and no tip given, a missing
/// inertial, an unsupported joint type (floating, planar; continuous counts as revolute), NaN or
/// negative mass, an inertia that is not symmetric or not positive semi-definite.
Result<Chain> load_urdf_chain(const std::string& path, const UrdfChainOptions& options = {});

/// The same from URDF text; `where` names it in messages.
Result<Chain> parse_urdf_chain(const std::string& xml, const std::string& where,
                               const UrdfChainOptions& options = {});

}  // namespace jb
