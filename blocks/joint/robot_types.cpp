#include "jointblocks/blocks/robot_types.hpp"

#include <memory>

namespace jb::blocks {

namespace {

/// Made on first use and never freed: ports and values of any system point to them.
struct RobotTypes {
  std::unique_ptr<rt::DataType> vec3, mat3, vec6, pose, mat6;
  RobotTypes() {
    const rt::DataType* lreal = rt::find_builtin_type("LREAL");
    vec3 = rt::DataType::make_array("VEC3", lreal, 0, 3);
    mat3 = rt::DataType::make_array("MAT3", lreal, 0, 9);
    vec6 = rt::DataType::make_array("VEC6", lreal, 0, 6);
    pose = rt::DataType::make_array("POSE", lreal, 0, 16);
    mat6 = rt::DataType::make_array("MAT6", lreal, 0, 36);
  }
};

const RobotTypes& types() {
  static const RobotTypes* t = new RobotTypes();
  return *t;
}

}  // namespace

std::vector<const rt::DataType*> robot_types() {
  const RobotTypes& t = types();
  return {t.vec3.get(), t.mat3.get(), t.vec6.get(), t.pose.get(), t.mat6.get()};
}

void register_robot_types(rt::TypeRegistry& registry) {
  for (const rt::DataType* t : robot_types()) registry.add_data_type(*t);
}

}  // namespace jb::blocks

namespace jb::rt {

// Their size is the Eigen type's: a port's storage is the Eigen object itself.
static_assert(sizeof(Eigen::Vector3d) == 3 * sizeof(double));
static_assert(sizeof(Eigen::Matrix<double, 6, 6>) == 36 * sizeof(double));

template <>
const DataType& type_of<Eigen::Vector3d>() {
  return *blocks::types().vec3;
}
template <>
const DataType& type_of<Eigen::Matrix3d>() {
  return *blocks::types().mat3;
}
template <>
const DataType& type_of<Eigen::Matrix<double, 6, 1>>() {
  return *blocks::types().vec6;
}
template <>
const DataType& type_of<Eigen::Matrix4d>() {
  return *blocks::types().pose;
}
template <>
const DataType& type_of<Eigen::Matrix<double, 6, 6>>() {
  return *blocks::types().mat6;
}

}  // namespace jb::rt
