// The two steps of the distributed inverse kinematics inside a joint's Kinematics composite
// (Section II of the paper, docs/algorithm.md):
//   KIN_BACKWARD  from the message of joint i+1 (flange pose iT_n and V_(i+1)) and A_i(q_i):
//                 the message for joint i-1, the damping p_i, the Jacobian column h_i and zeta_i;
//   KIN_FORWARD   RESET takes h_i and zeta_i and sets qdot_i = 0; each REQ takes eps from joint
//                 i-1, adds zeta_i eps to qdot_i and passes the residual on to joint i+1.
#include "joint_block_registry.hpp"
#include "jointblocks/robot/kinematics_steps.hpp"

namespace jb::blocks {
namespace {

class KinBackward final : public rt::Basic<KinBackward> {
 public:
  rt::In<Mat4> A{*this, "A"};
  rt::In<Vec3> AXIS{*this, "AXIS"};
  rt::In<Vec3> POINT{*this, "POINT"};
  rt::In<bool> REVOLUTE{*this, "REVOLUTE"};
  rt::In<Mat4> TIP_IN{*this, "TIP_IN", kIdentity};
  rt::In<Mat6> V_IN{*this, "V_IN"};
  rt::In<double> LAMBDA{*this, "LAMBDA", "0.2"};
  rt::In<double> THRESHOLD{*this, "THRESHOLD", "0.15"};
  rt::EventIn REQ{
      *this, "REQ", {&A, &AXIS, &POINT, &REVOLUTE, &TIP_IN, &V_IN, &LAMBDA, &THRESHOLD}};
  rt::Out<Mat4> TIP{*this, "TIP"};
  rt::Out<Mat6> V{*this, "V"};
  rt::Out<Vec6> H{*this, "H"};
  rt::Out<Vec6> ZETA{*this, "ZETA"};
  rt::Out<double> P{*this, "P"};
  rt::Out<double> S{*this, "S"};
  rt::EventOut CNF{*this, "CNF", {&TIP, &V, &H, &ZETA, &P, &S}};

  void on(const rt::EventIn&) override {
    const JointAxis axis{*REVOLUTE ? JointType::Revolute : JointType::Prismatic, *AXIS, *POINT};
    in_.tip = Pose::from_matrix(*TIP_IN);
    in_.V = *V_IN;
    kinematics_backward_step(axis, Pose::from_matrix(*A), {*LAMBDA, *THRESHOLD}, in_, out_, state_);
    TIP = out_.tip.matrix();
    V = out_.V;
    H = state_.h;
    ZETA = state_.zeta.transpose();
    P = state_.damping;
    S = state_.s;
    CNF();
  }

 private:
  static constexpr const char* kIdentity =
      "[1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]";
  KinematicsBackwardMessage in_;
  KinematicsBackwardMessage out_;
  JointKinematics state_;
};

class KinForward final : public rt::Basic<KinForward> {
 public:
  rt::In<Mat4> A{*this, "A"};
  rt::In<Vec6> H{*this, "H"};
  rt::In<Vec6> ZETA{*this, "ZETA"};
  rt::EventIn RESET{*this, "RESET", {&A, &H, &ZETA}};
  rt::In<Vec6> EPS_IN{*this, "EPS_IN"};
  rt::EventIn REQ{*this, "REQ", {&EPS_IN}};
  rt::Out<Vec6> EPS{*this, "EPS"};
  rt::Out<double> QDOT{*this, "QDOT"};
  rt::EventOut CNF{*this, "CNF", {&EPS, &QDOT}};

  void on(const rt::EventIn& e) override {
    if (&e == &RESET) {
      state_.A = Pose::from_matrix(*A);
      state_.h = *H;
      state_.zeta = ZETA->transpose();
      state_.has_pass_map = false;
      qdot_ = 0.0;
      return;
    }
    EPS = kinematics_forward_step(state_, *EPS_IN, qdot_);
    QDOT = qdot_;
    CNF();
  }

 private:
  JointKinematics state_;
  double qdot_ = 0.0;
};

}  // namespace

void register_kinematics_steps(rt::TypeRegistry& r) {
  r.add<KinBackward>("KIN_BACKWARD",
                     "DP backward step of one joint: damping, Jacobian column, zeta (Kinematics)");
  r.add<KinForward>("KIN_FORWARD", "DP forward step of one joint: qdot += zeta eps (Kinematics)");
}

}  // namespace jb::blocks
