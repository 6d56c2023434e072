// A joint module's description: what the module's own device would keep in its memory so that
// an arm can be assembled from whatever modules are plugged in (docs/modules.md, format 1).
//
// A module is one movable joint and the link it moves, between an input flange (where it is
// mounted on its parent's output) and one or more output flanges (where children mount):
//
//   parent output --(origin)--> joint frame --(q about/along axis)--> link frame --> outputs
//
// The vocabulary is URDF's (origin xyz/rpy, axis, limit, inertial), so that a module file reads
// like the piece of a URDF it is, and its numbers pass into a joined URDF as the same text.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/chain.hpp"

namespace jb::modules {

/// The format this library reads and writes (the `format` attribute of <module>).
inline constexpr int kModuleFormat = 1;
/// The identifier a module attaches to when it is mounted on the arm's base.
inline constexpr const char* kBaseId = "base";

/// Whether `s` can name a module or an output: 1 to 64 of letters, digits, '_', '-', '.'
/// (a module's id is also never kBaseId).
bool is_module_id(const std::string& s);

/// An origin as URDF writes it: a translation, then roll-pitch-yaw about fixed x, y, z.
struct Origin {
  Vec3 xyz = Vec3::Zero();
  Vec3 rpy = Vec3::Zero();

  bool is_identity() const { return xyz.isZero(0.0) && rpy.isZero(0.0); }
  /// The transform it stands for: R = Rz(yaw) Ry(pitch) Rx(roll), as URDF defines it.
  Pose pose() const;
  /// An origin for a transform (roll-pitch-yaw recovered from the rotation).
  static Origin of(const Pose& pose);
};

/// One piece of visual geometry of the link, kept as the URDF <visual> element's text (a box,
/// cylinder, sphere or mesh) for a viewer; the controller never reads it.
struct Visual {
  std::string xml;
};

struct ModuleOutput {
  std::string name;
  Origin origin;  ///< the output flange's frame in the link frame
};

struct ModuleDescription {
  int format = kModuleFormat;
  std::string id;             ///< unique on one arm's network
  std::string attach_to;      ///< kBaseId or another module's id
  std::string attach_output;  ///< which output of that module (empty: its first)

  std::string joint_name;  ///< the joint's name in a joined URDF and in the controller
  JointType type = JointType::Revolute;
  bool continuous = false;    ///< a revolute joint without position limits
  Origin origin;              ///< the joint frame in the input flange's frame
  Vec3 axis = Vec3::UnitZ();  ///< in the joint frame; unit length
  JointLimits limits;

  std::string link_name;
  double mass = 0.0;
  Origin inertial_origin;  ///< the centre of mass (xyz) and the inertia's axes (rpy), link frame
  std::array<double, 6> inertia{};  ///< ixx ixy ixz iyy iyz izz about the centre of mass
  std::vector<Visual> visuals;

  std::vector<ModuleOutput> outputs;  ///< at least one; the first is the tool of a last module

  /// The output a child names (empty: the first); nullptr if the module has no such output.
  const ModuleOutput* output(const std::string& name) const;
  /// The link's mass properties in the link frame.
  LinkInertial link_inertial() const;
};

/// Reads a module file. Errors name the file, the line and the field: a missing or unknown
/// element, a number that is not finite, an unknown joint type, a zero axis, a negative or zero
/// mass, an inertia that is not positive definite (or breaks the triangle inequality), limits
/// out of order, a rate or torque limit that is not positive, two outputs of one name.
Result<ModuleDescription> parse_module(const std::string& text, const std::string& where);
Result<ModuleDescription> load_module(const std::string& path);

/// The checks parse_module makes on the values, for a description built in code (split_chain,
/// or one received on the network). `where` prefixes the messages.
Result<bool> validate_module(const ModuleDescription& m, const std::string& where);

/// The file's text; parse_module reads it back to the same description, every double to the
/// same bits.
std::string module_xml(const ModuleDescription& m);

}  // namespace jb::modules
