// Registration of the joint-module block types (one function per file of blocks/joint).
#pragma once

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::blocks {

void register_initialize(rt::TypeRegistry& r);
void register_joint_transform(rt::TypeRegistry& r);
void register_kinematics_steps(rt::TypeRegistry& r);
void register_dynamics_steps(rt::TypeRegistry& r);
void register_drive_blocks(rt::TypeRegistry& r);
void register_chain_delimiters(rt::TypeRegistry& r);
void register_error_val(rt::TypeRegistry& r);
void register_path_planner(rt::TypeRegistry& r);
void register_sim_control(rt::TypeRegistry& r);

}  // namespace jb::blocks
