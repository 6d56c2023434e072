// write_view: the run's files read, the frames computed, and the page put together: the meta
// (bodies, columns, events) as JSON, the frames as base64 float32, the viewer's bundle.
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "frame_data.hpp"
#include "jointblocks/view/run_view.hpp"
#include "page_parts.hpp"
#include "trace_table.hpp"

#ifndef JB_VIEW_BUNDLE_BUILT
#error "JB_VIEW_BUNDLE_BUILT and JB_VIEW_BUNDLE_INSTALLED must be defined by the build"
#endif

namespace jb::view {

namespace fs = std::filesystem;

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

}  // namespace

Result<ViewReport> write_view(const ViewOptions& o) {
  ViewReport report;
  auto bundle = read_bundle();
  if (!bundle) return bundle.error();
  auto summary = read_summary(o.run_dir / "summary.json");
  if (!summary) return summary.error();
  auto model = model_of(o, *summary);
  if (!model) return model.error();
  report.model = *model;
  auto arm = load_arm_scene(*model, o.base_link, o.tip_link);
  if (!arm) return arm.error();
  report.notes = arm->notes;
  auto trace = read_trace(o.run_dir / "trace.csv");
  if (!trace) return trace.error();
  auto frames = frame_data(arm->chain, *trace, o.frame_rate, o.max_frame_bytes);
  if (!frames) return Error{(o.run_dir / "trace.csv").string() + ": " + frames.error().message};

  Json shown_columns = Json::array();
  for (std::size_t c : frames->columns) shown_columns.push_back(trace->columns[c]);
  Json meta = {{"format", 1}};
  meta.update(arm_meta(*arm));
  meta.update(Json{{"columns", shown_columns},
                   {"frames", frames->rows.size()},
                   {"stride", frames->stride},
                   {"trace_rows", trace->rows()},
                   {"events", events_json(*summary)},
                   {"summary",
                    {{"max_path_deviation_mm", number_or_null(*summary, "max_path_deviation_mm")},
                     {"final_error_mm", number_or_null(*summary, "final_error_mm")}}},
                   {"notes", report.notes}});

  const fs::path page = o.page.empty() ? o.run_dir / "view.html" : o.page;
  const fs::path partial = page.string() + ".partial";
  {
    std::ofstream out(partial, std::ios::binary);
    out << page_html("jb view: " + arm->chain.name + " (" + o.run_dir.filename().string() + ")",
                     meta, base64(frames->values.data(), frames->values.size() * sizeof(float)),
                     *bundle);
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
  report.bodies = arm->bodies.size();
  const auto bytes = fs::file_size(page, ec);
  report.page_bytes = ec ? 0 : static_cast<std::size_t>(bytes);
  return report;
}

}  // namespace jb::view
