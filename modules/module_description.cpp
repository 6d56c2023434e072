#include "jointblocks/modules/module_description.hpp"

#include "jointblocks/common/number_text.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace jb::modules {

namespace {

using tinyxml2::XMLElement;

/// A module file is a few hundred bytes; anything far larger is not one (and is not read).
constexpr std::size_t kMaxModuleBytes = 1 << 20;
constexpr std::size_t kMaxIdLength = 64;
constexpr std::size_t kMaxVisuals = 64;
constexpr std::size_t kMaxOutputs = 16;

/// Where a field was read, for messages: the file and the line of its element.
struct At {
  std::string where;
  std::string id;
  std::string at(int line) const {
    std::string s = where;
    if (line > 0) s += ":" + std::to_string(line);
    return s + (id.empty() ? std::string(": ") : ": module '" + id + "': ");
  }
};

/// Thrown while one file is parsed; parse_module turns it into an Error.
struct Bad {
  std::string message;
};

/// `count` finite numbers separated by blanks, the whole text used.
std::vector<double> numbers(const char* text, std::size_t count, const std::string& field,
                            const At& at, int line) {
  std::vector<double> out;
  const char* p = text;
  const char* end = text + std::strlen(text);
  while (p < end) {
    while (p < end && std::isspace(static_cast<unsigned char>(*p))) ++p;
    if (p == end) break;
    double v = 0.0;
    const auto r = std::from_chars(p, end, v);
    if (r.ec != std::errc() || !std::isfinite(v)) {
      throw Bad{at.at(line) + field + " '" + text + "' is not " +
                (count == 1 ? "a finite number" : std::to_string(count) + " finite numbers")};
    }
    out.push_back(v);
    p = r.ptr;
  }
  if (out.size() != count) {
    throw Bad{at.at(line) + field + " '" + text + "' has " + std::to_string(out.size()) +
              " numbers, not " + std::to_string(count)};
  }
  return out;
}

const char* required_attribute(const XMLElement& e, const char* name, const std::string& field,
                               const At& at) {
  const char* v = e.Attribute(name);
  if (!v) throw Bad{at.at(e.GetLineNum()) + field + " is missing"};
  return v;
}

double number(const XMLElement& e, const char* name, const std::string& field, const At& at) {
  return numbers(required_attribute(e, name, field, at), 1, field, at, e.GetLineNum())[0];
}

Vec3 vec3(const XMLElement& e, const char* name, const std::string& field, const At& at) {
  const auto v = numbers(required_attribute(e, name, field, at), 3, field, at, e.GetLineNum());
  return Vec3(v[0], v[1], v[2]);
}

/// The one child `name` of `parent`; nullptr if it is optional and absent.
const XMLElement* child(const XMLElement& parent, const char* name, const std::string& field,
                        const At& at, bool required) {
  const XMLElement* e = parent.FirstChildElement(name);
  if (!e && required) {
    throw Bad{at.at(parent.GetLineNum()) + field + " is missing (<" + name + "> in <" +
              parent.Name() + ">)"};
  }
  if (e && e->NextSiblingElement(name)) {
    throw Bad{at.at(e->NextSiblingElement(name)->GetLineNum()) + field + " is given twice"};
  }
  return e;
}

/// Every child element of `e` must be one of `known`: a misspelt field is an error, not a
/// default silently used.
void only_children(const XMLElement& e, std::initializer_list<const char*> known, const At& at) {
  for (const XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement()) {
    bool ok = false;
    for (const char* k : known) ok = ok || std::strcmp(c->Name(), k) == 0;
    if (!ok) {
      std::string list;
      for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + "<" + k + ">";
      throw Bad{at.at(c->GetLineNum()) + "unknown element <" + c->Name() + "> in <" + e.Name() +
                "> (it may hold " + list + ")"};
    }
  }
}

Origin origin_of(const XMLElement* parent, const std::string& field, const At& at) {
  Origin o;
  if (!parent) return o;
  const XMLElement* e = child(*parent, "origin", field, at, false);
  if (!e) return o;
  if (e->Attribute("xyz")) o.xyz = vec3(*e, "xyz", field + " xyz", at);
  if (e->Attribute("rpy")) o.rpy = vec3(*e, "rpy", field + " rpy", at);
  return o;
}

void read_joint(const XMLElement& module, ModuleDescription& m, const At& at) {
  const XMLElement& joint = *child(module, "joint", "joint", at, true);
  only_children(joint, {"origin", "axis", "limit"}, at);
  const char* name = joint.Attribute("name");
  m.joint_name = name ? name : m.id;
  const std::string type = required_attribute(joint, "type", "joint type", at);
  if (type == "revolute") {
    m.type = JointType::Revolute;
  } else if (type == "continuous") {
    m.type = JointType::Revolute;
    m.continuous = true;
  } else if (type == "prismatic") {
    m.type = JointType::Prismatic;
  } else {
    throw Bad{at.at(joint.GetLineNum()) + "joint type '" + type +
              "' is not a joint type a module can have (revolute, continuous, prismatic)"};
  }
  m.origin = origin_of(&joint, "joint origin", at);
  m.axis = vec3(*child(joint, "axis", "joint axis", at, true), "xyz", "joint axis", at);
  const XMLElement& limit = *child(joint, "limit", "joint limit", at, true);
  if (!m.continuous) {
    m.limits.lower = number(limit, "lower", "joint limit lower", at);
    m.limits.upper = number(limit, "upper", "joint limit upper", at);
  }
  m.limits.velocity = number(limit, "velocity", "joint limit velocity", at);
  m.limits.effort = number(limit, "effort", "joint limit effort", at);
}

void read_link(const XMLElement& module, ModuleDescription& m, const At& at) {
  const XMLElement& link = *child(module, "link", "link", at, true);
  only_children(link, {"inertial", "visual"}, at);
  const char* name = link.Attribute("name");
  m.link_name = name ? name : m.id;
  const XMLElement& inertial = *child(link, "inertial", "link inertial", at, true);
  only_children(inertial, {"origin", "mass", "inertia"}, at);
  m.inertial_origin = origin_of(&inertial, "link inertial origin", at);
  m.mass = number(*child(inertial, "mass", "link mass", at, true), "value", "link mass", at);
  const XMLElement& inertia = *child(inertial, "inertia", "link inertia", at, true);
  const char* names[] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  for (std::size_t k = 0; k < 6; ++k) {
    m.inertia[k] = number(inertia, names[k], std::string("link inertia ") + names[k], at);
  }
  for (const XMLElement* v = link.FirstChildElement("visual"); v;
       v = v->NextSiblingElement("visual")) {
    if (m.visuals.size() == kMaxVisuals) {
      throw Bad{at.at(v->GetLineNum()) + "more than " + std::to_string(kMaxVisuals) +
                " <visual> elements"};
    }
    tinyxml2::XMLPrinter printer(nullptr, true);
    v->Accept(&printer);
    m.visuals.push_back(Visual{printer.CStr()});
  }
}

void read_outputs(const XMLElement& module, ModuleDescription& m, const At& at) {
  std::set<std::string> names;
  for (const XMLElement* o = module.FirstChildElement("output"); o;
       o = o->NextSiblingElement("output")) {
    only_children(*o, {"origin"}, at);
    ModuleOutput out;
    out.name = required_attribute(*o, "name", "output name", at);
    if (!is_module_id(out.name)) {
      throw Bad{at.at(o->GetLineNum()) + "output name '" + out.name +
                "' is not a name (letters, digits, '_', '-', '.')"};
    }
    if (!names.insert(out.name).second) {
      throw Bad{at.at(o->GetLineNum()) + "two outputs are named '" + out.name + "'"};
    }
    if (m.outputs.size() == kMaxOutputs) {
      throw Bad{at.at(o->GetLineNum()) + "more than " + std::to_string(kMaxOutputs) + " outputs"};
    }
    out.origin = origin_of(o, "output '" + out.name + "' origin", at);
    m.outputs.push_back(std::move(out));
  }
  if (m.outputs.empty()) {
    throw Bad{at.at(module.GetLineNum()) + "output is missing: a module has at least one <output>"};
  }
}

std::string check_inertia(const ModuleDescription& m) {
  if (!(m.mass > 0.0)) {
    return "link mass " + shortest_text(m.mass) + " kg is not positive (a module has mass)";
  }
  // The chain's own rule (src/robot/chain.cpp), and positive definite: a module has a body.
  const std::string problem = inertial_problem(m.link_inertial(), true);
  return problem.empty() ? problem : "link " + problem;
}

void check_values(const ModuleDescription& m, const At& at) {
  if (m.format != kModuleFormat) {
    throw Bad{at.at(0) + "format " + std::to_string(m.format) +
              " is not supported (this jb reads " + std::to_string(kModuleFormat) + ")"};
  }
  if (!is_module_id(m.id) || m.id == kBaseId) {
    throw Bad{at.at(0) + "id '" + m.id + "' is not an identifier (1 to " +
              std::to_string(kMaxIdLength) + " letters, digits, '_', '-', '.'; not '" + kBaseId +
              "')"};
  }
  if (!is_module_id(m.attach_to)) {
    throw Bad{at.at(0) + "attach to '" + m.attach_to + "' is not a module identifier or '" +
              kBaseId + "'"};
  }
  if (m.attach_to == m.id) throw Bad{at.at(0) + "attach to: the module attaches to itself"};
  if (m.joint_name.empty() || m.link_name.empty()) {
    throw Bad{at.at(0) + "joint name and link name must not be empty"};
  }
  auto finite = [](const Origin& o) { return o.xyz.allFinite() && o.rpy.allFinite(); };
  if (!finite(m.origin) || !finite(m.inertial_origin) || !m.axis.allFinite()) {
    throw Bad{at.at(0) + "joint origin, axis and inertial origin must be finite"};
  }
  if (!(m.axis.norm() > 1e-9)) throw Bad{at.at(0) + "joint axis is zero"};
  if (!m.continuous) {
    if (!std::isfinite(m.limits.lower) || !std::isfinite(m.limits.upper) ||
        !(m.limits.lower <= m.limits.upper)) {
      throw Bad{at.at(0) + "joint limit lower " + shortest_text(m.limits.lower) + " and upper " +
                shortest_text(m.limits.upper) + " are not an interval"};
    }
  }
  if (!(m.limits.velocity > 0.0) || !std::isfinite(m.limits.velocity)) {
    throw Bad{at.at(0) + "joint limit velocity " + shortest_text(m.limits.velocity) +
              " is not a positive rate"};
  }
  if (!(m.limits.effort > 0.0) || !std::isfinite(m.limits.effort)) {
    throw Bad{at.at(0) + "joint limit effort " + shortest_text(m.limits.effort) +
              " is not a positive torque or force"};
  }
  for (double v : m.inertia) {
    if (!std::isfinite(v)) throw Bad{at.at(0) + "link inertia is not finite"};
  }
  if (std::string problem = check_inertia(m); !problem.empty()) throw Bad{at.at(0) + problem};
  if (m.outputs.empty()) throw Bad{at.at(0) + "output is missing: a module has at least one"};
  for (const auto& o : m.outputs) {
    if (!finite(o.origin)) throw Bad{at.at(0) + "output '" + o.name + "' origin is not finite"};
  }
}

ModuleDescription read(const std::string& text, const std::string& where) {
  if (text.size() > kMaxModuleBytes) {
    throw Bad{where + ": " + std::to_string(text.size()) +
              " bytes is not a module description (at most " + std::to_string(kMaxModuleBytes) +
              ")"};
  }
  tinyxml2::XMLDocument doc;
  if (doc.Parse(text.c_str(), text.size()) != tinyxml2::XML_SUCCESS) {
    throw Bad{where + ":" + std::to_string(doc.ErrorLineNum()) + ": not a module description (" +
              doc.ErrorStr() + ")"};
  }
  const XMLElement* module = doc.RootElement();
  if (!module || std::strcmp(module->Name(), "module") != 0) {
    throw Bad{where + ": not a module description (the root element is not <module>)"};
  }
  At at{where, {}};
  ModuleDescription m;
  const char* format = required_attribute(*module, "format", "format", at);
  const auto f = numbers(format, 1, "format", at, module->GetLineNum())[0];
  if (f != kModuleFormat) {
    throw Bad{at.at(module->GetLineNum()) + "format " + format +
              " is not supported (this jb reads " + std::to_string(kModuleFormat) + ")"};
  }
  m.id = required_attribute(*module, "id", "id", at);
  at.id = m.id;
  only_children(*module, {"attach", "joint", "link", "output"}, at);
  const XMLElement& attach = *child(*module, "attach", "attach", at, true);
  m.attach_to = required_attribute(attach, "to", "attach to", at);
  if (const char* o = attach.Attribute("output")) m.attach_output = o;
  read_joint(*module, m, at);
  read_link(*module, m, at);
  read_outputs(*module, m, at);
  return m;
}

}  // namespace

bool is_module_id(const std::string& s) {
  if (s.empty() || s.size() > kMaxIdLength) return false;
  for (char c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') {
      return false;
    }
  }
  return true;
}

Pose Origin::pose() const {
  Pose p;
  p.R = rpy_to_matrix(rpy.x(), rpy.y(), rpy.z());
  p.p = xyz;
  return p;
}

Origin Origin::of(const Pose& pose) {
  // R = Rz(yaw) Ry(pitch) Rx(roll); at pitch = +-pi/2 only roll - yaw (or roll + yaw) is
  // defined, and roll is taken as 0.
  const Mat3& R = pose.R;
  Origin o;
  o.xyz = pose.p;
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  if (std::abs(R(2, 0)) < 1.0 - 1e-12) {
    o.rpy = Vec3(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
  } else {
    o.rpy = Vec3(0.0, pitch, std::atan2(-R(0, 1), R(1, 1)));
  }
  return o;
}

const ModuleOutput* ModuleDescription::output(const std::string& name) const {
  if (outputs.empty()) return nullptr;
  if (name.empty()) return &outputs.front();
  for (const auto& o : outputs) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

LinkInertial ModuleDescription::link_inertial() const {
  LinkInertial l;
  l.mass = mass;
  const auto& i = inertia;
  l.inertia << i[0], i[1], i[2], i[1], i[3], i[4], i[2], i[4], i[5];
  return transform_inertial(l, inertial_origin.pose());
}

Result<ModuleDescription> parse_module(const std::string& text, const std::string& where) {
  try {
    ModuleDescription m = read(text, where);
    check_values(m, At{where, m.id});
    return m;
  } catch (const Bad& bad) {
    return Error{bad.message};
  }
}

Result<ModuleDescription> load_module(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error{path + ": cannot open the file"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_module(ss.str(), path);
}

Result<bool> validate_module(const ModuleDescription& m, const std::string& where) {
  try {
    check_values(m, At{where, m.id});
    return true;
  } catch (const Bad& bad) {
    return Error{bad.message};
  }
}

}  // namespace jb::modules
