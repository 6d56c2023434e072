// write_view: the run's files read, the frames computed, and the page put together: the meta
// (bodies, columns, events) as JSON, the frames as base64 float32, the viewer's bundle.
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include <Eigen/Geometry>

#include "body_geometry.hpp"
#include "frame_data.hpp"
#include "jointblocks/common/xml_escape.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/view/run_view.hpp"
#include "trace_table.hpp"

#ifndef JB_VIEW_BUNDLE_BUILT
#error "JB_VIEW_BUNDLE_BUILT and JB_VIEW_BUNDLE_INSTALLED must be defined by the build"
#endif

namespace jb::view {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

Result<fs::path> viewer_bundle() {
  std::error_code ec;
  if (const char* env = std::getenv("JB_DATA_DIR"); env && *env) {
    const fs::path p = fs::path(env) / "view" / "viewer.js";
    if (fs::is_regular_file(p, ec)) return p;
  }
  for (const fs::path& p : {fs::path(JB_VIEW_BUNDLE_BUILT), fs::path(JB_VIEW_BUNDLE_INSTALLED)})
    if (fs::is_regular_file(p, ec)) return p;
  return Error{std::string("the 3D view's script was not built (") + JB_VIEW_BUNDLE_BUILT +
               "): scripts/setup.sh installs its npm packages (npm ci in view/web), and the "
               "build bundles them when view/web/node_modules is there"};
}

namespace {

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

/// `j[key]` if it is a number, else null (not recorded).
Json number_or_null(const Json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key] : Json();
}

/// The moments a page marks: a device's failure (the hold after it) and each re-formation's
/// hold, from summary.json, in the run's time where it was recorded.
Json events_json(const Json& summary) {
  Json events = Json::array();
  if (summary.contains("distributed") && summary["distributed"].is_object()) {
    const Json& d = summary["distributed"];
    if (d.contains("failure") && d["failure"].is_string())
      events.push_back(
          {{"kind", "fault"}, {"t", number_or_null(d, "failed_at_s")}, {"text", d["failure"]}});
  }
  if (summary.contains("reconfigurations") && summary["reconfigurations"].is_array())
    for (const Json& r : summary["reconfigurations"])
      events.push_back(
          {{"kind", "hold"},
           {"t", number_or_null(r, "held_at_s")},
           {"text",
            r.contains("change") && r["change"].is_string() ? r["change"] : Json("re-formed")}});
  return events;
}

Result<Json> read_summary(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return Json::object();  // a trace without a summary: no model named, no events
  Json j;
  try {
    j = Json::parse(in);
  } catch (const std::exception& e) {
    return Error{file.string() + ": not JSON (" + e.what() + ")"};
  }
  if (!j.is_object()) return Error{file.string() + ": not a run's summary (a JSON object)"};
  return j;
}

/// The options' model, else summary.json's sim_model where it still is (its meshes beside it),
/// else the run folder's copy.
Result<fs::path> model_of(const ViewOptions& o, const Json& summary) {
  std::error_code ec;
  if (!o.model.empty()) return o.model;
  if (!summary.contains("sim_model") || !summary["sim_model"].is_string())
    return Error{(o.run_dir / "summary.json").string() +
                 ": names no sim_model: give the robot with --model FILE"};
  const fs::path named = summary["sim_model"].get<std::string>();
  if (fs::is_regular_file(named, ec)) return named;
  if (fs::is_regular_file(o.run_dir / named.filename(), ec)) return o.run_dir / named.filename();
  return Error{(o.run_dir / "summary.json").string() + ": its sim_model " + named.string() +
               " is neither in the run's folder nor there: give it with --model FILE"};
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

Result<ViewReport> write_view(const ViewOptions& o) {
  ViewReport report;
  auto bundle_path = viewer_bundle();
  if (!bundle_path) return bundle_path.error();
  auto summary = read_summary(o.run_dir / "summary.json");
  if (!summary) return summary.error();
  auto model = model_of(o, *summary);
  if (!model) return model.error();
  report.model = *model;
  auto chain = load_robot(model->string(), o.base_link, o.tip_link);
  if (!chain) return chain.error();
  Result<std::vector<BodyGeometry>> bodies = bare_bodies(*chain);
  std::string extension = model->extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == ".urdf") bodies = urdf_body_geometry(*model, *chain, report.notes);
  if (!bodies) return bodies.error();
  auto trace = read_trace(o.run_dir / "trace.csv");
  if (!trace) return trace.error();
  auto frames = frame_data(*chain, *trace, o.frame_rate, o.max_frame_bytes);
  if (!frames) return Error{(o.run_dir / "trace.csv").string() + ": " + frames.error().message};

  Json shown_columns = Json::array();
  for (std::size_t c : frames->columns) shown_columns.push_back(trace->columns[c]);
  Json body_list = Json::array();
  for (std::size_t b = 0; b < bodies->size(); ++b) {
    Json j = {{"name", (*bodies)[b].name}, {"visuals", Json::array()}};
    for (const Visual& v : (*bodies)[b].visuals) j["visuals"].push_back(visual_json(v));
    if (b > 0) {
      const std::size_t k = b - 1;
      j["joint"] =
          joint_json(chain->joints[k], k < chain->joint_names.size() ? chain->joint_names[k]
                                                                     : "q" + std::to_string(b));
    }
    body_list.push_back(std::move(j));
  }
  // The tip's own capsule where it has no visual: to twice its centre of mass (a quill's rod).
  const Vec3 tip_com = chain->joints.empty() ? Vec3::Zero() : chain->joints.back().link.com;
  Json meta = {{"format", 1},
               {"robot", chain->name},
               {"model", model->filename().string()},
               {"dof", chain->size()},
               {"bodies", body_list},
               {"tip_capsule_end", tip_com.norm() > 1e-6 ? vec_json(2.0 * tip_com) : Json()},
               {"columns", shown_columns},
               {"frames", frames->rows.size()},
               {"stride", frames->stride},
               {"trace_rows", trace->rows()},
               {"events", events_json(*summary)},
               {"summary",
                {{"max_path_deviation_mm", number_or_null(*summary, "max_path_deviation_mm")},
                 {"final_error_mm", number_or_null(*summary, "final_error_mm")}}},
               {"notes", report.notes}};

  std::ifstream bundle_in(*bundle_path);
  std::ostringstream bundle;
  bundle << bundle_in.rdbuf();
  const fs::path page = o.page.empty() ? o.run_dir / "view.html" : o.page;
  const fs::path partial = page.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary);
    out << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
        << "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
        << "<title>jb view: " << xml_escape(chain->name) << " ("
        << xml_escape(o.run_dir.filename().string()) << ")</title>\n</head><body>\n"
        << "<script type=\"application/json\" id=\"jb-meta\">" << json_in_script(meta.dump())
        << "</script>\n<script type=\"text/plain\" id=\"jb-frames\">"
        << base64(frames->values.data(), frames->values.size() * sizeof(float))
        << "</script>\n<script>" << code_in_script(bundle.str()) << "</script>\n</body></html>\n";
    out.close();
    if (!out) {
      std::error_code ec;
      fs::remove(partial, ec);
      return Error{page.string() + ": cannot write it"};
    }
  }
  std::error_code ec;
  fs::rename(partial, page, ec);
  if (ec) {
    fs::remove(partial, ec);
    return Error{page.string() + ": cannot write it"};
  }
  report.page = page;
  report.trace_rows = trace->rows();
  report.frames = frames->rows.size();
  report.stride = frames->stride;
  report.bodies = bodies->size();
  const auto bytes = fs::file_size(page, ec);
  report.page_bytes = ec ? 0 : static_cast<std::size_t>(bytes);
  return report;
}

}  // namespace jb::view
