// A joint's own transform A_i(q_i), from its own parameters only.
#pragma once

#include <cmath>

#include "jointblocks/robot/chain.hpp"

namespace jb {

/// A_i(q): maps coordinates in F_i to F_(i-1).
inline Pose joint_transform(const JointModel& j, double q) {
  Pose out;
  const Mat3& Rb = j.before.R;
  if (j.is_revolute()) {
    double s = 0.0;
    double c = 0.0;
    ::sincos(q, &s, &c);  // one call for both: the largest cost of a step otherwise
    Mat3 RbZ;             // before.R * Rz(q), column by column
    RbZ.col(0) = c * Rb.col(0) + s * Rb.col(1);
    RbZ.col(1) = c * Rb.col(1) - s * Rb.col(0);
    RbZ.col(2) = Rb.col(2);
    out.R.noalias() = RbZ * j.after.R;
    out.p.noalias() = RbZ * j.after.p;
    out.p += j.before.p;
  } else {
    out.R.noalias() = Rb * j.after.R;
    out.p.noalias() = Rb * j.after.p;
    out.p += j.before.p + q * Rb.col(2);
  }
  return out;
}

}  // namespace jb
