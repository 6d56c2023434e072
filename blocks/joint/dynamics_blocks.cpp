// The two blocks of a joint's Dynamics composite (Section III of the paper, docs/algorithm.md):
//   RATE_LAW  (INIT checks DT and KD: QO, STATUS) the computed-torque law: the desired rate from
//   Kinematics, made safe for the joint
//             (rate and position limits), and the acceleration to command,
//             qdd = (qd_des - qd_des_prev) / DT + KD (qd_des - qd);
//   RNE_STEP  the joint's recursive Newton-Euler steps: FWD takes the motion of F_(i-1) and sends
//             that of F_i; BWD takes the wrench of link i+1 and sends its own with the torque.
#include <cmath>
#include "joint_block_registry.hpp"
#include "joint_params_port.hpp"

#include "jointblocks/robot/dynamics_steps.hpp"
#include "jointblocks/robot/tracking.hpp"

namespace jb::blocks {
namespace {

double seconds(rt::Time t) {
  return static_cast<double>(t.ns) / 1e9;
}

class RateLaw final : public rt::Basic<RateLaw> {
 public:
  rt::In<double> Q_MIN{*this, "Q_MIN", "-1.0E300"};
  rt::In<double> Q_MAX{*this, "Q_MAX", "1.0E300"};
  rt::In<double> QD_MAX{*this, "QD_MAX", "1.0E300"};
  rt::In<rt::Time> DT{*this, "DT", "T#1ms"};
  rt::In<double> KD{*this, "KD", "1000.0"};
  rt::EventIn INIT{*this, "INIT", {&Q_MIN, &Q_MAX, &QD_MAX, &DT, &KD}};
  rt::In<double> QD_DES{*this, "QD_DES"};
  rt::In<double> Q{*this, "Q"};
  rt::In<double> QD{*this, "QD"};
  rt::EventIn REQ{*this, "REQ", {&QD_DES, &Q, &QD}};
  rt::Out<double> QD_CMD{*this, "QD_CMD"};
  rt::Out<double> QDD{*this, "QDD"};
  rt::Out<bool> LIMITED{*this, "LIMITED"};
  rt::Out<bool> QO{*this, "QO"};
  rt::Out<std::string> STATUS{*this, "STATUS"};
  rt::EventOut INITO{*this, "INITO", {&QO, &STATUS}};
  rt::EventOut CNF{*this, "CNF", {&QD_CMD, &QDD, &LIMITED}};

  void on(const rt::EventIn& e) override {
    if (&e == &INIT) {
      previous_ = 0.0;
      const std::string err = configure();
      report_init(*this, QO, STATUS, err);
      INITO();
      return;
    }
    // A desired rate that is not a number (a broken solve upstream) asks the joint to stop: it
    // never enters the state of the next cycle. Before a good INIT every limit is zero.
    const double desired = std::isfinite(*QD_DES) ? *QD_DES : 0.0;
    LimitedRate r = limit_joint_rate(desired, *Q, limits_);
    r.limited = r.limited || desired != *QD_DES;
    QD_CMD = r.rate;
    LIMITED = r.limited;
    QDD = commanded_acceleration(r.rate, previous_, *QD, seconds(*DT), *KD);
    previous_ = r.rate;
    CNF();
  }

 private:
  /// The limits and gains the drive depends on: a NaN, a negative limit, an empty range, a
  /// rate limit <= 0, a period <= 0 or a bad gain is an INIT error, never a disabled limit.
  std::string configure() {
    limits_ = {0.0, 0.0, 0.0, 0.0};
    if (DT->ns <= 0) return "DT must be positive";
    if (!(std::isfinite(*KD) && *KD >= 0.0)) return "KD must be finite and not negative";
    if (std::isnan(*Q_MIN) || std::isnan(*Q_MAX))
      return std::string(std::isnan(*Q_MIN) ? "Q_MIN" : "Q_MAX") + " is not a number";
    if (!(*Q_MIN <= *Q_MAX))
      return "Q_MIN (" + std::to_string(*Q_MIN) + ") is above Q_MAX (" + std::to_string(*Q_MAX) +
             ")";
    if (!(*QD_MAX > 0.0)) return "QD_MAX must be positive (it is " + std::to_string(*QD_MAX) + ")";
    limits_ = {*Q_MIN, *Q_MAX, *QD_MAX, 0.0};
    return {};
  }

  JointLimits limits_{0.0, 0.0, 0.0, 0.0};  ///< until a good INIT: the joint stays still
  double previous_ = 0.0;  ///< starts at rest: the first cycle's feed-forward is qd_des / DT
};

class RneStep final : public rt::Basic<RneStep> {
 public:
  JointParamsSocket PRM{*this, "PRM"};
  rt::Out<double> Q_MIN{*this, "Q_MIN"};
  rt::Out<double> Q_MAX{*this, "Q_MAX"};
  rt::Out<double> QD_MAX{*this, "QD_MAX"};
  rt::Out<double> TAU_MAX{*this, "TAU_MAX"};
  rt::EventOut INITO{*this, "INITO", {&Q_MIN, &Q_MAX, &QD_MAX, &TAU_MAX}};
  rt::In<Mat4> A{*this, "A"};
  rt::In<double> QD{*this, "QD"};
  rt::In<double> QDD{*this, "QDD"};
  rt::In<Vec3> W_IN{*this, "W_IN"};
  rt::In<Vec3> DW_IN{*this, "DW_IN"};
  rt::In<Vec3> DV_IN{*this, "DV_IN"};
  rt::EventIn FWD{*this, "FWD", {&A, &QD, &QDD, &W_IN, &DW_IN, &DV_IN}};
  rt::Out<Vec3> W{*this, "W"};
  rt::Out<Vec3> DW{*this, "DW"};
  rt::Out<Vec3> DV{*this, "DV"};
  rt::EventOut FWDO{*this, "FWDO", {&W, &DW, &DV}};
  rt::In<Vec3> F_IN{*this, "F_IN"};
  rt::In<Vec3> N_IN{*this, "N_IN"};
  rt::EventIn BWD{*this, "BWD", {&F_IN, &N_IN}};
  rt::Out<Vec3> F{*this, "F"};
  rt::Out<Vec3> N{*this, "N"};
  rt::Out<double> TAU{*this, "TAU"};
  rt::EventOut BWDO{*this, "BWDO", {&F, &N, &TAU}};

  RneStep() { declare_adapter("PRM", kJointParamsAdapter, false); }

  void on(const rt::EventIn& e) override {
    if (&e == &PRM.PARAMS) {
      joint_ = PRM.model();
      Q_MIN = joint_.limits.lower;
      Q_MAX = joint_.limits.upper;
      QD_MAX = joint_.limits.velocity;
      TAU_MAX = joint_.limits.effort;
      PRM.ACK();
      INITO();
      return;
    }
    if (&e == &FWD) {
      const LinkMotion in{*W_IN, *DW_IN, *DV_IN};
      const LinkMotion out = rne_forward_step(joint_, Pose::from_matrix(*A), *QD, *QDD, in, state_);
      W = out.w;
      DW = out.dw;
      DV = out.dv;
      FWDO();
      return;
    }
    double tau = 0.0;
    const Wrench out = rne_backward_step(joint_, state_, {*F_IN, *N_IN}, tau);
    F = out.f;
    N = out.n;
    TAU = tau;
    BWDO();
  }

 private:
  JointModel joint_;
  JointDynamics state_;
};

}  // namespace

void register_dynamics_steps(rt::TypeRegistry& r) {
  r.add<RateLaw>("RATE_LAW", "computed-torque law of one joint, with its rate and position limits");
  r.add<RneStep>("RNE_STEP", "recursive Newton-Euler forward and backward steps of one joint");
}

}  // namespace jb::blocks
