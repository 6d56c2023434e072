// JOINT_TRANSFORM (inside Kinematics): the joint's own transform A_i(q_i) from its parameters,
// and its axis line in F_(i-1), for the DP backward step and for Dynamics.
#include "joint_block_registry.hpp"
#include "joint_params_port.hpp"
#include "jointblocks/robot/joint_transform.hpp"

namespace jb::blocks {
namespace {

class JointTransformBlock final : public rt::Basic<JointTransformBlock> {
 public:
  JointParamsSocket PRM{*this, "PRM"};
  rt::In<double> Q{*this, "Q"};
  rt::EventIn REQ{*this, "REQ", {&Q}};
  rt::Out<Mat4> A{*this, "A"};
  rt::Out<Vec3> AXIS{*this, "AXIS"};
  rt::Out<Vec3> POINT{*this, "POINT"};
  rt::Out<bool> REVOLUTE{*this, "REVOLUTE"};
  rt::EventOut CNF{*this, "CNF", {&A, &AXIS, &POINT, &REVOLUTE}};

  JointTransformBlock() { declare_adapter("PRM", kJointParamsAdapter, false); }

  void on(const rt::EventIn& e) override {
    if (&e == &PRM.PARAMS) {
      joint_ = PRM.model();
      AXIS = joint_.axis();
      POINT = joint_.axis_point();
      REVOLUTE = joint_.is_revolute();
      PRM.ACK();
      return;
    }
    A = joint_transform(joint_, *Q).matrix();
    CNF();
  }

 private:
  JointModel joint_;
};

}  // namespace

void register_joint_transform(rt::TypeRegistry& r) {
  r.add<JointTransformBlock>("JOINT_TRANSFORM", "A_i(q_i) and the joint axis (Kinematics)");
}

}  // namespace jb::blocks
