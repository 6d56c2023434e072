// An arm from its modules and back: the modules of a chain (`jb module split`), the chain the
// modules present form (found and checked), and that chain as a URDF (`jb module join`) from
// which the controller is generated as for any robot file.
#pragma once

#include <string>
#include <vector>

#include "jointblocks/modules/module_description.hpp"

namespace jb::modules {

/// A description and where it came from (a file, or the process that announced it), for
/// messages that let a user find the module.
struct SourcedModule {
  ModuleDescription description;
  std::string source;
};

/// The modules of a chain, base to tip, one per movable joint. Module i's joint frame is its
/// input flange, and its output is where joint i+1's frame sits in its link frame (for the last,
/// the tip frame), so that the modules can be mounted in any other order and still mean
/// something. A URDF chain keeps its joints' axes and link frames; a DH chain's links are
/// re-expressed in the URDF convention (the link frame turns with the joint about its axis).
/// Identifiers are the joint names (where they are identifiers). Errors name `where` and the
/// joint: a link without mass, a joint without rate or torque limit (a module states its
/// drive's limits).
Result<std::vector<ModuleDescription>> split_chain(const Chain& chain, const std::string& where);

/// The modules of one arm in order from the base to the tool.
struct AssembledArm {
  std::vector<SourcedModule> modules;
  /// The output of each module that the next one is mounted on; for the last, the tool (its
  /// first output).
  std::vector<std::string> outputs;

  std::string base_link() const { return kBaseId; }
  /// The tool flange's link in the joined URDF.
  std::string tip_link() const;
};

/// The chain from the base to the tool that `present` form, or why there is none: two modules
/// with one identifier, a module on an output that does not exist, two modules on one output,
/// a module whose parent is not present (a gap), modules that attach to each other and not to
/// the base (a cycle), two outputs of one module in use (a branch), two joints or links of one
/// name. Every message names the modules and their sources.
Result<AssembledArm> assemble(const std::vector<SourcedModule>& present);

/// The arm as URDF text: link `base`, then for each module its joint, its link and its used
/// output (a fixed joint to the link `ID.OUTPUT`). Every number is the module file's own, so
/// the chain read from this text is the same whichever way the modules reached it.
std::string joined_urdf(const AssembledArm& arm, const std::string& robot_name);

/// The chain of the joined URDF (load_urdf_chain of joined_urdf's text).
Result<Chain> assembled_chain(const AssembledArm& arm, const std::string& robot_name);

/// The arm in lines a person reads: the modules in order with their joints, types, mounts and
/// sources, the tool flange and the reach bound (`jb module check`, `jb assemble`).
std::string describe_arm(const AssembledArm& arm);

/// An upper bound of the arm's reach from its first joint's frame: the lengths of the offsets
/// from the first joint to the tool flange, prismatic joints at their largest extension.
double reach_bound(const AssembledArm& arm);

}  // namespace jb::modules
