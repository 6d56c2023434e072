// The modules of a chain (`jb module split`): one per movable joint, in URDF's convention.
#include "jointblocks/modules/arm_assembly.hpp"

namespace jb::modules {

namespace {

std::array<double, 6> six(const Mat3& I) {
  return {I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2)};
}

}  // namespace

Result<std::vector<ModuleDescription>> split_chain(const Chain& chain, const std::string& where) {
  std::vector<ModuleDescription> out;
  // A joint is A_i(q) = before Z(q) after. With Ra the rotation of `after`, it equals
  // (before Ra) Rot(Ra^T z, q) (Ra^T after): a URDF joint of origin `before Ra` and axis Ra^T z,
  // whose link frame holds F_i at `rest` = Ra^T after, a pure translation (zero for a URDF
  // chain's joint, which keeps its own link frame; the DH offsets of a DH chain's).
  Pose rest = Pose::identity();  // F_(i-1) in the previous module's link frame
  for (int i = 0; i < chain.size(); ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    const JointModel& j = chain.joints[k];
    const std::string joint =
        k < chain.joint_names.size() ? chain.joint_names[k] : "j" + std::to_string(i + 1);
    Pose Ra;
    Ra.R = j.after.R;
    Pose origin = rest * j.before * Ra;
    rest = Pose{Mat3::Identity(), j.after.R.transpose() * j.after.p};

    ModuleDescription m;
    m.id = is_module_id(joint) && joint != kBaseId ? joint : "j" + std::to_string(i + 1);
    m.attach_to = out.empty() ? kBaseId : out.back().id;
    m.joint_name = joint;
    m.link_name = k < chain.link_names.size() ? chain.link_names[k] : joint + "_link";
    m.type = j.type;
    m.continuous =
        j.is_revolute() && !std::isfinite(j.limits.lower) && !std::isfinite(j.limits.upper);
    m.axis = j.after.R.row(2).transpose();
    m.limits = j.limits;
    if (out.empty()) {
      m.origin = Origin::of(origin);
    } else {
      // The previous module's output is this joint's frame: this module's input is its joint.
      out.back().outputs.push_back({"out", Origin::of(origin)});
    }
    const LinkInertial link = transform_inertial(j.link, rest);
    m.mass = link.mass;
    m.inertial_origin.xyz = link.com;
    m.inertia = six(link.inertia);
    out.push_back(std::move(m));
  }
  if (!out.empty()) out.back().outputs.push_back({"out", Origin::of(rest)});
  for (std::size_t k = 0; k < out.size(); ++k) {
    auto ok = validate_module(out[k], where + ": joint '" + out[k].joint_name + "'");
    if (!ok) return ok.error();
  }
  if (out.empty()) return Error{where + ": the chain has no movable joint"};
  return out;
}

}  // namespace jb::modules
