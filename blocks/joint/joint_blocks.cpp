#include "jointblocks/blocks/joint_blocks.hpp"

#include "jointblocks/blocks/robot_types.hpp"
#include "jointblocks/blocks/standard_blocks.hpp"

#include "joint_block_registry.hpp"

#include "jointblocks/common/data_dir.hpp"

namespace jb::blocks {

void register_joint_blocks(rt::TypeRegistry& r) {
  register_robot_types(r);
  register_initialize(r);
  register_joint_transform(r);
  register_kinematics_steps(r);
  register_dynamics_steps(r);
  register_drive_blocks(r);
  register_chain_delimiters(r);
  register_error_val(r);
  register_path_planner(r);
  register_sim_control(r);
}

const rt::TypeRegistry& joint_block_registry() {
  static const rt::TypeRegistry* r = [] {
    auto* reg = new rt::TypeRegistry(standard_registry());
    register_joint_blocks(*reg);
    return reg;
  }();
  return *r;
}

rt::TypeLibrary joint_type_library() {
  rt::TypeLibrary types;
  types.registry = &joint_block_registry();
  return types;
}

std::filesystem::path joint_types_dir() {
  return data_dir("types");
}

}  // namespace jb::blocks
