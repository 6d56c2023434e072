// PATH_PLANNER: the Cartesian waypoints of a path of straight segments, one per REQ (one per
// control cycle, DT apart). POINTS lists the corners in metres, "x y z; x y z; ..." (at least
// two); DURATIONS the seconds of each segment, "1.0; 0.5" (one value serves all); LAW the time
// law of every segment, 'QUINTIC' (default), 'COSINE' or 'LINEAR'. The orientation is held at the
// flange's orientation at the first REQ. Errors at INIT name the port and the value. Where it
// cannot follow the path (not initialised, a flange orientation that is no rotation) it holds
// the flange where it was, and CNF carries QO FALSE and the STATUS saying why.
#include <cmath>
#include <optional>

#include "joint_block_registry.hpp"
#include "jointblocks/robot/cartesian_path.hpp"
#include "number_list.hpp"

namespace jb::blocks {
namespace {

class PathPlanner final : public rt::Basic<PathPlanner> {
 public:
  rt::In<bool> QI{*this, "QI", "TRUE"};
  rt::In<std::string> POINTS{*this, "POINTS"};
  rt::In<std::string> DURATIONS{*this, "DURATIONS", "'1.0'"};
  rt::In<std::string> LAW{*this, "LAW", "'QUINTIC'"};
  rt::In<rt::Time> DT{*this, "DT", "T#1ms"};
  rt::EventIn INIT{*this, "INIT", {&QI, &POINTS, &DURATIONS, &LAW, &DT}};
  rt::Out<bool> QO{*this, "QO"};
  rt::Out<std::string> STATUS{*this, "STATUS"};
  rt::EventOut INITO{*this, "INITO", {&QO, &STATUS}};
  rt::In<Mat4> POSE{*this, "POSE"};
  rt::EventIn REQ{*this, "REQ", {&POSE}};
  rt::Out<Mat4> XD{*this, "XD"};
  rt::Out<Vec6> XD_DOT{*this, "XD_DOT"};
  rt::Out<Vec3> LINE_O{*this, "LINE_O"};
  rt::Out<Vec3> LINE_D{*this, "LINE_D"};
  rt::Out<double> T{*this, "T"};
  rt::Out<bool> FINISHED{*this, "FINISHED"};
  rt::EventOut CNF{*this, "CNF", {&XD, &XD_DOT, &LINE_O, &LINE_D, &T, &FINISHED, &QO, &STATUS}};

  void on(const rt::EventIn& e) override {
    if (&e == &INIT) {
      auto err = configure();
      report_init(*this, QO, STATUS, err);
      INITO();
      return;
    }
    if (!oriented_) {
      // The first request fixes the orientation to hold, in place: the path was built at INIT,
      // so the cycle allocates nothing from its first request on.
      if (!path_ || !path_->hold_orientation(Pose::from_matrix(*POSE).R)) {
        // Not initialised, or the flange's orientation is not a rotation.
        if (path_)
          STATUS = name() + ": the flange's orientation is not a rotation matrix; holding";
        else if (STATUS->empty())
          STATUS = name() + ": not initialised; holding";
        QO = false;
        path_.reset();
        hold();
        return;
      }
      oriented_ = true;
      cycle_ = 0;
    }
    const double t = static_cast<double>(cycle_) * dt_;
    const Waypoint w = path_->at(t);
    ++cycle_;
    XD = w.pose.matrix();
    XD_DOT = w.twist;
    LINE_O = w.line_origin;
    LINE_D = w.line_direction;
    T = t;
    FINISHED = w.finished;
    CNF();
  }

 private:
  std::string configure() {
    path_.reset();
    oriented_ = false;
    holding_ = false;
    if (!*QI) return "QI is FALSE";
    if (DT->ns <= 0) return "DT must be positive";
    dt_ = static_cast<double>(DT->ns) / 1e9;
    auto points = parse_number_groups(*POINTS, "POINTS", 3);
    if (!points) return points.error().message;
    if (points->size() < 2) return "POINTS needs at least two points (\"x y z; x y z\", metres)";
    auto durations = parse_number_groups(*DURATIONS, "DURATIONS", 1);
    if (!durations) return durations.error().message;
    const std::size_t n = points->size() - 1;
    if (durations->size() != 1 && durations->size() != n)
      return "DURATIONS has " + std::to_string(durations->size()) + " values for " +
             std::to_string(n) + " segments";
    TimeLaw law;
    if (*LAW == "QUINTIC")
      law = TimeLaw::Quintic;
    else if (*LAW == "COSINE")
      law = TimeLaw::Cosine;
    else if (*LAW == "LINEAR")
      law = TimeLaw::Linear;
    else
      return "LAW is '" + *LAW + "'; expected 'QUINTIC', 'COSINE' or 'LINEAR'";
    std::vector<PathSegment> segments;
    for (std::size_t i = 0; i < n; ++i) {
      PathSegment s;
      const auto& a = (*points)[i];
      const auto& b = (*points)[i + 1];
      s.from.p = Vec3(a[0], a[1], a[2]);
      s.to.p = Vec3(b[0], b[1], b[2]);
      s.duration = (*durations)[durations->size() == 1 ? 0 : i][0];
      s.law = law;
      segments.push_back(s);
    }
    // Built and validated now (durations, geometry) with the identity orientation; the first
    // REQ sets the orientation to hold.
    auto path = CartesianPath::create(std::move(segments));
    if (!path) return path.error().message;
    path_ = std::move(path).value();
    return {};
  }

  /// Holds where the flange was at the first request that could not follow a path: the
  /// waypoint is that pose at rest, and the "line" is the point itself (origin there, no
  /// direction), so ERROR_VAL's orthogonal error is the offset from the held point and pulls
  /// the flange back to it, not towards the base.
  void hold() {
    if (!holding_) {
      held_ = *POSE;
      holding_ = true;
    }
    XD = held_;
    XD_DOT = Twist::Zero();
    LINE_O = Vec3(held_.block<3, 1>(0, 3));
    LINE_D = Vec3::Zero();
    FINISHED = true;
    CNF();
  }

  void on_stop() override {
    if (holding_) log::warn(*STATUS);
  }

  std::optional<CartesianPath> path_;
  bool holding_ = false;
  Mat4 held_ = Mat4::Identity();
  bool oriented_ = false;
  double dt_ = 1e-3;
  long cycle_ = 0;
};

}  // namespace

void register_path_planner(rt::TypeRegistry& r) {
  r.add<PathPlanner>("PATH_PLANNER",
                     "waypoints of straight Cartesian segments with a smooth time law, one per "
                     "cycle");
}

}  // namespace jb::blocks
