#include "jointblocks/robot/dynamics_steps.hpp"

namespace jb {

LinkMotion rne_forward_step(const JointModel& joint, const Pose& A, double qd, double qdd,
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

Wrench rne_backward_step(const JointModel& joint, const JointDynamics& state, const Wrench& in,
                         double& tau) {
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
