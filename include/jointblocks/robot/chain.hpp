// The serial-chain model: one JointModel per joint, each holding only that joint's own
// parameters, so that a joint module can be handed its JointModel and nothing else.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/robot/spatial.hpp"

namespace jb {

enum class JointType : std::uint8_t { Revolute, Prismatic };

struct JointLimits {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();
};

/// Mass properties of the link a joint moves, in that link's frame F_i.
struct LinkInertial {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();      ///< centre of mass in F_i
  Mat3 inertia = Mat3::Zero();  ///< about the centre of mass, axes of F_i
};

/// What the inverse kinematics needs of a joint: its kind and its axis line in F_(i-1).
struct JointAxis {
  JointType type = JointType::Revolute;
  Vec3 direction = Vec3::UnitZ();  ///< unit
  Vec3 point = Vec3::Zero();       ///< a point on the axis

  bool is_revolute() const { return type == JointType::Revolute; }
};

/// One joint and the link it moves. The joint's own transform is
///   A_i(q) = before * Z(q) * after  (maps F_i coordinates to F_(i-1)),
/// where Z(q) is a rotation about, or a translation along, the z axis of the joint frame
/// `before`. A DH joint has before = I and after = Rz(theta) Tz(d) Tx(a) Rx(alpha) (with the
/// variable part moved into Z); a URDF joint has before = origin * (a rotation taking z to the
/// axis) and after = that rotation's inverse.
struct JointModel {
  JointType type = JointType::Revolute;
  Pose before;
  Pose after;
  JointLimits limits;
  LinkInertial link;

  bool is_revolute() const { return type == JointType::Revolute; }
  /// The joint axis, a unit vector in F_(i-1).
  Vec3 axis() const { return before.R.col(2); }
  /// A point on the joint axis, in F_(i-1).
  const Vec3& axis_point() const { return before.p; }
  JointAxis joint_axis() const { return {type, axis(), axis_point()}; }
};

/// Standard Denavit-Hartenberg parameters of eq. (2). For a revolute joint q adds to theta,
/// for a prismatic joint q adds to d.
struct DhParameters {
  double theta = 0.0;
  double d = 0.0;
  double a = 0.0;
  double alpha = 0.0;
};

/// A joint from its DH row (the joint axis is z of F_(i-1)).
JointModel joint_from_dh(JointType type, const DhParameters& dh, const LinkInertial& link = {},
                         const JointLimits& limits = {});

/// A joint from a URDF-style description: `origin` places the joint frame in the parent link
/// frame; `axis` is given in the joint frame (it need not be unit length, but not zero).
JointModel joint_from_origin_axis(JointType type, const Pose& origin, const Vec3& axis,
                                  const LinkInertial& link = {}, const JointLimits& limits = {});

/// A whole chain, base to tip. Joint i (0-based here) moves link i+1.
struct Chain {
  std::string name;
  std::string base_link;
  std::string tip_link;
  std::vector<JointModel> joints;
  std::vector<std::string> joint_names;
  /// The name of the link each joint moves, where the model names links (a URDF); else empty.
  std::vector<std::string> link_names;
  /// The DH rows the chain was made from (a DH table), one per joint; empty for a URDF.
  std::vector<DhParameters> dh_rows;
  /// What the import decided that a user should know (e.g. a link without <inertial> taken as
  /// massless); `jb robot info` prints them.
  std::vector<std::string> notes;

  int size() const { return static_cast<int>(joints.size()); }
};

/// Combined mass properties of two bodies, both expressed in the same frame.
LinkInertial combine_inertials(const LinkInertial& a, const LinkInertial& b);

/// Mass properties re-expressed in another frame: `pose` maps the current frame into the new one.
LinkInertial transform_inertial(const LinkInertial& in, const Pose& pose);

/// What is wrong with mass properties, empty if nothing: a mass that is not finite or is
/// negative, a centre or inertia not finite, an inertia not symmetric, not positive
/// semi-definite (positive definite where `definite`), or breaking the triangle inequality.
std::string inertial_problem(const LinkInertial& l, bool definite = false);

/// Checks that a chain is fit for the algorithms: masses finite and non-negative, inertias
/// symmetric and positive semi-definite with the triangle inequality, limits ordered.
/// `where` prefixes messages (e.g. the file name).
Result<bool> validate_chain(const Chain& chain, const std::string& where);

/// Checks that torque control can move every joint: one whose link and every link after it are
/// massless (URDF links without <inertial> to the flange) gets a zero torque whatever its rate
/// should be. The error names the joint.
Result<bool> check_drivable(const Chain& chain, const std::string& where);

}  // namespace jb
