#include "jointblocks/scenario/controller_system.hpp"

#include "jointblocks/common/number_text.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>

#include "jointblocks/runtime/data_type.hpp"

namespace jb::scenario {

std::string exact_literal(double v) {
  if (std::isinf(v)) return v > 0 ? "1.0E300" : "-1.0E300";  // IEC has no infinity literal
  std::string s = shortest_text(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

namespace {

std::string list(const double* v, int n) {
  std::string s = "[";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + exact_literal(v[i]);
  return s + "]";
}
std::string vec3(const Vec3& v) {
  return list(v.data(), 3);
}
std::string pose(const Pose& p) {
  const Mat4 m = p.matrix();
  return list(m.data(), 16);
}
std::string time_literal(std::int64_t ns) {
  if (ns % 1'000'000 == 0) return "T#" + std::to_string(ns / 1'000'000) + "ms";
  if (ns % 1'000 == 0) return "T#" + std::to_string(ns / 1'000) + "us";
  return "T#" + std::to_string(ns) + "ns";
}
/// An IEC string literal: quoted, with $ escapes for quotes and dollars (the runtime's own).
std::string quoted(const std::string& s) {
  return rt::find_builtin_type("STRING")->format(&s);
}

/// Two spaces per level, as the 4diac IDE indents (tinyxml2 uses four).
class Printer : public tinyxml2::XMLPrinter {
 public:
  void PrintSpace(int depth) override {
    for (int i = 0; i < depth; ++i) Print("  ");
  }
};

struct Connection {
  std::string source, destination;
};

/// Collects the system's blocks and connections, then prints it through tinyxml2, which
/// escapes every name, comment and value (a joint named a&b"c' comes back as itself).
class Writer {
 public:
  void fb(const std::string& name, const std::string& type, int x, int y,
          const std::vector<std::pair<std::string, std::string>>& params,
          const std::string& comment = {}) {
    blocks_.push_back({name, type, x, y, params, comment});
  }
  void event(const std::string& s, const std::string& d) { events_.push_back({s, d}); }
  void data(const std::string& s, const std::string& d) { data_.push_back({s, d}); }
  void adapter(const std::string& s, const std::string& d) { adapters_.push_back({s, d}); }
  /// Places a block on a device (the default: "Controller", one device for everything).
  void place(const std::string& block, const std::string& device) { device_[block] = device; }

  std::string text(const ControllerSystemOptions& o) const {
    Printer x;
    x.PushDeclaration("xml version=\"1.0\" encoding=\"UTF-8\"");
    if (!o.comment.empty()) {
      // XML forbids "--" inside a comment (strict parsers, the 4diac IDE's among them, refuse it).
      std::string text = o.comment;
      for (auto at = text.find("--"); at != std::string::npos; at = text.find("--", at))
        text.replace(at, 2, "- -");
      if (!text.empty() && text.back() == '-') text += ' ';
      x.PushComment((" " + text + " ").c_str());
    }
    x.OpenElement("System");
    x.PushAttribute("Name", o.system.c_str());
    x.OpenElement("Application");
    x.PushAttribute("Name", o.application.c_str());
    x.OpenElement("SubAppNetwork");
    for (const Fb& b : blocks_) {
      x.OpenElement("FB");
      x.PushAttribute("Name", b.name.c_str());
      x.PushAttribute("Type", b.type.c_str());
      if (!b.comment.empty()) x.PushAttribute("Comment", b.comment.c_str());
      x.PushAttribute("x", b.x);
      x.PushAttribute("y", b.y);
      for (const auto& [p, v] : b.params) {
        x.OpenElement("Parameter");
        x.PushAttribute("Name", p.c_str());
        x.PushAttribute("Value", v.c_str());
        x.CloseElement();
      }
      x.CloseElement();
    }
    section(x, "EventConnections", events_);
    section(x, "DataConnections", data_);
    section(x, "AdapterConnections", adapters_);
    x.CloseElement();  // SubAppNetwork
    x.CloseElement();  // Application
    // Devices in the order their first block was added; each has one resource, RES.
    std::vector<std::string> devices;
    for (const Fb& b : blocks_) {
      const std::string d = device_of(b.name);
      if (std::find(devices.begin(), devices.end(), d) == devices.end()) devices.push_back(d);
    }
    for (const std::string& d : devices) {
      x.OpenElement("Device");
      x.PushAttribute("Name", d.c_str());
      x.PushAttribute("Type", "FORTE_PC");
      x.OpenElement("Resource");
      x.PushAttribute("Name", "RES");
      x.PushAttribute("Type", "EMB_RES");
      x.OpenElement("FBNetwork");
      x.OpenElement("FB");
      x.PushAttribute("Name", "START");
      x.PushAttribute("Type", "E_RESTART");
      x.PushAttribute("x", 100);
      x.PushAttribute("y", 100);
      x.CloseElement();
      bool starts = false;
      for (const Fb& b : blocks_) {
        if (device_of(b.name) != d) continue;
        x.OpenElement("FB");
        x.PushAttribute("Name", b.name.c_str());
        x.PushAttribute("Type", b.type.c_str());
        x.CloseElement();
        starts = starts || b.name == "SIM";
      }
      if (starts) section(x, "EventConnections", {{"START.COLD", "SIM.INIT"}});
      x.CloseElement();  // FBNetwork
      x.CloseElement();  // Resource
      x.CloseElement();  // Device
    }
    for (const Fb& b : blocks_) {
      x.OpenElement("Mapping");
      x.PushAttribute("From", (o.application + "." + b.name).c_str());
      x.PushAttribute("To", (device_of(b.name) + ".RES." + b.name).c_str());
      x.CloseElement();
    }
    x.CloseElement();  // System
    return x.CStr();
  }

 private:
  struct Fb {
    std::string name, type;
    int x, y;
    std::vector<std::pair<std::string, std::string>> params;
    std::string comment;
  };
  static void section(Printer& x, const char* tag, const std::vector<Connection>& list) {
    if (list.empty()) return;
    x.OpenElement(tag);
    for (const Connection& c : list) {
      x.OpenElement("Connection");
      x.PushAttribute("Source", c.source.c_str());
      x.PushAttribute("Destination", c.destination.c_str());
      x.CloseElement();
    }
    x.CloseElement();
  }
  std::string device_of(const std::string& block) const {
    auto it = device_.find(block);
    return it == device_.end() ? "Controller" : it->second;
  }
  std::vector<Fb> blocks_;
  std::vector<Connection> events_, data_, adapters_;
  std::map<std::string, std::string> device_;
};

/// A JOINT_MODULE's parameters: its joint (DH row or frames), its link, its limits and the
/// controller's gains, every number written to the last bit.
std::vector<std::pair<std::string, std::string>> joint_module_parameters(
    const Chain& chain, int i, bool dh, const std::string& dt, const ControllerSystemOptions& o) {
  const JointModel& j = chain.joints[static_cast<std::size_t>(i)];
  std::vector<std::pair<std::string, std::string>> p;
  p.emplace_back("IS_REVOLUTE", j.is_revolute() ? "TRUE" : "FALSE");
  if (dh) {
    const DhParameters& r = chain.dh_rows[static_cast<std::size_t>(i)];
    p.emplace_back("KIND", "'DH'");
    p.emplace_back("THETA", exact_literal(r.theta));
    p.emplace_back("D", exact_literal(r.d));
    p.emplace_back("A", exact_literal(r.a));
    p.emplace_back("ALPHA", exact_literal(r.alpha));
  } else {
    p.emplace_back("KIND", "'FRAMES'");
    p.emplace_back("BEFORE", pose(j.before));
    p.emplace_back("AFTER", pose(j.after));
  }
  const Mat3& I = j.link.inertia;
  const double inertia[6] = {I(0, 0), I(0, 1), I(0, 2), I(1, 1), I(1, 2), I(2, 2)};
  p.emplace_back("MASS", exact_literal(j.link.mass));
  p.emplace_back("COM", vec3(j.link.com));
  p.emplace_back("INERTIA", list(inertia, 6));
  p.emplace_back("Q_MIN", exact_literal(j.limits.lower));
  p.emplace_back("Q_MAX", exact_literal(j.limits.upper));
  p.emplace_back("QD_MAX", exact_literal(j.limits.velocity));
  p.emplace_back("TAU_MAX", exact_literal(j.limits.effort));
  p.emplace_back("LAMBDA", exact_literal(o.lambda));
  p.emplace_back("THRESHOLD", exact_literal(o.threshold));
  p.emplace_back("DRIVE", quoted(o.drive));
  p.emplace_back("JOINT", std::to_string(i + 1));
  p.emplace_back("DT", dt);
  p.emplace_back("KD", exact_literal(o.kd));
  return p;
}

/// The controller's connections: the initialisation chain, the cycle from the simulator's
/// tick, and the adapters between neighbours only.
void connect_controller(Writer& w, int n) {
  std::vector<std::string> joints;
  for (int i = 0; i < n; ++i) joints.push_back("J" + std::to_string(i + 1));
  // Initialisation, in a chain: each block only if the one before succeeded (QI <- QO); the
  // last one's QO lets the simulator start.
  std::vector<std::string> init = {"SIM"};
  init.insert(init.end(), joints.begin(), joints.end());
  init.insert(init.end(), {"PLAN", "ERR", "FIRST"});
  for (std::size_t k = 0; k + 1 < init.size(); ++k) {
    w.event(init[k] + ".INITO", init[k + 1] + ".INIT");
    w.data(init[k] + ".QO", init[k + 1] + ".QI");
  }
  w.event("FIRST.INITO", "SIM.START");
  w.data("FIRST.QO", "SIM.GO");
  // The cycle: the simulator's tick starts the backward phase at the tip.
  w.event("SIM.CYCLE", "LAST.KIN_BW");
  w.event("FIRST.POSE_REQ", "PLAN.REQ");
  w.data("FIRST.POSE", "PLAN.POSE");
  w.data("FIRST.POSE", "ERR.POSE");
  w.event("PLAN.CNF", "ERR.REQ");
  for (const char* port : {"XD", "XD_DOT", "LINE_O", "LINE_D"})
    w.data(std::string("PLAN.") + port, std::string("ERR.") + port);
  w.event("ERR.CNF", "FIRST.ERR");
  w.data("ERR.XREF", "FIRST.XREF");
  w.event("LAST.RING", "FIRST.RING");
  w.data("LAST.EPS_N", "FIRST.EPS_N");
  for (const auto& j : joints) w.event(j + ".TORQUE_SET", "SIM.TORQUE");
  // Neighbours only: one kinematics and one dynamics adapter connection per pair.
  std::vector<std::string> chain_order = {"FIRST"};
  chain_order.insert(chain_order.end(), joints.begin(), joints.end());
  chain_order.push_back("LAST");
  for (std::size_t k = 0; k + 1 < chain_order.size(); ++k) {
    w.adapter(chain_order[k] + ".Tip", chain_order[k + 1] + ".Base");
    w.adapter(chain_order[k] + ".DynTip", chain_order[k + 1] + ".DynBase");
  }
}

}  // namespace

std::string controller_system_xml(const Chain& chain, const ControllerSystemOptions& o) {
  const int n = chain.size();
  const bool dh = static_cast<int>(chain.dh_rows.size()) == n;
  Writer w;
  std::string q0;
  for (std::size_t i = 0; i < o.q0.size(); ++i) q0 += (i ? " " : "") + exact_literal(o.q0[i]);
  std::string qd0;
  for (std::size_t i = 0; i < o.qd0.size(); ++i) qd0 += (i ? " " : "") + exact_literal(o.qd0[i]);
  std::string points;
  for (std::size_t i = 0; i < o.points.size(); ++i) {
    const Vec3& p = o.points[i];
    points += (i ? "; " : "") + exact_literal(p.x()) + " " + exact_literal(p.y()) + " " +
              exact_literal(p.z());
  }
  std::string durations;
  for (std::size_t i = 0; i < o.durations.size(); ++i)
    durations += (i ? "; " : "") + exact_literal(o.durations[i]);
  const std::string dt = time_literal(o.dt_ns);

  std::vector<std::pair<std::string, std::string>> sim = {{"DRIVE", quoted(o.drive)},
                                                          {"MODEL", quoted(o.model)}};
  if (!o.base_link.empty()) sim.emplace_back("BASE", quoted(o.base_link));
  if (!o.tip_link.empty()) sim.emplace_back("TIP", quoted(o.tip_link));
  sim.emplace_back("Q0", quoted(q0));
  // Only where the arm starts moving (a re-formed arm): an arm at rest writes what it always did.
  if (!qd0.empty()) sim.emplace_back("QD0", quoted(qd0));
  sim.insert(sim.end(),
             {{"DT", dt}, {"CYCLES", std::to_string(o.cycles)}, {"GRAVITY", vec3(o.gravity)}});
  if (o.paced) sim.emplace_back("PACED", "TRUE");
  w.fb("SIM", "SIM_CONTROL", 300, 100, sim,
       "the simulated arm, stepped once all torques of a cycle are written");
  w.fb("PLAN", "PATH_PLANNER", 300, 600,
       {{"POINTS", quoted(points)},
        {"DURATIONS", quoted(durations)},
        {"LAW", quoted(o.law)},
        {"DT", dt}},
       "one waypoint per cycle");
  w.fb("ERR", "ERROR_VAL", 900, 600,
       {{"PSI", exact_literal(o.psi)},
        {"NU", exact_literal(o.nu)},
        {"MAX_SPEED", exact_literal(o.max_speed)}},
       "reference twist with the orthogonal error");
  std::vector<std::pair<std::string, std::string>> first{
      {"ITERATIONS", std::to_string(o.iterations)},
      {"MODE", quoted(o.mode)},
      {"GRAVITY", vec3(o.gravity)}};
  // Both delimiters take the task: LAST_LINK starts the backward phase from it, FIRST_LINK's
  // folded start needs weights other than 0/1.
  if (o.task != Vec6::Ones()) first.emplace_back("TASK", list(o.task.data(), 6));
  w.fb("FIRST", "FIRST_LINK", 1500, 300, first);
  for (int i = 0; i < n; ++i) {
    const std::string name = "J" + std::to_string(i + 1);
    const std::vector<std::pair<std::string, std::string>> p =
        joint_module_parameters(chain, i, dh, dt, o);
    const std::string joint_name =
        static_cast<std::size_t>(i) < chain.joint_names.size() ? chain.joint_names[i] : name;
    w.fb(name, "JOINT_MODULE", 2100 + 700 * i, 300, p, "joint " + joint_name);
  }
  std::vector<std::pair<std::string, std::string>> last;
  if (o.task != Vec6::Ones()) last.emplace_back("TASK", list(o.task.data(), 6));
  w.fb("LAST", "LAST_LINK", 2100 + 700 * n, 300, last);
  if (o.devices == DeviceLayout::PerJoint) {
    // The paper's distribution: every joint module on a device of its own (FIRST_LINK with the
    // first joint, LAST_LINK with the last), the path planner and the reference on one, the
    // simulator (the drives) on one.
    w.place("SIM", "Sim");
    w.place("PLAN", "Task");
    w.place("ERR", "Task");
    for (int i = 0; i < n; ++i)
      w.place("J" + std::to_string(i + 1), "Joint" + std::to_string(i + 1));
    w.place("FIRST", "Joint1");
    w.place("LAST", "Joint" + std::to_string(n));
  }

  connect_controller(w, n);
  return w.text(o);
}

}  // namespace jb::scenario
