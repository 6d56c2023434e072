#include "jointblocks/robot/dh_table.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/urdf_import.hpp"

namespace jb {

namespace {

constexpr std::array<const char*, 20> kColumns = {
    "joint", "type", "theta", "d",   "a",   "alpha", "mass",  "com_x", "com_y",    "com_z",
    "ixx",   "ixy",  "ixz",   "iyy", "iyz", "izz",   "lower", "upper", "velocity", "effort"};

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r");
  const auto e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(trim(cell));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

bool parse_number(const std::string& s, double& out) {
  if (s == "inf" || s == "+inf") {
    out = std::numeric_limits<double>::infinity();
    return true;
  }
  if (s == "-inf") {
    out = -std::numeric_limits<double>::infinity();
    return true;
  }
  const char* end = s.data() + s.size();
  auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

}  // namespace

Result<Chain> parse_dh_table(const std::string& text, const std::string& where) {
  Chain chain;
  chain.name = where;
  chain.base_link = "base";
  std::stringstream in(text);
  std::string line;
  int line_no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto cells = split(t);
    const std::string at = where + ":" + std::to_string(line_no);
    if (!have_header) {
      if (cells.size() != kColumns.size()) {
        return Error{at + ": the header must name the " + std::to_string(kColumns.size()) +
                     " columns joint,type,theta,d,a,alpha,mass,com_x,com_y,com_z,ixx,ixy,ixz,iyy,"
                     "iyz,izz,lower,upper,velocity,effort"};
      }
      for (std::size_t c = 0; c < cells.size(); ++c) {
        if (cells[c] != kColumns[c]) {
          return Error{at + ": column " + std::to_string(c + 1) + " of the header is '" + cells[c] +
                       "', expected '" + kColumns[c] + "'"};
        }
      }
      have_header = true;
      continue;
    }
    if (cells.size() != kColumns.size()) {
      return Error{at + ": expected " + std::to_string(kColumns.size()) + " values, found " +
                   std::to_string(cells.size())};
    }
    if (chain.size() >= kMaxJoints) {
      return Error{at + ": more than " + std::to_string(kMaxJoints) +
                   " joints; at most that many are supported"};
    }
    JointType type;
    if (cells[1] == "revolute") {
      type = JointType::Revolute;
    } else if (cells[1] == "prismatic") {
      type = JointType::Prismatic;
    } else {
      return Error{at + ": column 'type' is '" + cells[1] + "'; expected revolute or prismatic"};
    }
    std::array<double, 20> v{};
    for (std::size_t c = 2; c < cells.size(); ++c) {
      if (!parse_number(cells[c], v[c])) {
        return Error{at + ": column '" + std::string(kColumns[c]) + "' is not a number: '" +
                     cells[c] + "'"};
      }
    }
    LinkInertial link;
    link.mass = v[6];
    link.com = Vec3(v[7], v[8], v[9]);
    link.inertia << v[10], v[11], v[12], v[11], v[13], v[14], v[12], v[14], v[15];
    JointLimits limits{v[16], v[17], v[18], v[19]};
    chain.joints.push_back(joint_from_dh(type, DhParameters{v[2], v[3], v[4], v[5]}, link, limits));
    chain.dh_rows.push_back(DhParameters{v[2], v[3], v[4], v[5]});
    chain.joint_names.push_back(cells[0]);
    if (auto r = validate_chain(chain, at); !r) return r.error();
  }
  if (!have_header) return Error{where + ": no header line"};
  chain.tip_link = "flange";
  if (auto r = validate_chain(chain, where); !r) return r.error();
  return chain;
}

Result<Chain> load_dh_table(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{path + ": cannot open the file"};
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_dh_table(ss.str(), path);
}

Result<Chain> load_robot(const std::string& path, const std::string& base_link,
                         const std::string& tip_link) {
  auto ends_with = [&](const std::string& suffix) {
    return path.size() >= suffix.size() &&
           path.compare(path.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  // The load boundary: errors are values; an exception from a library below (urdfdom, memory)
  // becomes one too.
  try {
    if (ends_with(".csv")) {
      if (!base_link.empty() || !tip_link.empty()) {
        return Error{path + ": --base and --tip apply to URDF files only"};
      }
      return load_dh_table(path);
    }
    return load_urdf_chain(path, UrdfChainOptions{base_link, tip_link});
  } catch (const std::exception& e) {
    return Error{path + ": cannot load (" + e.what() + ")"};
  }
}

}  // namespace jb
