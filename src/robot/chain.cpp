#include "jointblocks/robot/chain.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>

#include "jointblocks/robot/algorithms.hpp"

namespace jb {

JointModel joint_from_dh(JointType type, const DhParameters& dh, const LinkInertial& link,
                         const JointLimits& limits) {
  // Rz(theta + q) Tz(d) Tx(a) Rx(alpha) = Rz(q) * [Rz(theta) Tz(d) Tx(a) Rx(alpha)], and for a
  // prismatic joint Tz(d + q) ... = Tz(q) * [...]: the variable part always comes first.
  JointModel j;
  j.type = type;
  j.before = Pose::identity();
  j.after.R = rot_z(dh.theta) * rot_x(dh.alpha);
  j.after.p = Vec3(dh.a * std::cos(dh.theta), dh.a * std::sin(dh.theta), dh.d);
  j.link = link;
  j.limits = limits;
  return j;
}

JointModel joint_from_origin_axis(JointType type, const Pose& origin, const Vec3& axis,
                                  const LinkInertial& link, const JointLimits& limits) {
  // Motion about/along `axis` equals Q Z(q) Q^T for any rotation Q taking z onto the axis.
  const Vec3 a = axis.normalized();
  const Mat3 Q = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), a).toRotationMatrix();
  JointModel j;
  j.type = type;
  j.before.R = origin.R * Q;
  j.before.p = origin.p;
  j.after.R = Q.transpose();
  j.after.p = Vec3::Zero();
  j.link = link;
  j.limits = limits;
  return j;
}

LinkInertial combine_inertials(const LinkInertial& a, const LinkInertial& b) {
  LinkInertial out;
  out.mass = a.mass + b.mass;
  if (out.mass > 0.0) {
    out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  } else {
    out.com = a.com;
  }
  auto shifted = [&](const LinkInertial& x) {
    // Parallel-axis theorem: inertia about the new centre of mass.
    const Vec3 d = x.com - out.com;
    return Mat3(x.inertia + x.mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()));
  };
  out.inertia = shifted(a) + shifted(b);
  return out;
}

LinkInertial transform_inertial(const LinkInertial& in, const Pose& pose) {
  LinkInertial out;
  out.mass = in.mass;
  out.com = pose * in.com;
  out.inertia = pose.R * in.inertia * pose.R.transpose();
  return out;
}

std::string inertial_problem(const LinkInertial& l, bool definite) {
  if (!std::isfinite(l.mass)) return "mass is not a finite number";
  if (l.mass < 0.0) return "mass is negative (" + std::to_string(l.mass) + " kg)";
  if (!l.com.allFinite()) return "centre of mass is not finite";
  if (!l.inertia.allFinite()) return "inertia is not finite";
  const double scale = std::max(1e-12, l.inertia.cwiseAbs().maxCoeff());
  if ((l.inertia - l.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale) {
    return "inertia is not symmetric";
  }
  const Eigen::SelfAdjointEigenSolver<Mat3> es(l.inertia);
  const Vec3 ev = es.eigenvalues();  // ascending
  if (definite ? !(ev(0) > 0.0) : ev(0) < -1e-12 * scale) {
    std::ostringstream os;
    os << "inertia is not positive " << (definite ? "definite" : "semi-definite")
       << " (principal moments " << ev(0) << ", " << ev(1) << ", " << ev(2) << ")";
    return os.str();
  }
  if (ev(0) + ev(1) < ev(2) * (1.0 - 1e-9) - 1e-12 * scale) {
    std::ostringstream os;
    os << "inertia violates the triangle inequality (principal moments " << ev(0) << ", " << ev(1)
       << ", " << ev(2) << ": no rigid body has them)";
    return os.str();
  }
  return {};
}

Result<bool> validate_chain(const Chain& chain, const std::string& where) {
  if (chain.joints.empty()) return Error{where + ": the chain has no movable joint"};
  if (chain.size() > kMaxJoints) {
    return Error{where + ": the chain has " + std::to_string(chain.size()) + " joints; at most " +
                 std::to_string(kMaxJoints) + " are supported"};
  }
  for (int i = 0; i < chain.size(); ++i) {
    const JointModel& j = chain.joints[static_cast<std::size_t>(i)];
    const std::string name = i < static_cast<int>(chain.joint_names.size())
                                 ? chain.joint_names[static_cast<std::size_t>(i)]
                                 : "#" + std::to_string(i + 1);
    const std::string problem = inertial_problem(j.link);
    if (!problem.empty()) {
      return Error{where + ": the link moved by joint '" + name + "': " + problem};
    }
    if (!(j.limits.lower <= j.limits.upper)) {
      return Error{where + ": joint '" + name + "': lower limit is above the upper limit"};
    }
    if (!(j.limits.velocity > 0.0) || !(j.limits.effort > 0.0)) {
      return Error{where + ": joint '" + name + "': velocity and effort limits must be positive"};
    }
    if (!j.before.R.allFinite() || !j.before.p.allFinite() || !j.after.R.allFinite() ||
        !j.after.p.allFinite()) {
      return Error{where + ": joint '" + name + "': its frame is not finite"};
    }
  }
  return true;
}

Result<bool> check_drivable(const Chain& chain, const std::string& where) {
  for (std::size_t i = chain.joints.size(); i-- > 0;) {
    const LinkInertial& l = chain.joints[i].link;
    if (l.mass > 0.0 || !l.inertia.isZero(0.0)) break;
    const std::string name =
        i < chain.joint_names.size() ? chain.joint_names[i] : std::to_string(i + 1);
    return Error{where + ": joint '" + name +
                 "' moves no mass (its link and every link after it are massless): a torque "
                 "controller cannot drive it; give the link an <inertial>, or end the chain "
                 "before it (--tip)"};
  }
  return true;
}

}  // namespace jb
