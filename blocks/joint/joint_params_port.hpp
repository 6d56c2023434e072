// The JOINT_PARAMS adapter as members of a basic block: Initialize has two plugs of it (to
// Kinematics and Dynamics), JOINT_TRANSFORM and RNE_STEP have a socket. What crosses is one
// joint's model by value: its kind, the two constant frames of A(q) = BEFORE Z(q) AFTER, the mass
// properties of the link it moves (in that link's frame) and its limits.
#pragma once

#include <string>

#include "jointblocks/robot/chain.hpp"
#include "jointblocks/runtime/basic_block.hpp"

namespace jb::blocks {

inline constexpr const char* kJointParamsAdapter = "JOINT_PARAMS";

/// The plug side (Initialize): data outputs with the PARAMS event, ACK back.
struct JointParamsPlug {
  JointParamsPlug(rt::BasicBlock& b, const std::string& name)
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

  void send(const JointModel& j) {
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

  rt::Out<bool> REVOLUTE;
  rt::Out<Mat4> BEFORE;
  rt::Out<Mat4> AFTER;
  rt::Out<double> MASS;
  rt::Out<Vec3> COM;
  rt::Out<Mat3> INERTIA;
  rt::Out<double> Q_MIN;
  rt::Out<double> Q_MAX;
  rt::Out<double> QD_MAX;
  rt::Out<double> TAU_MAX;
  rt::EventOut PARAMS;
  rt::EventIn ACK;
};

/// The socket side: the joint model arrives with PARAMS; the block answers ACK.
struct JointParamsSocket {
  JointParamsSocket(rt::BasicBlock& b, const std::string& name)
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

  JointModel model() const {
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

  rt::In<bool> REVOLUTE;
  rt::In<Mat4> BEFORE;
  rt::In<Mat4> AFTER;
  rt::In<double> MASS;
  rt::In<Vec3> COM;
  rt::In<Mat3> INERTIA;
  rt::In<double> Q_MIN;
  rt::In<double> Q_MAX;
  rt::In<double> QD_MAX;
  rt::In<double> TAU_MAX;
  rt::EventIn PARAMS;
  rt::EventOut ACK;
};

}  // namespace jb::blocks
