#include "page_parts.hpp"

#include <Eigen/Geometry>
#include <cctype>
#include <fstream>
#include <sstream>

#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/view/run_view.hpp"

namespace jb::view {

namespace fs = std::filesystem;

std::string base64(const void* data, std::size_t size) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* b = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8) | b[i + 2];
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == size) {
    const unsigned v = b[i] << 16;
    out += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == size) {
    const unsigned v = (b[i] << 16) | (b[i + 1] << 8);
    out += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return out;
}

namespace {

Json pose_json(const Pose& p) {
  const Eigen::Quaterniond r(p.R);
  return Json::array({p.p.x(), p.p.y(), p.p.z(), r.x(), r.y(), r.z(), r.w()});
}

Json vec_json(const Vec3& v) {
  return Json::array({v.x(), v.y(), v.z()});
}

Json visual_json(const Visual& v) {
  static const char* kinds[] = {"box", "cylinder", "sphere", "mesh"};
  Json j = {{"kind", kinds[static_cast<int>(v.kind)]},
            {"size", vec_json(v.size)},
            {"origin", pose_json(v.origin)},
            {"rgba", v.rgba},
            {"link", v.link}};
  if (v.kind == Visual::Kind::Mesh) {
    j["format"] = v.mesh_format;
    j["scale"] = vec_json(v.scale);
    j["data"] = base64(v.mesh_bytes.data(), v.mesh_bytes.size());
  }
  return j;
}

/// Body k's joint (k >= 1) in its own frame F_k: the axis and a point on it, constant for every q
/// (A_k = before Z(q) after: F_k sees the axis through after's inverse).
Json joint_json(const JointModel& j, const std::string& name) {
  const Pose inv = j.after.inverse();
  return {{"name", name},
          {"type", j.is_revolute() ? "revolute" : "prismatic"},
          {"axis", vec_json(inv.R.col(2))},
          {"point", vec_json(inv.p)}};
}

/// JSON in a script element: every '<' as \u003c (the same character to a JSON reader), so no
/// "</script" or "<!--" can end or change the element.
std::string json_in_script(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

/// The bundle in a script element: a "</script" (any case) can only be in one of its strings,
/// where "<\/script" reads the same; nothing else in it can close the element.
std::string code_in_script(std::string text) {
  for (std::size_t at = 0; (at = text.find("</", at)) != std::string::npos; at += 2) {
    std::string next = text.substr(at + 2, 6);
    for (char& c : next) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (next == "script") text.replace(at, 2, "<\\/");
  }
  return text;
}

}  // namespace

Result<ArmScene> load_arm_scene(const fs::path& model, const std::string& base,
                                const std::string& tip) {
  auto chain = load_robot(model.string(), base, tip);
  if (!chain) return chain.error();
  ArmScene arm;
  arm.model = model;
  arm.chain = std::move(*chain);
  std::string extension = model.extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".urdf") {
    auto bodies = urdf_body_geometry(model, arm.chain, arm.notes);
    if (!bodies) return bodies.error();
    arm.bodies = std::move(*bodies);
  } else {
    arm.bodies = bare_bodies(arm.chain);
  }
  return arm;
}

Json arm_meta(const ArmScene& arm) {
  const Chain& chain = arm.chain;
  Json body_list = Json::array();
  for (std::size_t b = 0; b < arm.bodies.size(); ++b) {
    Json j = {{"name", arm.bodies[b].name}, {"visuals", Json::array()}};
    for (const Visual& v : arm.bodies[b].visuals) j["visuals"].push_back(visual_json(v));
    if (b > 0) {
      const std::size_t k = b - 1;
      j["joint"] =
          joint_json(chain.joints[k],
                     k < chain.joint_names.size() ? chain.joint_names[k] : "q" + std::to_string(b));
    }
    body_list.push_back(std::move(j));
  }
  // The tip's own capsule where it has no visual: to twice its centre of mass (a quill's rod).
  const Vec3 tip_com = chain.joints.empty() ? Vec3::Zero() : chain.joints.back().link.com;
  return {{"robot", chain.name},
          {"model", arm.model.filename().string()},
          {"dof", chain.size()},
          {"bodies", body_list},
          {"tip_capsule_end", tip_com.norm() > 1e-6 ? vec_json(2.0 * tip_com) : Json()}};
}

void body_poses(const Chain& chain, std::span<const double> q, std::span<Pose> poses, float* out) {
  frame_poses(chain, q, poses);
  for (std::size_t b = 0; b <= poses.size(); ++b) {
    const Pose p = b == 0 ? Pose::identity() : poses[b - 1];
    const Eigen::Quaterniond r(p.R);
    const double v[7] = {p.p.x(), p.p.y(), p.p.z(), r.x(), r.y(), r.z(), r.w()};
    for (double x : v) *out++ = static_cast<float>(x);
  }
}

std::string page_html(const std::string& title, const Json& meta, const std::string& frames_base64,
                      const std::string& bundle) {
  std::ostringstream out;
  out << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
      << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      << "<title>" << xml_escape(title) << "</title>\n</head><body>\n"
      << "<script type=\"application/json\" id=\"jb-meta\">" << json_in_script(meta.dump())
      << "</script>\n<script type=\"text/plain\" id=\"jb-frames\">" << frames_base64
      << "</script>\n<script>" << code_in_script(bundle) << "</script>\n</body></html>\n";
  return out.str();
}

Result<std::string> read_bundle() {
  auto path = viewer_bundle();
  if (!path) return path.error();
  std::ifstream in(*path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) return Error{path->string() + ": cannot read it"};
  return text.str();
}

}  // namespace jb::view
