// INITIALIZE: one joint's parameters, validated once and handed to its Kinematics and Dynamics
// over two JOINT_PARAMS plugs (Fig. 4 of the paper). KIND selects how the joint is given:
//   'DH'     standard Denavit-Hartenberg THETA, D, A, ALPHA (eq. 2 of the paper);
//   'URDF'   a URDF joint: origin XYZ and RPY in the parent link's frame, AXIS in the joint frame;
//   'FRAMES' the two constant frames of A(q) = BEFORE Z(q) AFTER directly (what `jb` generates
//            from a URDF, exact to the last bit).
// The link's mass properties are in the link's frame F_i: MASS, COM and INERTIA as URDF orders it
// [ixx, ixy, ixz, iyy, iyz, izz] about the centre of mass.
#include <cmath>

#include "joint_block_registry.hpp"
#include "joint_params_port.hpp"

namespace jb::blocks {
namespace {

class Initialize final : public rt::BasicBlock {
 public:
  rt::In<bool> QI{*this, "QI", "TRUE"};
  rt::In<std::string> KIND{*this, "KIND", "'DH'"};
  rt::In<bool> IS_REVOLUTE{*this, "IS_REVOLUTE", "TRUE"};
  rt::In<double> THETA{*this, "THETA"};
  rt::In<double> D{*this, "D"};
  rt::In<double> A{*this, "A"};
  rt::In<double> ALPHA{*this, "ALPHA"};
  rt::In<Vec3> XYZ{*this, "XYZ"};
  rt::In<Vec3> RPY{*this, "RPY"};
  rt::In<Vec3> AXIS{*this, "AXIS", "[0.0, 0.0, 1.0]"};
  rt::In<Mat4> BEFORE{*this, "BEFORE", kIdentityPose};
  rt::In<Mat4> AFTER{*this, "AFTER", kIdentityPose};
  rt::In<double> MASS{*this, "MASS"};
  rt::In<Vec3> COM{*this, "COM"};
  rt::In<Vec6> INERTIA{*this, "INERTIA"};
  rt::In<double> Q_MIN{*this, "Q_MIN", "-1.0E300"};
  rt::In<double> Q_MAX{*this, "Q_MAX", "1.0E300"};
  rt::In<double> QD_MAX{*this, "QD_MAX", "1.0E300"};
  rt::In<double> TAU_MAX{*this, "TAU_MAX", "1.0E300"};
  rt::EventIn INIT{*this,
                   "INIT",
                   {&QI, &KIND, &IS_REVOLUTE, &THETA, &D, &A, &ALPHA, &XYZ, &RPY, &AXIS, &BEFORE,
                    &AFTER, &MASS, &COM, &INERTIA, &Q_MIN, &Q_MAX, &QD_MAX, &TAU_MAX}};
  rt::Out<bool> QO{*this, "QO"};
  rt::Out<std::string> STATUS{*this, "STATUS"};
  rt::EventOut INITO{*this, "INITO", {&QO, &STATUS}};
  JointParamsPlug KIN{*this, "KIN"};
  JointParamsPlug DYN{*this, "DYN"};

  Initialize() {
    declare_adapter("KIN", kJointParamsAdapter, true);
    declare_adapter("DYN", kJointParamsAdapter, true);
  }

 private:
  void on(const rt::EventIn& e) override {
    if (&e == &INIT) {
      // A new INIT supersedes one still waiting for its answers.
      pending_ = false;
      if (!*QI) {
        fail("QI is FALSE");
        return;
      }
      auto joint = model();
      if (!joint) {
        fail(joint.error().message);
        return;
      }
      pending_ = true;
      ++kin_sent_;
      ++dyn_sent_;
      KIN.send(*joint);
      DYN.send(*joint);
      return;
    }
    // An ACK from Kinematics or Dynamics. Done when both have answered the parameters sent last
    // (each connection is FIFO: its last ACK answers its last PARAMS), so an INIT that overlaps
    // an earlier one completes only once its own parameters have arrived, and the ACKs of an
    // INIT that a failed one superseded complete nothing.
    const bool kin = &e == &KIN.ACK;
    long& acked = kin ? kin_acked_ : dyn_acked_;
    if (acked < (kin ? kin_sent_ : dyn_sent_)) ++acked;  // an ACK nothing asked for: ignored
    if (pending_ && kin_acked_ == kin_sent_ && dyn_acked_ == dyn_sent_) {
      pending_ = false;
      QO = true;
      STATUS = "OK";
      INITO();
    }
  }

  void fail(const std::string& why) {
    report_init(*this, QO, STATUS, why);
    INITO();
  }

  Result<JointModel> model() const {
    const JointType type = *IS_REVOLUTE ? JointType::Revolute : JointType::Prismatic;
    const Vec6& I = *INERTIA;
    LinkInertial link;
    link.mass = *MASS;
    link.com = *COM;
    link.inertia << I(0), I(1), I(2), I(1), I(3), I(4), I(2), I(4), I(5);
    const JointLimits limits{*Q_MIN, *Q_MAX, *QD_MAX, *TAU_MAX};
    JointModel j;
    const std::string& kind = *KIND;
    if (kind == "DH") {
      for (double v : {*THETA, *D, *A, *ALPHA}) {
        if (!std::isfinite(v)) return Error{"THETA, D, A and ALPHA must be finite"};
      }
      j = joint_from_dh(type, {*THETA, *D, *A, *ALPHA}, link, limits);
    } else if (kind == "URDF") {
      if (!XYZ->allFinite() || !RPY->allFinite() || !AXIS->allFinite())
        return Error{"XYZ, RPY and AXIS must be finite"};
      if (AXIS->norm() < 1e-12) return Error{"AXIS is the zero vector"};
      const Pose origin{rpy_to_matrix((*RPY)(0), (*RPY)(1), (*RPY)(2)), *XYZ};
      j = joint_from_origin_axis(type, origin, *AXIS, link, limits);
    } else if (kind == "FRAMES") {
      for (const Mat4* m : {&*BEFORE, &*AFTER}) {
        const Pose p = Pose::from_matrix(*m);
        if (!m->allFinite() || (p.R.transpose() * p.R - Mat3::Identity()).norm() > 1e-9 ||
            p.R.determinant() < 0.0)
          return Error{"BEFORE and AFTER must be rigid transforms"};
      }
      j.type = type;
      j.before = Pose::from_matrix(*BEFORE);
      j.after = Pose::from_matrix(*AFTER);
      j.link = link;
      j.limits = limits;
    } else {
      return Error{"KIND is '" + kind + "'; expected 'DH', 'URDF' or 'FRAMES'"};
    }
    Chain one;
    one.joints = {j};
    one.joint_names = {name()};
    if (auto ok = validate_chain(one, "parameters"); !ok) return ok.error();
    return j;
  }

  static constexpr const char* kIdentityPose =
      "[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]";
  bool pending_ = false;               ///< parameters sent, waiting for both ACKs
  long kin_sent_ = 0, kin_acked_ = 0;  ///< PARAMS sent and ACKs received, per plug
  long dyn_sent_ = 0, dyn_acked_ = 0;
};

}  // namespace

void register_initialize(rt::TypeRegistry& r) {
  r.add<Initialize>("INITIALIZE",
                    "one joint's parameters (DH, URDF or frames; mass properties; limits), handed "
                    "to Kinematics and Dynamics over JOINT_PARAMS plugs");
}

}  // namespace jb::blocks
