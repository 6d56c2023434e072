// The joint-module blocks' value types: VEC3, MAT3, VEC6, POSE and MAT6, named arrays of LREAL
// laid out exactly as Eigen's fixed-size types (column-major), so that a port of one is an Eigen
// vector or matrix and crosses a connection, a link or the wire as its 3 ... 36 LREALs. They are
// this library's, not the runtime's: joint_block_registry() names them for the files that use
// them (JOINT_PARAMS.adp, KIN_LINK.adp, ...), and a port of one needs this header.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "jointblocks/runtime/data_type.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {

template <>
const DataType& type_of<Eigen::Vector3d>();  ///< VEC3 = ARRAY [0..2] OF LREAL
template <>
const DataType& type_of<Eigen::Matrix3d>();  ///< MAT3 = ARRAY [0..8] OF LREAL
template <>
const DataType& type_of<Eigen::Matrix<double, 6, 1>>();  ///< VEC6 = ARRAY [0..5] OF LREAL
template <>
const DataType& type_of<Eigen::Matrix4d>();  ///< POSE = ARRAY [0..15] OF LREAL
template <>
const DataType& type_of<Eigen::Matrix<double, 6, 6>>();  ///< MAT6 = ARRAY [0..35] OF LREAL

}  // namespace jb::rt

namespace jb::blocks {

/// The five types, each made once (one object per name: ports compare types by address).
std::vector<const rt::DataType*> robot_types();

/// Adds them to `registry` by name.
void register_robot_types(rt::TypeRegistry& registry);

}  // namespace jb::blocks
