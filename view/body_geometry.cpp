#include "body_geometry.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

namespace jb::view {

namespace fs = std::filesystem;

std::vector<BodyGeometry> bare_bodies(const Chain& chain) {
  std::vector<BodyGeometry> bodies(static_cast<std::size_t>(chain.size()) + 1);
  bodies[0].name = chain.base_link.empty() ? "base" : chain.base_link;
  for (int k = 1; k <= chain.size(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (k == chain.size() && !chain.tip_link.empty())
      bodies[i].name = chain.tip_link;
    else if (i - 1 < chain.link_names.size() && !chain.link_names[i - 1].empty())
      bodies[i].name = chain.link_names[i - 1];
    else
      bodies[i].name = "link" + std::to_string(k);
  }
  return bodies;
}

namespace {

using tinyxml2::XMLElement;

/// A URDF joint as the walk from a link to its body needs it.
struct JointLink {
  std::string name, type, parent;
  Pose origin;
};

std::string where(const fs::path& file, const XMLElement* e) {
  return file.string() + ":" + std::to_string(e->GetLineNum());
}

Result<std::vector<double>> numbers(const fs::path& file, const XMLElement* e, const char* attr,
                                    std::size_t count, std::vector<double> fallback) {
  const char* text = e->Attribute(attr);
  if (!text) {
    if (!fallback.empty()) return fallback;
    return Error{where(file, e) + ": <" + e->Name() + "> has no " + attr};
  }
  std::istringstream in(text);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  if (v.size() != count || !in.eof())
    return Error{where(file, e) + ": <" + e->Name() + "> " + attr + "='" + text +
                 "': " + std::to_string(count) + " numbers expected"};
  for (double x : v)
    if (!std::isfinite(x))
      return Error{where(file, e) + ": <" + e->Name() + "> " + attr + " is not finite"};
  return v;
}

Result<Pose> origin_of(const fs::path& file, const XMLElement* parent) {
  Pose p;
  const XMLElement* o = parent->FirstChildElement("origin");
  if (!o) return p;
  auto xyz = numbers(file, o, "xyz", 3, {0, 0, 0});
  if (!xyz) return xyz.error();
  auto rpy = numbers(file, o, "rpy", 3, {0, 0, 0});
  if (!rpy) return rpy.error();
  p.p = Vec3((*xyz)[0], (*xyz)[1], (*xyz)[2]);
  p.R = rpy_to_matrix((*rpy)[0], (*rpy)[1], (*rpy)[2]);
  return p;
}

/// `package://pkg/rest`, `file://path` or a path relative to the URDF's folder.
std::optional<fs::path> resolve_mesh(const std::string& name, const fs::path& urdf) {
  std::error_code ec;
  const std::string package = "package://";
  if (name.rfind(package, 0) == 0) {
    const std::string rest = name.substr(package.size());
    const auto slash = rest.find('/');
    if (slash == std::string::npos) return std::nullopt;
    const std::string pkg = rest.substr(0, slash);
    const fs::path inside = rest.substr(slash + 1);
    // The package folder is an ancestor of the URDF (pkg/urdf/robot.urdf), or beside one, or
    // on ROS's package path.
    for (fs::path dir = fs::absolute(urdf, ec).parent_path(); !dir.empty();
         dir = dir.parent_path()) {
      if (dir.filename() == pkg && fs::is_regular_file(dir / inside, ec)) return dir / inside;
      if (fs::is_regular_file(dir / pkg / inside, ec)) return dir / pkg / inside;
      if (dir == dir.root_path()) break;
    }
    if (const char* ros = std::getenv("ROS_PACKAGE_PATH")) {
      std::istringstream paths(ros);
      for (std::string p; std::getline(paths, p, ':');)
        if (!p.empty() && fs::is_regular_file(fs::path(p) / pkg / inside, ec))
          return fs::path(p) / pkg / inside;
    }
    return std::nullopt;
  }
  fs::path p = name.rfind("file://", 0) == 0 ? fs::path(name.substr(7)) : fs::path(name);
  if (p.is_relative()) p = urdf.parent_path() / p;
  if (fs::is_regular_file(p, ec)) return p;
  return std::nullopt;
}

std::string lower_extension(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e;
}

struct Reader {
  const fs::path& file;
  std::map<std::string, std::array<double, 4>> materials;  ///< the robot's named colours
  std::vector<std::string>& notes;
  std::size_t mesh_bytes = 0;
  static constexpr std::size_t kMaxMeshBytes = std::size_t{64} << 20;

  Result<bool> colour(const XMLElement* visual, Visual& v) {
    const XMLElement* m = visual->FirstChildElement("material");
    if (!m) return true;
    if (const XMLElement* c = m->FirstChildElement("color")) {
      auto rgba = numbers(file, c, "rgba", 4, {});
      if (!rgba) return rgba.error();
      std::copy(rgba->begin(), rgba->end(), v.rgba.begin());
    } else if (const char* name = m->Attribute("name")) {
      if (auto it = materials.find(name); it != materials.end()) v.rgba = it->second;
    }
    return true;
  }

  /// The visual, or nullopt with a note when it is not drawn.
  Result<std::optional<Visual>> visual(const std::string& link, const XMLElement* e) {
    Visual v;
    v.link = link;
    auto origin = origin_of(file, e);
    if (!origin) return origin.error();
    v.origin = *origin;
    if (auto c = colour(e, v); !c) return c.error();
    const XMLElement* g = e->FirstChildElement("geometry");
    const XMLElement* shape = g ? g->FirstChildElement() : nullptr;
    if (!shape) return Error{where(file, e) + ": link " + link + ": a <visual> with no geometry"};
    const std::string kind = shape->Name();
    if (kind == "box") {
      auto s = numbers(file, shape, "size", 3, {});
      if (!s) return s.error();
      v.kind = Visual::Kind::Box;
      v.size = Vec3((*s)[0], (*s)[1], (*s)[2]);
    } else if (kind == "cylinder" || kind == "capsule") {
      auto r = numbers(file, shape, "radius", 1, {});
      auto l = numbers(file, shape, "length", 1, {});
      if (!r) return r.error();
      if (!l) return l.error();
      v.kind = Visual::Kind::Cylinder;
      v.size = Vec3((*r)[0], (*l)[0], 0.0);
    } else if (kind == "sphere") {
      auto r = numbers(file, shape, "radius", 1, {});
      if (!r) return r.error();
      v.kind = Visual::Kind::Sphere;
      v.size = Vec3((*r)[0], 0.0, 0.0);
    } else if (kind == "mesh") {
      const char* name = shape->Attribute("filename");
      if (!name)
        return Error{where(file, shape) + ": link " + link + ": a <mesh> with no filename"};
      auto scale = numbers(file, shape, "scale", 3, {1, 1, 1});
      if (!scale) return scale.error();
      v.scale = Vec3((*scale)[0], (*scale)[1], (*scale)[2]);
      const auto path = resolve_mesh(name, file);
      if (!path) {
        notes.push_back("link " + link + ": mesh '" + name + "' not found: not drawn");
        return std::optional<Visual>();
      }
      const std::string ext = lower_extension(*path);
      if (ext != ".stl" && ext != ".obj") {
        notes.push_back("link " + link + ": mesh '" + name +
                        "': only STL and OBJ meshes are drawn: not drawn");
        return std::optional<Visual>();
      }
      std::ifstream in(*path, std::ios::binary);
      std::ostringstream bytes;
      bytes << in.rdbuf();
      v.kind = Visual::Kind::Mesh;
      v.mesh_format = ext.substr(1);
      v.mesh_bytes = bytes.str();
      mesh_bytes += v.mesh_bytes.size();
      if (mesh_bytes > kMaxMeshBytes) {
        notes.push_back("link " + link + ": mesh '" + name +
                        "': the meshes pass 64 MiB in all: not drawn");
        return std::optional<Visual>();
      }
    } else {
      return Error{where(file, shape) + ": link " + link + ": <" + kind +
                   "> is not a URDF geometry (box, cylinder, sphere, mesh)"};
    }
    for (double s : {v.size.x(), v.size.y(), v.size.z()})
      if (!std::isfinite(s) || s < 0)
        return Error{where(file, shape) + ": link " + link + ": a size that is negative"};
    return std::optional<Visual>(std::move(v));
  }
};

/// Every link's parent joint, by the link's name.
Result<std::map<std::string, JointLink>> parent_joints(const fs::path& file,
                                                       const XMLElement* robot) {
  std::map<std::string, JointLink> by_child;
  for (const XMLElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const XMLElement* parent = j->FirstChildElement("parent");
    const XMLElement* child = j->FirstChildElement("child");
    if (!parent || !child || !parent->Attribute("link") || !child->Attribute("link"))
      return Error{where(file, j) + ": a <joint> without its parent and child links"};
    JointLink jl;
    jl.name = j->Attribute("name") ? j->Attribute("name") : "";
    jl.type = j->Attribute("type") ? j->Attribute("type") : "";
    jl.parent = parent->Attribute("link");
    auto o = origin_of(file, j);
    if (!o) return o.error();
    jl.origin = *o;
    by_child[child->Attribute("link")] = jl;
  }
  return by_child;
}

}  // namespace

Result<std::vector<BodyGeometry>> urdf_body_geometry(const fs::path& urdf, const Chain& chain,
                                                     std::vector<std::string>& notes) {
  std::vector<BodyGeometry> bodies = bare_bodies(chain);
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(urdf.string().c_str()) != tinyxml2::XML_SUCCESS)
    return Error{
        urdf.string() + ":" + std::to_string(doc.ErrorLineNum()) + ": " +
        (doc.ErrorID() == tinyxml2::XML_ERROR_FILE_NOT_FOUND ? "cannot open it" : doc.ErrorStr())};
  const XMLElement* robot = doc.FirstChildElement("robot");
  if (!robot) return Error{urdf.string() + ": not a URDF (no <robot>)"};
  Reader reader{urdf, {}, notes};
  for (const XMLElement* m = robot->FirstChildElement("material"); m;
       m = m->NextSiblingElement("material"))
    if (const XMLElement* c = m->FirstChildElement("color"); c && m->Attribute("name")) {
      auto rgba = numbers(urdf, c, "rgba", 4, {});
      if (!rgba) return rgba.error();
      std::copy(rgba->begin(), rgba->end(), reader.materials[m->Attribute("name")].begin());
    }
  auto joints = parent_joints(urdf, robot);
  if (!joints) return joints.error();
  std::map<std::string, std::size_t> body_of;
  for (std::size_t i = 0; i < bodies.size(); ++i) body_of[bodies[i].name] = i;
  // The last joint's own child, when fixed joints lead from it on to the tip: its frame in the
  // tip's.
  std::optional<std::pair<std::string, Pose>> last_moving;
  if (!chain.joint_names.empty()) {
    Pose tip_in_moving;
    for (std::string cur = chain.tip_link; joints->count(cur);) {
      const JointLink& j = joints->at(cur);
      if (j.name == chain.joint_names.back()) {
        if (cur != chain.tip_link) last_moving.emplace(cur, tip_in_moving.inverse());
        break;
      }
      tip_in_moving = j.origin * tip_in_moving;
      cur = j.parent;
    }
  }
  for (const XMLElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const std::string name = l->Attribute("name") ? l->Attribute("name") : "";
    if (!l->FirstChildElement("visual")) continue;
    // Up through fixed joints to the body the link rides on.
    Pose in_body;
    std::optional<std::size_t> body;
    for (std::string cur = name;;) {
      if (auto it = body_of.find(cur); it != body_of.end()) {
        body = it->second;
        break;
      }
      if (last_moving && cur == last_moving->first) {
        body = bodies.size() - 1;
        in_body = last_moving->second * in_body;
        break;
      }
      auto j = joints->find(cur);
      if (j == joints->end() || j->second.type != "fixed") break;
      in_body = j->second.origin * in_body;
      cur = j->second.parent;
    }
    if (!body) {
      notes.push_back("link " + name + " is not on the chain " + chain.base_link + " to " +
                      chain.tip_link + ": not drawn");
      continue;
    }
    for (const XMLElement* v = l->FirstChildElement("visual"); v;
         v = v->NextSiblingElement("visual")) {
      auto made = reader.visual(name, v);
      if (!made) return made.error();
      if (!*made) continue;
      (*made)->origin = in_body * (*made)->origin;
      bodies[*body].visuals.push_back(std::move(**made));
    }
  }
  return bodies;
}

}  // namespace jb::view
