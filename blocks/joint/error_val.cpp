// ERROR_VAL: the Cartesian reference of the inverse kinematics, at FirstLink (the paper's eq. (8)
// with the orthogonal error of eq. (10)): xref = xdot_des + PSI e + NU e_perp, where e is the
// pose error against the waypoint and e_perp the flange's offset from the path's line. The
// position part of the correction is saturated to MAX_SPEED so that an unreachable waypoint
// cannot ask for an unbounded twist (SATURATED reports it).
// The gains are taken and checked at INIT (a NaN, a negative gain or MAX_SPEED <= 0 is an INIT
// error: QO FALSE, STATUS names the parameter); until a good INIT every REQ commands no motion.
#include <cmath>

#include "joint_block_registry.hpp"
#include "jointblocks/robot/tracking.hpp"

namespace jb::blocks {
namespace {

class ErrorVal final : public rt::Basic<ErrorVal> {
 public:
  rt::In<bool> QI{*this, "QI", "TRUE"};
  rt::In<double> PSI{*this, "PSI", "50.0"};
  rt::In<double> NU{*this, "NU", "450.0"};
  rt::In<double> MAX_SPEED{*this, "MAX_SPEED", "0.5"};
  rt::EventIn INIT{*this, "INIT", {&QI, &PSI, &NU, &MAX_SPEED}};
  rt::Out<bool> QO{*this, "QO"};
  rt::Out<std::string> STATUS{*this, "STATUS"};
  rt::EventOut INITO{*this, "INITO", {&QO, &STATUS}};
  rt::In<Mat4> POSE{*this, "POSE"};
  rt::In<Mat4> XD{*this, "XD"};
  rt::In<Vec6> XD_DOT{*this, "XD_DOT"};
  rt::In<Vec3> LINE_O{*this, "LINE_O"};
  rt::In<Vec3> LINE_D{*this, "LINE_D"};
  rt::EventIn REQ{*this, "REQ", {&POSE, &XD, &XD_DOT, &LINE_O, &LINE_D}};
  rt::Out<Vec6> XREF{*this, "XREF"};
  rt::Out<Vec6> E{*this, "E"};
  rt::Out<Vec3> E_PERP{*this, "E_PERP"};
  rt::Out<bool> SATURATED{*this, "SATURATED"};
  rt::EventOut CNF{*this, "CNF", {&XREF, &E, &E_PERP, &SATURATED}};

  void on(const rt::EventIn& e) override {
    if (&e == &INIT) {
      const std::string err = configure();
      ready_ = err.empty();
      report_init(*this, QO, STATUS, err);
      INITO();
      return;
    }
    if (!ready_) {
      XREF = Twist::Zero();
      SATURATED = true;
      CNF();
      return;
    }
    Waypoint w;
    w.pose = Pose::from_matrix(*XD);
    w.twist = *XD_DOT;
    w.line_origin = *LINE_O;
    w.line_direction = *LINE_D;
    const TrackingReference r = tracking_reference(Pose::from_matrix(*POSE), w, gains_);
    // A non-finite reference (a broken pose upstream) commands no motion rather than NaN.
    XREF = r.xref.allFinite() ? r.xref : Twist::Zero();
    E = r.error;
    E_PERP = r.orthogonal_error;
    SATURATED = r.saturated || !r.xref.allFinite();
    CNF();
  }

 private:
  std::string configure() {
    if (!*QI) return "QI is FALSE";
    for (const auto& [port, v] : {std::pair{"PSI", *PSI}, std::pair{"NU", *NU}}) {
      if (!(std::isfinite(v) && v >= 0.0))
        return std::string(port) + " must be finite and not negative (it is " + std::to_string(v) +
               ")";
    }
    if (!(std::isfinite(*MAX_SPEED) && *MAX_SPEED > 0.0))
      return "MAX_SPEED must be finite and positive (it is " + std::to_string(*MAX_SPEED) + ")";
    gains_ = {*PSI, *NU, *MAX_SPEED};
    return {};
  }

  TrackingGains gains_;
  bool ready_ = false;
};

}  // namespace

void register_error_val(rt::TypeRegistry& r) {
  r.add<ErrorVal>("ERROR_VAL",
                  "pose error and reference twist with the orthogonal error (eq. 8 and 10)");
}

}  // namespace jb::blocks
