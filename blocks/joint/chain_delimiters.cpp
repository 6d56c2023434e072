// FIRST_LINK and LAST_LINK: the delimiters that close the chain of joint modules and run the
// phases of one control cycle (Section IV.A of the paper; docs/algorithm.md).
//
//   LAST_LINK.KIN_BW      starts the kinematics backward phase: (identity, V_(n+1) = I) to joint n.
//   FIRST_LINK  Tip.BWD   receives 0T_n and V_1 from joint 1 and asks for the waypoint (POSE_REQ);
//               ERR       takes the reference twist from ErrorVal and starts the forward passes:
//                         RING mode, M passes of xref and its residuals, each returned by LAST_LINK
//                         (RING); FOLDED mode, one pass of S_M xref (the same rates to round-off);
//               RING      after the last pass starts the dynamics: the base motion (gravity as -g).
//                         FOLDED mode starts them with the one pass instead: joint i's dynamics
//                         then follow its forward step (its rate is final there), so the RNE
//                         forward recursion travels right behind the kinematic forward pass, and
//                         RING only brings the residual (off the cycle's critical path).
//   LAST_LINK   DynBase.FWD reflects the dynamics forward recursion into the backward one (the
//   tool's
//               wrench TIP_F, TIP_N); FIRST_LINK.DONE ends the cycle when it reaches the base.

#include "joint_block_registry.hpp"
#include "jointblocks/blocks/joint_blocks.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

namespace jb::blocks {
namespace {

constexpr const char* kKinLink = "KIN_LINK";
constexpr const char* kDynLink = "DYN_LINK";

class FirstLink final : public rt::Basic<FirstLink> {
 public:
  rt::In<bool> QI{*this, "QI", "TRUE"};
  rt::In<std::uint16_t> ITERATIONS{*this, "ITERATIONS", "20"};
  rt::In<std::string> MODE{*this, "MODE", "'FOLDED'"};
  rt::In<Vec3> GRAVITY{*this, "GRAVITY", "[0.0, 0.0, -9.81]"};
  /// LAST_LINK.TASK's weights: the folded start needs them where they are not a 0/1 selection.
  rt::In<Vec6> TASK{*this, "TASK", "[1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"};
  rt::EventIn INIT{*this, "INIT", {&QI, &ITERATIONS, &MODE, &GRAVITY, &TASK}};
  rt::Out<bool> QO{*this, "QO"};
  rt::Out<std::string> STATUS{*this, "STATUS"};
  rt::EventOut INITO{*this, "INITO", {&QO, &STATUS}};

  // Kinematics plug towards joint 1.
  rt::Out<Vec6> TIP_EPS{*this, "Tip.EPS"};
  rt::EventOut TIP_FWD{*this, "Tip.FWD", {&TIP_EPS}};
  rt::In<Mat4> TIP_TIP{*this, "Tip.TIP"};
  rt::In<Mat6> TIP_V{*this, "Tip.V"};
  rt::EventIn TIP_BWD{*this, "Tip.BWD", {&TIP_TIP, &TIP_V}};
  // Dynamics plug towards joint 1.
  rt::Out<Vec3> DYN_W{*this, "DynTip.W"};
  rt::Out<Vec3> DYN_DW{*this, "DynTip.DW"};
  rt::Out<Vec3> DYN_DV{*this, "DynTip.DV"};
  rt::EventOut DYN_FWD{*this, "DynTip.FWD", {&DYN_W, &DYN_DW, &DYN_DV}};
  rt::In<Vec3> DYN_F{*this, "DynTip.F"};
  rt::In<Vec3> DYN_N{*this, "DynTip.N"};
  rt::EventIn DYN_BWD{*this, "DynTip.BWD", {&DYN_F, &DYN_N}};

  rt::Out<Mat4> POSE{*this, "POSE"};
  rt::EventOut POSE_REQ{*this, "POSE_REQ", {&POSE}};
  rt::In<Vec6> XREF{*this, "XREF"};
  rt::EventIn ERR{*this, "ERR", {&XREF}};
  rt::In<Vec6> EPS_N{*this, "EPS_N"};
  rt::EventIn RING{*this, "RING", {&EPS_N}};
  rt::Out<Vec6> RESIDUAL{*this, "RESIDUAL"};
  rt::Out<Vec3> F0{*this, "F0"};
  rt::Out<Vec3> N0{*this, "N0"};
  rt::EventOut DONE{*this, "DONE", {&RESIDUAL, &F0, &N0}};

  FirstLink() {
    declare_adapter("Tip", kKinLink, true);
    declare_adapter("DynTip", kDynLink, true);
  }

  void on(const rt::EventIn& e) override {
    if (&e == &INIT) {
      std::string err;
      if (!*QI)
        err = "QI is FALSE";
      else if (*ITERATIONS < 1)
        err = "ITERATIONS must be at least 1";
      else if (*MODE != "FOLDED" && *MODE != "RING")
        err = "MODE is '" + *MODE + "'; expected 'FOLDED' or 'RING'";
      else if (!GRAVITY->allFinite())
        err = "GRAVITY is not finite";
      else if (!TASK->allFinite() || (TASK->array() < 0.0).any())
        err = "TASK has a weight that is negative or not finite";
      ring_ = *MODE == "RING";
      task_ = *TASK;
      weighted_ = !is_selection(task_);
      report_init(*this, QO, STATUS, err);
      INITO();
      return;
    }
    if (&e == &TIP_BWD) {
      base_to_tip_ = Pose::from_matrix(*TIP_TIP);
      POSE = *TIP_TIP;
      POSE_REQ();
      return;
    }
    if (&e == &ERR) {
      xref_ = *XREF;
      if (ring_)
        start_ = xref_;
      else if (!weighted_)
        start_ = folded_reference_in_base(*TIP_V, base_to_tip_.R, xref_, *ITERATIONS);
      else  // V_1 carries diag(sqrt(w)): the series is of the residual map
        start_ = folded_reference_in_base(residual_map(*TIP_V, task_), base_to_tip_.R, xref_,
                                          *ITERATIONS);
      pass_ = 1;
      residual_in_ = dynamics_in_ = false;
      TIP_EPS = start_;
      TIP_FWD();
      // Queued after joint 1's forward step, and sent after it at every joint: each joint's
      // rate law reads the rate its forward step has just produced.
      if (!ring_) start_dynamics();
      return;
    }
    if (&e == &RING) {
      // Joint n's residual, in F_n, back into F_0.
      const Twist back = rotate_twist(base_to_tip_.R, *EPS_N);
      if (ring_ && pass_ < *ITERATIONS) {
        ++pass_;
        TIP_EPS = back;
        TIP_FWD();
        return;
      }
      // The residual against xref itself: V_1^M xref in both modes (see dp_forward).
      RESIDUAL = ring_ ? back : Twist(back - (start_ - xref_));
      residual_in_ = true;
      if (ring_)
        start_dynamics();
      else if (dynamics_in_)
        DONE();  // FOLDED: the dynamics were back first
      return;
    }
    // The dynamics reached the base: the cycle's torques are all out.
    F0 = *DYN_F;
    N0 = *DYN_N;
    dynamics_in_ = true;
    if (residual_in_) DONE();
  }

 private:
  void start_dynamics() {
    const LinkMotion base = base_motion(*GRAVITY);
    DYN_W = base.w;
    DYN_DW = base.dw;
    DYN_DV = base.dv;
    DYN_FWD();
  }

  bool ring_ = false;
  bool weighted_ = false;
  Vec6 task_ = Vec6::Ones();
  // This cycle's residual (RING) and dynamics (DynTip.BWD) are back; in FOLDED mode either may
  // come first, and DONE waits for both.
  bool residual_in_ = false;
  bool dynamics_in_ = false;
  Pose base_to_tip_;
  Twist xref_ = Twist::Zero();
  Twist start_ = Twist::Zero();
  int pass_ = 0;
};

class LastLink final : public rt::Basic<LastLink> {
 public:
  rt::In<Vec3> TIP_F{*this, "TIP_F"};
  rt::In<Vec3> TIP_N{*this, "TIP_N"};
  /// The components of the flange's twist (vx vy vz wx wy wz, in the flange frame) the inverse
  /// kinematics tracks, 1 or 0 each, or their weights (>= 0): V_(n+1) = diag(sqrt(TASK)).
  /// [1,1,1,0,0,0] is the position alone. FIRST_LINK.TASK must be the same.
  rt::In<Vec6> TASK{*this, "TASK", "[1.0, 1.0, 1.0, 1.0, 1.0, 1.0]"};
  rt::EventIn KIN_BW{*this, "KIN_BW", {&TIP_F, &TIP_N, &TASK}};

  // Kinematics socket from joint n.
  rt::In<Vec6> BASE_EPS{*this, "Base.EPS"};
  rt::EventIn BASE_FWD{*this, "Base.FWD", {&BASE_EPS}};
  rt::Out<Mat4> BASE_TIP{*this, "Base.TIP"};
  rt::Out<Mat6> BASE_V{*this, "Base.V"};
  rt::EventOut BASE_BWD{*this, "Base.BWD", {&BASE_TIP, &BASE_V}};
  // Dynamics socket from joint n.
  rt::In<Vec3> DYN_W{*this, "DynBase.W"};
  rt::In<Vec3> DYN_DW{*this, "DynBase.DW"};
  rt::In<Vec3> DYN_DV{*this, "DynBase.DV"};
  rt::EventIn DYN_FWD{*this, "DynBase.FWD", {&DYN_W, &DYN_DW, &DYN_DV}};
  rt::Out<Vec3> DYN_F{*this, "DynBase.F"};
  rt::Out<Vec3> DYN_N{*this, "DynBase.N"};
  rt::EventOut DYN_BWD{*this, "DynBase.BWD", {&DYN_F, &DYN_N}};

  rt::Out<Vec6> EPS_N{*this, "EPS_N"};
  rt::EventOut RING{*this, "RING", {&EPS_N}};

  LastLink() {
    declare_adapter("Base", kKinLink, false);
    declare_adapter("DynBase", kDynLink, false);
  }

  void on(const rt::EventIn& e) override {
    if (&e == &KIN_BW) {
      BASE_TIP = Mat4::Identity();
      // A weight that is negative or not finite is NaN in V, so that no joint rate and no
      // torque follows from it (the SET_TORQUE blocks hold on a NaN).
      BASE_V = task_start_map(*TASK);
      BASE_BWD();
      return;
    }
    if (&e == &BASE_FWD) {
      EPS_N = *BASE_EPS;
      RING();
      return;
    }
    DYN_F = *TIP_F;
    DYN_N = *TIP_N;
    DYN_BWD();
  }
};

}  // namespace

void register_chain_delimiters(rt::TypeRegistry& r) {
  r.add<FirstLink>("FIRST_LINK",
                   "chain delimiter at the base: reflects the backward phase, counts the M "
                   "iterations (RING or FOLDED), starts the dynamics");
  r.add<LastLink>("LAST_LINK",
                  "chain delimiter at the tip: starts the backward phase, returns the residual, "
                  "reflects the dynamics");
}

Result<bool> check_chain_tasks(const rt::SystemSpec& spec) {
  auto first = joint_block_registry().create("FIRST_LINK");
  if (!first) return first.error();
  const rt::BlockInterface& iface = (*first)->interface();
  const int port = iface.find_data_input("TASK");
  const rt::DataType& type = *iface.data_inputs[static_cast<std::size_t>(port)].type;
  const std::string initial = iface.data_inputs[static_cast<std::size_t>(port)].initial;
  for (const rt::ApplicationSpec& app : spec.applications) {
    // One chain per application: its FIRST_LINK and its LAST_LINK, and the TASK each is given.
    struct Delimiter {
      const rt::BlockSpec* block = nullptr;
      const rt::ParameterSpec* task = nullptr;
      int count = 0;
    } delimiters[2];
    for (const rt::BlockSpec& b : app.network.blocks) {
      const int k = b.type == "FIRST_LINK" ? 0 : b.type == "LAST_LINK" ? 1 : -1;
      if (k < 0) continue;
      Delimiter& d = delimiters[k];
      d.block = &b;
      ++d.count;
      for (const rt::ParameterSpec& p : b.parameters)
        if (p.port == "TASK") d.task = &p;
    }
    if (delimiters[0].count != 1 || delimiters[1].count != 1) continue;
    // A TASK that comes by a connection is not known before the run.
    bool connected = false;
    for (const rt::ConnectionSpec& c : app.network.connections)
      for (const Delimiter& d : delimiters)
        if (c.destination == d.block->name + ".TASK") connected = true;
    if (connected) continue;
    rt::Value values[2];
    for (int k = 0; k < 2; ++k) {
      const Delimiter& d = delimiters[k];
      // As the runtime applies it: the parameter over the port's initial value (a short array
      // keeps the rest of the default).
      std::string err;
      values[k] = rt::Value::parse(type, initial, err);
      if (err.empty() && d.task) err = type.parse(d.task->value, values[k].data());
      if (!err.empty()) {
        const rt::SourceLocation& at = d.task ? d.task->where : d.block->where;
        return Error{at.str() + ": block '" + d.block->name + "': TASK: " + err};
      }
    }
    if (!type.equal(values[0].data(), values[1].data())) {
      const rt::SourceLocation& at =
          delimiters[1].task ? delimiters[1].task->where : delimiters[1].block->where;
      return Error{at.str() + ": LAST_LINK '" + delimiters[1].block->name + "' has TASK " +
                   values[1].to_string() + " but FIRST_LINK '" + delimiters[0].block->name +
                   "' has " + values[0].to_string() +
                   ": the two must be the same (docs/blocks.md)"};
    }
  }
  return true;
}

}  // namespace jb::blocks
