// The per-joint steps of the distributed recursive Newton-Euler algorithm (Section III of the
// paper, in the textbook form of Luh, Walker and Paul with the joint axis of a general frame).
//
// Forward: joint i receives the motion of F_(i-1) (angular velocity, angular acceleration and
// the linear acceleration of its origin, gravity included as a base acceleration -g) and sends
// the motion of F_i. Backward: joint i receives the wrench that link i+1 takes from link i,
// already in F_i about the origin of F_i, and sends its own, in F_(i-1) about the origin of
// F_(i-1). Nothing here allocates.
#pragma once

#include "jointblocks/robot/chain.hpp"

namespace jb {

/// The motion of a frame, in that frame: 9 numbers on the wire.
struct LinkMotion {
  Vec3 w = Vec3::Zero();   ///< angular velocity
  Vec3 dw = Vec3::Zero();  ///< angular acceleration
  Vec3 dv = Vec3::Zero();  ///< linear acceleration of the frame's origin (gravity included)
};

/// A wrench transmitted through a joint: force and moment about a frame's origin, in that frame.
struct Wrench {
  Vec3 f = Vec3::Zero();
  Vec3 n = Vec3::Zero();
};

/// What joint i keeps between its forward and backward steps.
struct JointDynamics {
  Pose A;                 ///< A_i(q_i)
  Vec3 F = Vec3::Zero();  ///< inertial force of link i, in F_i
  Vec3 N = Vec3::Zero();  ///< inertial moment of link i about its centre of mass, in F_i
};

/// The base's motion for gravity g (e.g. (0, 0, -9.81)): a fixed base accelerating by -g.
inline LinkMotion base_motion(const Vec3& gravity) {
  LinkMotion m;
  m.dv = -gravity;
  return m;
}

/// Forward step of joint i: the motion of F_i from that of F_(i-1) and the joint's own
/// (A_i, qd_i, qdd_i); computes the link's inertial force and moment into `state`.
/// (Inline, as the kinematics forward step: a call per joint and its copies cost a tenth of it.)
LinkMotion rne_forward_step(const JointModel& joint, const Pose& A, double qd, double qdd,
                            const LinkMotion& in, JointDynamics& state);

/// Backward step of joint i: from the wrench link i+1 takes (in F_i about O_i; zero at the tip,
/// or the payload's), the joint torque (or force) tau_i and the wrench for joint i-1.
Wrench rne_backward_step(const JointModel& joint, const JointDynamics& state, const Wrench& in,
                         double& tau);

// ---- definitions ---------------------------------------------------------------------------

inline LinkMotion rne_forward_step(const JointModel& joint, const Pose& A, double qd, double qdd,
                                   const LinkMotion& in, JointDynamics& state) {
  state.A = A;
  const Vec3 a = joint.axis();  // in F_(i-1)
  const Vec3& p = A.p;          // origin of F_i in F_(i-1)
  Vec3 w;
  Vec3 dw;
  Vec3 acc;  // acceleration of the origin of F_i, in F_(i-1)
  if (joint.is_revolute()) {
    // A point c on the axis belongs to both links and has the same acceleration in both.
    const Vec3& c = joint.axis_point();
    w = in.w + qd * a;
    dw = in.dw + qdd * a + in.w.cross(qd * a);
    const Vec3 acc_c = in.dv + in.dw.cross(c) + in.w.cross(in.w.cross(c));
    const Vec3 r = p - c;
    acc = acc_c + dw.cross(r) + w.cross(w.cross(r));
  } else {
    w = in.w;
    dw = in.dw;
    acc = in.dv + in.dw.cross(p) + in.w.cross(in.w.cross(p)) + qdd * a + 2.0 * in.w.cross(qd * a);
  }
  LinkMotion out;
  out.w.noalias() = A.R.transpose() * w;
  out.dw.noalias() = A.R.transpose() * dw;
  out.dv.noalias() = A.R.transpose() * acc;

  // Newton and Euler for link i, in F_i.
  const LinkInertial& L = joint.link;
  const Vec3 acc_com = out.dv + out.dw.cross(L.com) + out.w.cross(out.w.cross(L.com));
  state.F = L.mass * acc_com;
  state.N = L.inertia * out.dw + out.w.cross(L.inertia * out.w);
  return out;
}

inline Wrench rne_backward_step(const JointModel& joint, const JointDynamics& state,
                                const Wrench& in, double& tau) {
  // Wrench link i takes from link i-1, about O_i, in F_i.
  const Vec3 f = in.f + state.F;
  const Vec3 n = in.n + joint.link.com.cross(state.F) + state.N;
  // Into F_(i-1), about O_(i-1).
  Wrench out;
  out.f.noalias() = state.A.R * f;
  out.n.noalias() = state.A.R * n;
  out.n += state.A.p.cross(out.f);
  const Vec3 a = joint.axis();
  if (joint.is_revolute()) {
    tau = a.dot(out.n - joint.axis_point().cross(out.f));  // moment about the axis
  } else {
    tau = a.dot(out.f);
  }
  return out;
}

}  // namespace jb
