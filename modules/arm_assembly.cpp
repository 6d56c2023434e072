// The chain the modules present form, checked, and written as URDF.
#include "jointblocks/modules/arm_assembly.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "jointblocks/common/number_text.hpp"
#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/robot/urdf_import.hpp"
#include "urdf_text.hpp"

namespace jb::modules {

namespace {

std::string named(const SourcedModule& m) {
  return "'" + m.description.id + "' (" + m.source + ")";
}

std::string id_list(const std::vector<const SourcedModule*>& ms) {
  std::string s;
  for (const auto* m : ms) s += (s.empty() ? "" : ", ") + m->description.id;
  return s;
}

/// The name of output `name` of `m` as the child gives it (empty: the first).
std::string resolved_output(const ModuleDescription& m, const std::string& name) {
  const ModuleOutput* o = m.output(name);
  return o ? o->name : name;
}

std::string output_link(const std::string& id, const std::string& output) {
  return id + "." + output;
}

using detail::triple;

std::string origin_xml(const Origin& o) {
  return "<origin xyz=\"" + triple(o.xyz) + "\" rpy=\"" + triple(o.rpy) + "\"/>";
}

/// Joint and link names become URDF names: two of one name would make the joined file invalid.
/// The links are the modules' own, the outputs' (`ID.OUTPUT`) and the base.
Result<bool> check_names(const AssembledArm& arm) {
  std::map<std::string, const SourcedModule*> joints, links;
  auto claim = [](std::map<std::string, const SourcedModule*>& names, const std::string& name,
                  const SourcedModule& m, const char* what) -> Result<bool> {
    auto [it, fresh] = names.emplace(name, &m);
    if (!fresh) {
      return Error{"modules " + named(*it->second) + " and " + named(m) + " both use the " + what +
                   " name '" + name + "': the names of an arm's joints and links differ"};
    }
    return true;
  };
  for (std::size_t k = 0; k < arm.modules.size(); ++k) {
    const SourcedModule& m = arm.modules[k];
    if (m.description.link_name == kBaseId) {
      return Error{"module " + named(m) + " names its link '" + kBaseId +
                   "', the name of the arm's base"};
    }
    if (auto r = claim(joints, m.description.joint_name, m, "joint"); !r) return r;
    if (auto r = claim(links, m.description.link_name, m, "link"); !r) return r;
    const std::string output = output_link(m.description.id, arm.outputs[k]);
    if (auto r = claim(links, output, m, "link"); !r) return r;
    if (auto r = claim(joints, output + ".mount", m, "joint"); !r) return r;
  }
  return true;
}

}  // namespace

std::string AssembledArm::tip_link() const {
  if (modules.empty()) return kBaseId;
  return output_link(modules.back().description.id, outputs.back());
}

Result<AssembledArm> assemble(const std::vector<SourcedModule>& present) {
  if (present.empty()) return Error{"no module is present"};
  std::map<std::string, const SourcedModule*> by_id;
  for (const auto& m : present) {
    auto [it, fresh] = by_id.emplace(m.description.id, &m);
    if (!fresh) {
      return Error{"modules " + named(*it->second) + " and " + named(m) +
                   " have the same identifier: each module of an arm needs its own"};
    }
  }
  // (parent id, output) -> the modules mounted there.
  std::map<std::pair<std::string, std::string>, std::vector<const SourcedModule*>> on_output;
  for (const auto& m : present) {
    const ModuleDescription& d = m.description;
    std::string output = d.attach_output;
    if (d.attach_to != kBaseId) {
      auto parent = by_id.find(d.attach_to);
      if (parent == by_id.end()) {
        std::vector<const SourcedModule*> all;
        for (const auto& p : present) all.push_back(&p);
        return Error{"module " + named(m) + " attaches to '" + d.attach_to +
                     "', which is not present: the chain has a gap (present: " + id_list(all) +
                     ")"};
      }
      const ModuleDescription& pd = parent->second->description;
      if (!pd.output(output)) {
        return Error{"module " + named(m) + " attaches to output '" + output + "' of module " +
                     named(*parent->second) + ", which has no such output"};
      }
      output = resolved_output(pd, output);
    }
    on_output[{d.attach_to, output}].push_back(&m);
  }
  std::map<std::string, std::vector<std::pair<std::string, const SourcedModule*>>> children;
  for (const auto& [where, ms] : on_output) {
    if (ms.size() > 1) {
      return Error{"modules " + id_list(ms) + " are all mounted on " +
                   (where.first == kBaseId
                        ? std::string("the base")
                        : "output '" + where.second + "' of module '" + where.first + "'") +
                   ": one output holds one module"};
    }
    children[where.first].emplace_back(where.second, ms.front());
  }
  AssembledArm arm;
  std::set<std::string> placed;
  std::string at = kBaseId;
  while (children.count(at)) {
    const auto& kids = children.at(at);
    if (kids.size() > 1) {
      return Error{"module '" + at + "' has modules on two outputs ('" +
                   kids[0].second->description.id + "' on '" + kids[0].first + "', '" +
                   kids[1].second->description.id + "' on '" + kids[1].first +
                   "'): an arm is a serial chain, and a branch is not supported"};
    }
    if (!arm.modules.empty()) arm.outputs.push_back(kids[0].first);
    const SourcedModule& next = *kids[0].second;
    arm.modules.push_back(next);
    placed.insert(next.description.id);
    at = next.description.id;
  }
  if (arm.modules.empty()) {
    return Error{"no module is mounted on the base (every module present attaches to another)"};
  }
  arm.outputs.push_back(arm.modules.back().description.outputs.front().name);
  if (placed.size() != present.size()) {
    std::vector<const SourcedModule*> loop;
    for (const auto& m : present) {
      if (!placed.count(m.description.id)) loop.push_back(&m);
    }
    std::string links;
    for (const auto* m : loop) {
      links += (links.empty() ? "" : ", ") + m->description.id + " on " + m->description.attach_to;
    }
    return Error{"modules " + id_list(loop) +
                 " attach to each other and not to the base: they form a cycle (" + links + ")"};
  }
  if (auto r = check_names(arm); !r) return r.error();
  return arm;
}

std::string joined_urdf(const AssembledArm& arm, const std::string& robot_name) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n<!-- Joined by jb module join from the modules";
  for (const auto& m : arm.modules) x << " " << m.description.id;
  x << " (docs/modules.md). -->\n<robot name=\"" << xml_escape(robot_name) << "\">\n"
    << "  <link name=\"" << kBaseId << "\"/>\n";
  std::string parent = kBaseId;
  for (std::size_t k = 0; k < arm.modules.size(); ++k) {
    const ModuleDescription& m = arm.modules[k].description;
    x << "  <joint name=\"" << xml_escape(m.joint_name) << "\" type=\""
      << detail::joint_type_name(m) << "\">\n"
      << "    <parent link=\"" << xml_escape(parent) << "\"/>\n"
      << "    <child link=\"" << xml_escape(m.link_name) << "\"/>\n"
      << "    " << origin_xml(m.origin) << "\n"
      << "    <axis xyz=\"" << triple(m.axis) << "\"/>\n"
      << "    <limit" << detail::limit_attributes(m) << "/>\n  </joint>\n"
      << "  <link name=\"" << xml_escape(m.link_name) << "\">\n    <inertial>\n"
      << "      " << origin_xml(m.inertial_origin) << "\n"
      << "      <mass value=\"" << shortest_text(m.mass) << "\"/>\n"
      << "      <inertia" << detail::inertia_attributes(m) << "/>\n    </inertial>\n";
    for (const auto& v : m.visuals) x << "    " << v.xml << "\n";
    x << "  </link>\n";
    const ModuleOutput& out = *m.output(arm.outputs[k]);
    const std::string link = output_link(m.id, out.name);
    x << "  <joint name=\"" << xml_escape(link) << ".mount\" type=\"fixed\">\n"
      << "    <parent link=\"" << xml_escape(m.link_name) << "\"/>\n"
      << "    <child link=\"" << xml_escape(link) << "\"/>\n"
      << "    " << origin_xml(out.origin) << "\n  </joint>\n"
      << "  <link name=\"" << xml_escape(link) << "\"/>\n";
    parent = link;
  }
  x << "</robot>\n";
  return x.str();
}

Result<Chain> assembled_chain(const AssembledArm& arm, const std::string& robot_name) {
  std::string ids;
  for (const auto& m : arm.modules) ids += (ids.empty() ? "" : " ") + m.description.id;
  return parse_urdf_chain(joined_urdf(arm, robot_name), "the arm joined from " + ids);
}

std::string describe_arm(const AssembledArm& arm) {
  std::string out = "an arm of " + std::to_string(arm.modules.size()) + " modules, base to tool:\n";
  for (std::size_t k = 0; k < arm.modules.size(); ++k) {
    const SourcedModule& m = arm.modules[k];
    const ModuleDescription& d = m.description;
    const char* type = detail::joint_type_name(d);
    char line[512];
    std::snprintf(line, sizeof line, "  %zu. %-12s joint %-10s %-10s on %s%s%s  (%s)\n", k + 1,
                  d.id.c_str(), d.joint_name.c_str(), type, d.attach_to.c_str(),
                  d.attach_output.empty() ? "" : ".", d.attach_output.c_str(), m.source.c_str());
    out += line;
  }
  char tail[256];
  std::snprintf(tail, sizeof tail, "  tool flange: %s; reach from joint 1 at most %.3f m\n",
                arm.tip_link().c_str(), reach_bound(arm));
  return out + tail;
}

double reach_bound(const AssembledArm& arm) {
  double reach = 0.0;
  for (std::size_t k = 0; k < arm.modules.size(); ++k) {
    const ModuleDescription& m = arm.modules[k].description;
    if (k > 0) reach += m.origin.xyz.norm();
    if (m.type == JointType::Prismatic) {
      reach += std::max(std::abs(m.limits.lower), std::abs(m.limits.upper));
    }
    reach += m.output(arm.outputs[k])->origin.xyz.norm();
  }
  return reach;
}

}  // namespace jb::modules
