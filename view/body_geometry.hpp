// What the page draws for each body of a chain (the base, then the link each joint moves): the
// URDF's visual geometry where it has some, placed in that body's frame.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/chain.hpp"

namespace jb::view {

struct Visual {
  enum class Kind { Box, Cylinder, Sphere, Mesh };
  Kind kind = Kind::Box;
  Vec3 size = Vec3::Zero();  ///< box: x y z; cylinder: radius, length; sphere: radius (m)
  Pose origin;               ///< in the body's frame
  std::array<double, 4> rgba{0.72, 0.74, 0.78, 1.0};
  std::string mesh_format;  ///< "stl" or "obj"
  std::string mesh_bytes;   ///< the file, embedded
  Vec3 scale = Vec3::Ones();
  std::string link;  ///< the URDF link it belongs to
};

struct BodyGeometry {
  std::string name;
  std::vector<Visual> visuals;  ///< none: the page draws a capsule to the next body
};

/// The bodies of `chain` (chain.size() + 1), named after its links (DH rows: base, link1..,
/// flange), with no visuals.
std::vector<BodyGeometry> bare_bodies(const Chain& chain);

/// The same with the visuals of `urdf` (boxes, cylinders, spheres, STL and OBJ meshes; a mesh's
/// `package://` resolved against the URDF's folders and $ROS_PACKAGE_PATH), each link's on the
/// body it rides on (through fixed joints). What is not drawn is said in `notes`: another mesh
/// format, a file that is not there, a link off the chain.
Result<std::vector<BodyGeometry>> urdf_body_geometry(const std::filesystem::path& urdf,
                                                     const Chain& chain,
                                                     std::vector<std::string>& notes);

}  // namespace jb::view
