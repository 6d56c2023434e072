// The joint-module block types (blocks/joint) and where their type files live.
#pragma once

#include <filesystem>

#include "jointblocks/blocks/robot_types.hpp"
#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
struct SystemSpec;
}

namespace jb::blocks {

/// Adds the robot value types (robot_types.hpp) and INITIALIZE, JOINT_TRANSFORM, KIN_BACKWARD,
/// KIN_FORWARD, RATE_LAW, RNE_STEP, GET_ANGLE, SET_TORQUE, FIRST_LINK, LAST_LINK, ERROR_VAL,
/// PATH_PLANNER and SIM_CONTROL.
void register_joint_blocks(rt::TypeRegistry& registry);

/// The standard blocks and the joint-module blocks: what `jb` runs networks with.
const rt::TypeRegistry& joint_block_registry();

/// An empty type library over joint_block_registry(): what a file jb reads is loaded into.
rt::TypeLibrary joint_type_library();

/// The directory of the joint modules' type files (the adapters JOINT_PARAMS, KIN_LINK,
/// DYN_LINK and the composites KINEMATICS, DYNAMICS, JOINT_MODULE): put it on a type path.
std::filesystem::path joint_types_dir();

/// FIRST_LINK's TASK must be LAST_LINK's: an application with one of each whose TASKs differ
/// (as parameters, or one left at its default) is refused, naming the file, the line and both
/// blocks. A TASK that comes by a connection is not known before the run and is not checked.
Result<bool> check_chain_tasks(const rt::SystemSpec& spec);

}  // namespace jb::blocks
