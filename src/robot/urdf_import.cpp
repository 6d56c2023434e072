#include "jointblocks/robot/urdf_import.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

namespace jb {

namespace {

/// Links and joints of one URDF (a bound on the work a file can ask for; real arms have tens).
constexpr int kMaxUrdfElements = 10000;

/// Collects what urdfdom reports through console_bridge while one parse runs, so that its
/// reason for rejecting a file reaches our message instead of stderr.
class CapturedConsole : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!text_.empty()) text_ += "; ";
      text_ += text;
    }
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

Pose to_pose(const urdf::Pose& p) {
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  Pose out;
  out.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  out.p = Vec3(p.position.x, p.position.y, p.position.z);
  return out;
}

/// A link's own mass properties in its link frame; false if it has no <inertial>.
bool own_inertial(const urdf::Link& link, LinkInertial& out) {
  if (!link.inertial) return false;
  const urdf::Inertial& in = *link.inertial;
  LinkInertial l;
  l.mass = in.mass;
  l.com = Vec3::Zero();
  l.inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  out = transform_inertial(l, to_pose(in.origin));
  return true;
}

struct Folded {
  LinkInertial inertial;
  bool any = false;  ///< at least one <inertial> was found
};

/// Mass properties of `link` and everything attached to it by fixed joints, except the child
/// `skip` (the next link of the chain), in `link`'s frame.
void fold_fixed_subtree(const urdf::Link& link, const std::string& skip, Folded& acc,
                        const Pose& to_frame) {
  LinkInertial own;
  if (own_inertial(link, own)) {
    acc.inertial = acc.any ? combine_inertials(acc.inertial, transform_inertial(own, to_frame))
                           : transform_inertial(own, to_frame);
    acc.any = true;
  }
  for (const auto& child : link.child_links) {
    if (child->name == skip) continue;
    const auto& pj = child->parent_joint;
    if (pj && pj->type == urdf::Joint::FIXED) {
      fold_fixed_subtree(*child, "", acc, to_frame * to_pose(pj->parent_to_joint_origin_transform));
    }
  }
}

std::string joint_type_name(int t) {
  switch (t) {
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

bool is_leaf(const urdf::Link& link) {
  return link.child_links.empty();
}

/// What urdfdom is not trusted with, checked on the parsed file first (which also gives the
/// line): urdfdom reads a <mass value="nan"> as 0 without a word, and leaks a model whose joints
/// do not form a tree of the file's links.
std::string check_before_urdfdom(const tinyxml2::XMLDocument& doc, const std::string& where) {
  const tinyxml2::XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) return where + ": not a valid URDF (no <robot> element)";
  int elements = 0;
  for (auto* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    if (++elements > kMaxUrdfElements)
      return where + ":" + std::to_string(e->GetLineNum()) + ": more than " +
             std::to_string(kMaxUrdfElements) + " links and joints, the most this importer reads";
  }
  // The joints must form a tree of the file's links: urdfdom leaks the links of a cycle (they
  // own each other) and a model whose joint names a link that is not there, so such files are
  // refused here, before it sees them.
  std::set<std::string> links;
  for (auto* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    if (const char* n = link->Attribute("name")) links.insert(n);
  }
  std::map<std::string, std::string> parent_of;  // child link -> parent link
  for (auto* joint = robot->FirstChildElement("joint"); joint;
       joint = joint->NextSiblingElement("joint")) {
    const auto* parent = joint->FirstChildElement("parent");
    const auto* child = joint->FirstChildElement("child");
    const char* p = parent ? parent->Attribute("link") : nullptr;
    const char* c = child ? child->Attribute("link") : nullptr;
    const char* jn = joint->Attribute("name");
    const std::string at =
        where + ":" + std::to_string(joint->GetLineNum()) + ": joint '" + (jn ? jn : "?") + "': ";
    if (!p || !c) return at + "needs <parent link=\"...\"/> and <child link=\"...\"/>";
    if (parent->NextSiblingElement("parent") || child->NextSiblingElement("child"))
      return at + "has more than one <parent> or <child>";
    for (const char* l : {p, c}) {
      if (!links.count(l)) return at + "link '" + std::string(l) + "' is not defined";
    }
    if (!parent_of.emplace(c, p).second)
      return at + "link '" + std::string(c) +
             "' already has a parent joint (the links must form a tree)";
  }
  for (const auto& [child, parent] : parent_of) {
    std::string at = parent;
    for (std::size_t steps = 0; parent_of.count(at); ++steps) {
      at = parent_of.at(at);
      if (at == child || steps > parent_of.size())
        return where + ": the joints form a loop through link '" + child +
               "' (the links must form a tree)";
    }
  }
  auto finite = [](const char* text) {
    if (!text) return false;
    char* end = nullptr;
    const double v = std::strtod(text, &end);
    while (end && *end == ' ') ++end;
    return end && *end == '\0' && end != text && std::isfinite(v);
  };
  for (auto* link = robot->FirstChildElement("link"); link;
       link = link->NextSiblingElement("link")) {
    const char* name = link->Attribute("name");
    const auto* inertial = link->FirstChildElement("inertial");
    if (!inertial) continue;
    const std::string at = where + ":" + std::to_string(inertial->GetLineNum()) + ": link '" +
                           (name ? name : "?") + "': ";
    const auto* mass = inertial->FirstChildElement("mass");
    if (!mass) return at + "<inertial> has no <mass>";
    if (!finite(mass->Attribute("value"))) {
      const char* v = mass->Attribute("value");
      return at + "mass '" + (v ? v : "") + "' is not a finite number";
    }
    const auto* inertia = inertial->FirstChildElement("inertia");
    if (!inertia) return at + "<inertial> has no <inertia>";
    for (const char* attr : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) {
      if (!finite(inertia->Attribute(attr))) {
        const char* v = inertia->Attribute(attr);
        return at + "inertia " + attr + " '" + (v ? v : "") + "' is not a finite number";
      }
    }
  }
  return {};
}

/// The document checked (check_before_urdfdom), then parsed by urdfdom.
Result<urdf::ModelInterfaceSharedPtr> parse_with_urdfdom(const std::string& xml,
                                                         const std::string& where) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    return Error{where + ":" + std::to_string(doc.ErrorLineNum()) + ": not a valid URDF (" +
                 doc.ErrorStr() + ")"};
  }
  if (std::string problem = check_before_urdfdom(doc, where); !problem.empty()) {
    return Error{problem};
  }
  // urdfdom parses with another XML library (TinyXML): give it the document as tinyxml2 read
  // it, printed again, so that what was checked is what it sees.
  tinyxml2::XMLPrinter printed;
  doc.Print(&printed);
  const std::string normalised = printed.CStr();
  urdf::ModelInterfaceSharedPtr model;
  {
    // console_bridge's handler is process-global: serialise parses.
    static std::mutex console_mutex;
    std::lock_guard lock(console_mutex);
    CapturedConsole console;
    console_bridge::useOutputHandler(&console);
    try {
      model = urdf::parseURDF(normalised);
    } catch (const std::exception& e) {
      model.reset();
      console.log(e.what(), console_bridge::CONSOLE_BRIDGE_LOG_ERROR, "", 0);
    }
    console_bridge::restorePreviousOutputHandler();
    if (!model) {
      return Error{where + ": not a valid URDF" +
                   (console.text().empty() ? std::string() : " (" + console.text() + ")")};
    }
  }
  return model;
}

/// The base and tip links (the options', else the root and the one leaf) and the joints from
/// the one down to the other.
struct JointPath {
  std::string base_name;
  urdf::LinkConstSharedPtr tip;
  std::vector<urdf::JointConstSharedPtr> joints;
};
Result<JointPath> joint_path(const urdf::ModelInterface& m, const UrdfChainOptions& options,
                             const std::string& where) {
  const urdf::LinkConstSharedPtr root = m.getRoot();
  if (!root) return Error{where + ": the URDF has no root link"};
  std::string base_name = options.base_link.empty() ? root->name : options.base_link;
  const urdf::LinkConstSharedPtr base = m.getLink(base_name);
  if (!base) return Error{where + ": no link named '" + base_name + "' (base)"};

  urdf::LinkConstSharedPtr tip;
  if (options.tip_link.empty()) {
    std::vector<std::string> leaves;
    std::function<void(const urdf::Link&)> walk = [&](const urdf::Link& l) {
      if (is_leaf(l)) leaves.push_back(l.name);
      for (const auto& c : l.child_links) walk(*c);
    };
    walk(*base);
    if (leaves.size() != 1) {
      std::string list;
      for (const auto& l : leaves) list += (list.empty() ? "" : ", ") + l;
      return Error{where + ": the tree below '" + base_name +
                   "' is not a chain: it branches into " + std::to_string(leaves.size()) +
                   " leaves (" + list + "); name the tip link (--tip)"};
    }
    tip = m.getLink(leaves.front());
  } else {
    tip = m.getLink(options.tip_link);
    if (!tip) return Error{where + ": no link named '" + options.tip_link + "' (tip)"};
  }

  // Path of joints from base down to tip.
  std::vector<urdf::JointConstSharedPtr> path;
  for (urdf::LinkConstSharedPtr l = tip; l->name != base_name;) {
    if (!l->parent_joint) {
      return Error{where + ": link '" + tip->name + "' is not below link '" + base_name + "'"};
    }
    path.push_back(l->parent_joint);
    l = m.getLink(l->parent_joint->parent_link_name);
  }
  std::reverse(path.begin(), path.end());
  return JointPath{base_name, tip, std::move(path)};
}

}  // namespace

Result<Chain> parse_urdf_chain(const std::string& xml, const std::string& where,
                               const UrdfChainOptions& options) {
  auto parsed = parse_with_urdfdom(xml, where);
  if (!parsed) return parsed.error();
  const urdf::ModelInterfaceSharedPtr model = *parsed;
  auto found = joint_path(*model, options, where);
  if (!found) return found.error();
  const std::string& base_name = found->base_name;
  const urdf::LinkConstSharedPtr tip = found->tip;
  const std::vector<urdf::JointConstSharedPtr>& path = found->joints;

  Chain chain;
  chain.name = model->getName();
  chain.base_link = base_name;
  chain.tip_link = tip->name;

  // `pending` maps the current URDF link frame into the frame the next movable joint's origin
  // is expressed in (F_0 before the first movable joint, else the last movable child frame).
  Pose pending = Pose::identity();
  Folded moving;            // mass properties riding on the current moving link, in its frame
  std::string moving_link;  // the link whose inertial was required
  auto finish_link = [&](void) -> Result<bool> {
    if (chain.joints.empty()) return true;  // the base carries it: no dynamics needed
    if (!moving.any) {
      // URDF allows it (tool frames, sensor mounts); KDL, Pinocchio and ROS take it as
      // massless, and so does this importer: zero mass, zero inertia.
      chain.notes.push_back("link '" + moving_link + "' (moved by joint '" +
                            chain.joint_names.back() +
                            "') has no <inertial> here or on links fixed to it: taken as massless");
      chain.joints.back().link = LinkInertial{};
    } else {
      chain.joints.back().link = moving.inertial;
    }
    return true;
  };

  for (std::size_t k = 0; k < path.size(); ++k) {
    const urdf::Joint& J = *path[k];
    const urdf::LinkConstSharedPtr child = model->getLink(J.child_link_name);
    const std::string next_on_path = k + 1 < path.size() ? path[k + 1]->child_link_name : "";
    const Pose origin = to_pose(J.parent_to_joint_origin_transform);
    if (J.type == urdf::Joint::FIXED) {
      pending = pending * origin;
      if (!chain.joints.empty()) fold_fixed_subtree(*child, next_on_path, moving, pending);
      continue;
    }
    JointType type;
    if (J.type == urdf::Joint::REVOLUTE || J.type == urdf::Joint::CONTINUOUS) {
      type = JointType::Revolute;
    } else if (J.type == urdf::Joint::PRISMATIC) {
      type = JointType::Prismatic;
    } else {
      return Error{where + ": joint '" + J.name + "' is of type " + joint_type_name(J.type) +
                   "; only revolute, continuous, prismatic and fixed joints are supported"};
    }
    const Vec3 axis(J.axis.x, J.axis.y, J.axis.z);
    if (!(axis.norm() > 1e-12) || !axis.allFinite()) {
      return Error{where + ": joint '" + J.name + "' has a zero or invalid axis"};
    }
    if (auto r = finish_link(); !r) return r.error();

    JointLimits limits;
    if (J.limits && J.type != urdf::Joint::CONTINUOUS) {
      limits.lower = J.limits->lower;
      limits.upper = J.limits->upper;
    }
    if (J.limits) {
      if (J.limits->velocity > 0) limits.velocity = J.limits->velocity;
      if (J.limits->effort > 0) limits.effort = J.limits->effort;
    }
    chain.joints.push_back(joint_from_origin_axis(type, pending * origin, axis, {}, limits));
    chain.joint_names.push_back(J.name);
    chain.link_names.push_back(child->name);
    pending = Pose::identity();
    moving = Folded{};
    moving_link = child->name;
    fold_fixed_subtree(*child, next_on_path, moving, Pose::identity());
  }
  if (chain.joints.empty()) {
    return Error{where + ": no movable joint between '" + base_name + "' and '" + tip->name + "'"};
  }
  if (auto r = finish_link(); !r) return r.error();

  // Fixed joints after the last movable one: F_n becomes the tip link's frame.
  JointModel& last = chain.joints.back();
  last.after = last.after * pending;
  last.link = transform_inertial(last.link, pending.inverse());

  if (auto v = validate_chain(chain, where); !v) return v.error();
  return chain;
}

Result<Chain> load_urdf_chain(const std::string& path, const UrdfChainOptions& options) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open the file"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_urdf_chain(ss.str(), path, options);
}

}  // namespace jb
