// A module description as the text of its file (the reader is module_description.cpp).
#include <sstream>

#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/modules/module_description.hpp"

namespace jb::modules {

namespace {

std::string triple(const Vec3& v) {
  return exact_number(v.x()) + " " + exact_number(v.y()) + " " + exact_number(v.z());
}

/// An <origin> line, or nothing for the identity (URDF's default).
std::string origin_line(const Origin& o, const std::string& indent) {
  if (o.is_identity()) return {};
  std::string s = indent + "<origin xyz=\"" + triple(o.xyz) + "\"";
  if (!o.rpy.isZero(0.0)) s += " rpy=\"" + triple(o.rpy) + "\"";
  return s + "/>\n";
}

const char* type_name(const ModuleDescription& m) {
  if (m.type == JointType::Prismatic) return "prismatic";
  return m.continuous ? "continuous" : "revolute";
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
  x << "/>\n  <joint name=\"" << xml_escape(m.joint_name) << "\" type=\"" << type_name(m) << "\">\n"
    << origin_line(m.origin, "    ") << "    <axis xyz=\"" << triple(m.axis) << "\"/>\n"
    << "    <limit";
  if (!m.continuous) {
    x << " lower=\"" << exact_number(m.limits.lower) << "\" upper=\""
      << exact_number(m.limits.upper) << "\"";
  }
  x << " velocity=\"" << exact_number(m.limits.velocity) << "\" effort=\""
    << exact_number(m.limits.effort) << "\"/>\n  </joint>\n"
    << "  <link name=\"" << xml_escape(m.link_name) << "\">\n    <inertial>\n"
    << origin_line(m.inertial_origin, "      ") << "      <mass value=\"" << exact_number(m.mass)
    << "\"/>\n      <inertia";
  const char* names[] = {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"};
  for (std::size_t k = 0; k < 6; ++k)
    x << " " << names[k] << "=\"" << exact_number(m.inertia[k]) << "\"";
  x << "/>\n    </inertial>\n";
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
