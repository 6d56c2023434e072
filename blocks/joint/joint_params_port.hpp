// The JOINT_PARAMS adapter as members of a basic block: Initialize has two plugs of it (to
// Kinematics and Dynamics), JOINT_TRANSFORM and RNE_STEP have a socket. What crosses is one
// joint's model by value: its kind, the two constant frames of A(q) = BEFORE Z(q) AFTER, the mass
// properties of the link it moves (in that link's frame) and its limits.
#pragma once

#include <string>
#include <type_traits>

#include "jointblocks/blocks/robot_types.hpp"
#include "jointblocks/robot/chain.hpp"
#include "jointblocks/runtime/basic_block.hpp"

namespace jb::blocks {

inline constexpr const char* kJointParamsAdapter = "JOINT_PARAMS";

/// One side of the adapter as block members: the plug (Initialize) has the data as outputs
/// with PARAMS and takes ACK; the socket mirrors it. One declaration serves both.
template <bool kPlug>
struct JointParamsPort {
  template <class T>
  using Data = std::conditional_t<kPlug, rt::Out<T>, rt::In<T>>;
  using Forward = std::conditional_t<kPlug, rt::EventOut, rt::EventIn>;
  using Back = std::conditional_t<kPlug, rt::EventIn, rt::EventOut>;

  JointParamsPort(rt::BasicBlock& b, const std::string& name)
      : REVOLUTE{b, name + ".REVOLUTE"},
        BEFORE{b, name + ".BEFORE"},
        AFTER{b, name + ".AFTER"},
        MASS{b, name + ".MASS"},
        COM{b, name + ".COM"},
        INERTIA{b, name + ".INERTIA"},
        Q_MIN{b, name + ".Q_MIN"},
        Q_MAX{b, name + ".Q_MAX"},
        QD_MAX{b, name + ".QD_MAX"},
        TAU_MAX{b, name + ".TAU_MAX"},
        PARAMS{
            b,
            name + ".PARAMS",
            {&REVOLUTE, &BEFORE, &AFTER, &MASS, &COM, &INERTIA, &Q_MIN, &Q_MAX, &QD_MAX, &TAU_MAX}},
        ACK{b, name + ".ACK"} {}

  /// Plug: publishes the joint model with PARAMS.
  void send(const JointModel& j) requires kPlug {
    REVOLUTE = j.is_revolute();
    BEFORE = j.before.matrix();
    AFTER = j.after.matrix();
    MASS = j.link.mass;
    COM = j.link.com;
    INERTIA = j.link.inertia;
    Q_MIN = j.limits.lower;
    Q_MAX = j.limits.upper;
    QD_MAX = j.limits.velocity;
    TAU_MAX = j.limits.effort;
    PARAMS();
  }

  /// Socket: the joint model that arrived with PARAMS.
  JointModel model() const requires(!kPlug) {
    JointModel j;
    j.type = *REVOLUTE ? JointType::Revolute : JointType::Prismatic;
    j.before = Pose::from_matrix(*BEFORE);
    j.after = Pose::from_matrix(*AFTER);
    j.link.mass = *MASS;
    j.link.com = *COM;
    j.link.inertia = *INERTIA;
    j.limits = {*Q_MIN, *Q_MAX, *QD_MAX, *TAU_MAX};
    return j;
  }

  Data<bool> REVOLUTE;
  Data<Mat4> BEFORE;
  Data<Mat4> AFTER;
  Data<double> MASS;
  Data<Vec3> COM;
  Data<Mat3> INERTIA;
  Data<double> Q_MIN;
  Data<double> Q_MAX;
  Data<double> QD_MAX;
  Data<double> TAU_MAX;
  Forward PARAMS;
  Back ACK;
};

using JointParamsPlug = JointParamsPort<true>;
using JointParamsSocket = JointParamsPort<false>;

}  // namespace jb::blocks
