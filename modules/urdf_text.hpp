// The pieces of text that a module file and a joined URDF write alike (URDF's attributes), so
// that the two say every number the same way. Internal to jb_modules.
#pragma once

#include <string>

#include "jointblocks/modules/module_description.hpp"

namespace jb::modules::detail {

/// "x y z", each number exact.
std::string triple(const Vec3& v);
/// revolute, continuous or prismatic.
const char* joint_type_name(const ModuleDescription& m);
/// The attributes of <limit> (lower and upper unless the joint is continuous).
std::string limit_attributes(const ModuleDescription& m);
/// The attributes of <inertia>.
std::string inertia_attributes(const ModuleDescription& m);

}  // namespace jb::modules::detail
