// Registration of the joint-module block types (one function per file of blocks/joint).
#pragma once

#include <string>

#include "jointblocks/blocks/robot_types.hpp"
#include "jointblocks/common/log.hpp"
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::blocks {

/// The outcome of an INIT: QO, and STATUS "OK" or the block's name and the reason. A failure is
/// logged (INIT is off the control path) and reported to the block's system as a failed start
/// (whatever runs the system ends with it); one caused by an earlier block's failure (QI FALSE,
/// passed down the INIT chain) only logged at debug level, so the report names the block that
/// failed first.
inline void report_init(const rt::Block& block, rt::Out<bool>& qo, rt::Out<std::string>& status,
                        const std::string& err) {
  qo = err.empty();
  status = err.empty() ? std::string("OK") : block.name() + ": " + err;
  if (err == "QI is FALSE")
    log::debug(*status);
  else if (!err.empty()) {
    log::warn("INIT failed: " + *status);
    if (block.resource()) block.resource()->services().report_start_failure(block.name(), err);
  }
}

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
