// The same chain as a DART skeleton: an independent inverse-dynamics implementation used as an
// oracle in tests and as the reference in benchmarks (DART is an optional dependency).
#pragma once

#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/PrismaticJoint.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/Skeleton.hpp>

#include "jointblocks/robot/chain.hpp"

namespace jb::test {

inline Eigen::Isometry3d to_isometry(const Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = p.R;
  T.translation() = p.p;
  return T;
}

/// A_i(q) = before * Z(q) * after maps to DART's T_parent_child = T_ParentBodyToJoint *
/// T_joint(q) * T_ChildBodyToJoint^-1 with the axis z of the joint frame.
inline dart::dynamics::SkeletonPtr make_dart_skeleton(const Chain& chain, const Vec3& gravity) {
  using namespace dart::dynamics;
  SkeletonPtr skel = Skeleton::create(chain.name);
  BodyNode* parent = nullptr;
  for (const JointModel& j : chain.joints) {
    BodyNode::Properties body;
    body.mInertia = Inertia(j.link.mass, j.link.com, j.link.inertia);
    if (j.is_revolute()) {
      RevoluteJoint::Properties p;
      p.mT_ParentBodyToJoint = to_isometry(j.before);
      p.mT_ChildBodyToJoint = to_isometry(j.after.inverse());
      p.mAxis = Vec3::UnitZ();
      parent = skel->createJointAndBodyNodePair<RevoluteJoint>(parent, p, body).second;
    } else {
      PrismaticJoint::Properties p;
      p.mT_ParentBodyToJoint = to_isometry(j.before);
      p.mT_ChildBodyToJoint = to_isometry(j.after.inverse());
      p.mAxis = Vec3::UnitZ();
      parent = skel->createJointAndBodyNodePair<PrismaticJoint>(parent, p, body).second;
    }
  }
  skel->setGravity(gravity);
  return skel;
}

}  // namespace jb::test
