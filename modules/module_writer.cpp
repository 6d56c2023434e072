// A module description as the text of its file (the reader is module_description.cpp).
#include <sstream>

#include "jointblocks/common/number_text.hpp"
#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/modules/module_description.hpp"
#include "urdf_text.hpp"

namespace jb::modules {

namespace detail {

std::string triple(const Vec3& v) {
  return shortest_text(v.x()) + " " + shortest_text(v.y()) + " " + shortest_text(v.z());
}

const char* joint_type_name(const ModuleDescription& m) {
  if (m.type == JointType::Prismatic) return "prismatic";
  return m.continuous ? "continuous" : "revolute";
}

std::string limit_attributes(const ModuleDescription& m) {
  std::string s;
  if (!m.continuous) {
    s += " lower=\"" + shortest_text(m.limits.lower) + "\" upper=\"" +
         shortest_text(m.limits.upper) + "\"";
  }
  return s + " velocity=\"" + shortest_text(m.limits.velocity) + "\" effort=\"" +
         shortest_text(m.limits.effort) + "\"";
}

std::string inertia_attributes(const ModuleDescription& m) {
  const char* names[] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  std::string s;
  for (std::size_t k = 0; k < 6; ++k) {
    s += std::string(" ") + names[k] + "=\"" + shortest_text(m.inertia[k]) + "\"";
  }
  return s;
}

}  // namespace detail

namespace {

using detail::triple;

/// An <origin> line, or nothing for the identity (URDF's default).
std::string origin_line(const Origin& o, const std::string& indent) {
  if (o.is_identity()) return {};
  std::string s = indent + "<origin xyz=\"" + triple(o.xyz) + "\"";
  if (!o.rpy.isZero(0.0)) s += " rpy=\"" + triple(o.rpy) + "\"";
  return s + "/>\n";
}

}  // namespace

std::string module_xml(const ModuleDescription& m) {
  std::ostringstream x;
  x << "<?xml version=\"1.0\"?>\n"
    << "<!-- A jointblocks joint module (format " << m.format
    << ", docs/modules.md): its joint, its link and its outputs. -->\n"
    << "<module format=\"" << m.format << "\" id=\"" << m.id << "\">\n"
    << "  <attach to=\"" << m.attach_to << "\"";
  if (!m.attach_output.empty()) x << " output=\"" << m.attach_output << "\"";
  x << "/>\n  <joint name=\"" << xml_escape(m.joint_name) << "\" type=\""
    << detail::joint_type_name(m) << "\">\n"
    << origin_line(m.origin, "    ") << "    <axis xyz=\"" << triple(m.axis) << "\"/>\n"
    << "    <limit" << detail::limit_attributes(m) << "/>\n  </joint>\n"
    << "  <link name=\"" << xml_escape(m.link_name) << "\">\n    <inertial>\n"
    << origin_line(m.inertial_origin, "      ") << "      <mass value=\"" << shortest_text(m.mass)
    << "\"/>\n      <inertia" << detail::inertia_attributes(m) << "/>\n    </inertial>\n";
  for (const auto& v : m.visuals) x << "    " << v.xml << "\n";
  x << "  </link>\n";
  for (const auto& o : m.outputs) {
    const std::string origin = origin_line(o.origin, "    ");
    x << "  <output name=\"" << o.name << "\""
      << (origin.empty() ? "/>\n" : ">\n" + origin + "  </output>\n");
  }
  x << "</module>\n";
  return x.str();
}

}  // namespace jb::modules
