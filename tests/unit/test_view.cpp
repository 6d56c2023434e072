// The 3D view's C++ side (view/): the trace read with errors that name the file and line, a
// URDF's visuals placed on the bodies they ride on (planar2: every number by hand from its
// file), the frames decimated with the last row kept and the poses of the robot core, and a page
// that is written whole or not at all.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "body_geometry.hpp"
#include "command.hpp"
#include "frame_data.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/view/run_view.hpp"
#include "trace_table.hpp"

namespace jb::view {
namespace {

namespace fs = std::filesystem;
const fs::path kPlanar =
    fs::path(JB_TESTS_DIR) / "data" / "view" / "planar2" / "urdf" / "planar2.urdf";

/// A file of `text` in `dir`.
fs::path write(const test::ScratchDir& dir, const std::string& name, const std::string& text) {
  std::ofstream(dir.path / name) << text;
  return dir.path / name;
}

TEST(View, ATraceThatIsNotNumbersIsRefusedNamingItsLineAndColumn) {
  test::ScratchDir s("jb_view");
  auto t = read_trace(write(s, "trace.csv", "t,q1\n0,0.5\n0.001,zero\n"));
  ASSERT_FALSE(t);
  EXPECT_NE(t.error().message.find("trace.csv:3: column q1: 'zero' is not a number"),
            std::string::npos)
      << t.error().message;
  auto w = read_trace(write(s, "wide.csv", "t,q1\n0,0.5,7\n"));
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().message.find("wide.csv:2: 3 cells, the header has 2"), std::string::npos);
}

TEST(View, EachVisualRidesOnItsBodyThroughFixedJoints) {
  auto chain = load_robot(kPlanar.string());
  ASSERT_TRUE(chain) << chain.error().message;
  std::vector<std::string> notes;
  auto bodies = urdf_body_geometry(kPlanar, *chain, notes);
  ASSERT_TRUE(bodies) << bodies.error().message;
  ASSERT_EQ(bodies->size(), 3u);
  EXPECT_EQ((*bodies)[0].name, "base");
  EXPECT_EQ((*bodies)[1].name, "upper");
  EXPECT_EQ((*bodies)[2].name, "tool");  // the tip: fore is fixed to it through tool_mount
  ASSERT_EQ((*bodies)[0].visuals.size(), 1u);
  EXPECT_EQ((*bodies)[0].visuals[0].kind, Visual::Kind::Cylinder);
  EXPECT_DOUBLE_EQ((*bodies)[0].visuals[0].rgba[2], 0.6);  // the named material "blue"
  ASSERT_EQ((*bodies)[1].visuals.size(), 1u);
  EXPECT_EQ((*bodies)[1].visuals[0].kind, Visual::Kind::Box);
  EXPECT_DOUBLE_EQ((*bodies)[1].visuals[0].size.x(), 0.5);
  const auto& tool = (*bodies)[2].visuals;
  ASSERT_EQ(tool.size(), 3u);  // fore's sphere and cylinder, the tool's mesh
  // fore's frame is 0.3 m behind the tool's along x: its sphere at (-0.3, 0, 0), its cylinder
  // (origin 0.15) at (-0.15, 0, 0) turned by pitch pi/2.
  const Visual* sphere = nullptr;
  const Visual* rod = nullptr;
  const Visual* mesh = nullptr;
  for (const Visual& v : tool) {
    if (v.kind == Visual::Kind::Sphere) sphere = &v;
    if (v.kind == Visual::Kind::Cylinder) rod = &v;
    if (v.kind == Visual::Kind::Mesh) mesh = &v;
  }
  ASSERT_TRUE(sphere && rod && mesh);
  EXPECT_NEAR((sphere->origin.p - Vec3(-0.3, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((rod->origin.p - Vec3(-0.15, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR(rod->origin.R(2, 0), -1.0, 1e-12);  // Ry(pi/2) takes x to -z
  // package://planar2/meshes/tool.stl, embedded as the file is.
  const fs::path stl = kPlanar.parent_path().parent_path() / "meshes" / "tool.stl";
  EXPECT_EQ(mesh->mesh_format, "stl");
  EXPECT_EQ(mesh->mesh_bytes.size(), fs::file_size(stl));
  EXPECT_TRUE(notes.empty());
}

TEST(View, AMeshThatIsNotThereOrOfAnotherFormatIsSaidNotDrawn) {
  test::ScratchDir s("jb_view");
  std::string urdf;
  {
    std::ifstream in(kPlanar);
    urdf.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string tool = "package://planar2/meshes/tool.stl";
  const auto at = urdf.find(tool);
  std::string missing = urdf;
  missing.replace(at, tool.size(), "package://planar2/meshes/none.dae");
  const fs::path file = write(s, "moved.urdf", missing);
  auto chain = load_robot(file.string());
  ASSERT_TRUE(chain) << chain.error().message;
  std::vector<std::string> notes;
  auto bodies = urdf_body_geometry(file, *chain, notes);
  ASSERT_TRUE(bodies) << bodies.error().message;
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("link tool: mesh 'package://planar2/meshes/none.dae' not found"),
            std::string::npos)
      << notes[0];
  // A file that is there, of a format the page does not read.
  std::string other = urdf;
  other.replace(at, tool.size(), "package://planar2/urdf/planar2.urdf");
  const fs::path elsewhere = write(s, "other.urdf", other);
  // Beside the original's folders no more: package:// finds planar2 from $ROS_PACKAGE_PATH.
  ::setenv("ROS_PACKAGE_PATH", kPlanar.parent_path().parent_path().parent_path().c_str(), 1);
  notes.clear();
  auto o = urdf_body_geometry(elsewhere, *chain, notes);
  ::unsetenv("ROS_PACKAGE_PATH");
  ASSERT_TRUE(o) << o.error().message;
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("only STL and OBJ meshes are drawn"), std::string::npos) << notes[0];
  EXPECT_EQ((*o)[2].visuals.size(), 2u);  // fore's two; not the mesh
  std::string bad = urdf;
  bad.replace(bad.find("<box size=\"0.5 0.05 0.04\"/>"), 27, "<box size=\"0.5 0.05\"/>");
  const fs::path broken = write(s, "broken.urdf", bad);
  auto b = urdf_body_geometry(broken, *chain, notes);
  ASSERT_FALSE(b);
  EXPECT_NE(b.error().message.find("broken.urdf:"), std::string::npos) << b.error().message;
  EXPECT_NE(b.error().message.find("size='0.5 0.05': 3 numbers expected"), std::string::npos)
      << b.error().message;
}

TEST(View, FramesKeepTheLastRowAndPlaceTheTipByTheArmsFormula) {
  auto chain = load_robot(kPlanar.string());
  ASSERT_TRUE(chain);
  TraceTable t;
  t.columns = {"t", "q1", "q2"};
  for (int k = 0; k <= 1000; ++k) {  // 1 s at 1 kHz
    t.lines.push_back(static_cast<std::size_t>(k) + 2);
    t.values.push_back(k * 1e-3);
    t.values.push_back(0.7 * std::sin(k * 1e-3));
    t.values.push_back(0.3 + 0.5 * k * 1e-3);
  }
  auto f = frame_data(*chain, t, 60.0, std::size_t{1} << 30);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->stride, 17u);  // round(1000 / 60)
  EXPECT_EQ(f->rows.back(), 1000u);
  EXPECT_EQ(f->rows[f->rows.size() - 2], 986u);  // 58 x 17
  const std::size_t frames = f->rows.size();
  const std::size_t last = frames - 1;
  const double q1 = t.at(1000, 1), q2 = t.at(1000, 2);
  const float* tip = f->values.data() + (last * 3 + 2) * 7;
  EXPECT_NEAR(tip[0], 0.5 * std::cos(q1) + 0.3 * std::cos(q1 + q2), 1e-6);
  EXPECT_NEAR(tip[1], 0.5 * std::sin(q1) + 0.3 * std::sin(q1 + q2), 1e-6);
  EXPECT_NEAR(tip[2], 0.1, 1e-6);
  EXPECT_NEAR(tip[5], std::sin((q1 + q2) / 2), 1e-6);  // about z by q1 + q2
  EXPECT_NEAR(tip[6], std::cos((q1 + q2) / 2), 1e-6);
  // The columns after the poses, the last frame's t.
  EXPECT_FLOAT_EQ(f->values[frames * 3 * 7 + last * 3], 1.0f);
  // A byte limit thins the frames: here to 10 of them at most.
  auto thin = frame_data(*chain, t, 60.0, 10 * (3 * 7 + 3) * sizeof(float));
  ASSERT_TRUE(thin);
  EXPECT_LE(thin->rows.size(), 10u);
  EXPECT_EQ(thin->rows.back(), 1000u);
  t.columns[2] = "q3";
  auto none = frame_data(*chain, t, 60.0, std::size_t{1} << 30);
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("no column q2 (the model has 2 joints)"), std::string::npos);
  // A trace of an arm with more joints than the model is refused, not drawn with the wrong arm.
  t.columns = {"t", "q1", "q2", "q3"};
  t.values.resize(t.values.size() / 3 * 4);
  auto more = frame_data(*chain, t, 60.0, std::size_t{1} << 30);
  ASSERT_FALSE(more);
  EXPECT_NE(more.error().message.find("column q3: its arm has more joints"), std::string::npos);
}

TEST(View, APageIsWrittenWholeOrNotAtAll) {
  test::ScratchDir s("jb_view");
  const fs::path run = s.path / "run";
  fs::create_directories(run);
  std::ofstream(run / "summary.json") << "{\"sim_model\": \"" << kPlanar.string() << "\"}";
  std::ofstream(run / "trace.csv") << "t,q1,q2\n0,0,0\n0.01,0.1,nan\n";
  if (!viewer_bundle()) GTEST_SKIP() << viewer_bundle().error().message;
  ViewOptions o;
  o.run_dir = run;
  auto r = write_view(o);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("trace.csv:3: q2 is not finite"), std::string::npos)
      << r.error().message;
  EXPECT_FALSE(fs::exists(run / "view.html"));
  EXPECT_FALSE(fs::exists(run / "view.html.partial"));
  // CRLF line ends and a blank line are read as any trace.
  std::ofstream(run / "trace.csv") << "t,q1,q2\r\n0,0,0\r\n\r\n0.01,0.1,0.2\r\n";
  // A page that cannot be written (its folder is not there) leaves nothing, not even a part.
  o.page = s.path / "no_such_folder" / "view.html";
  auto unwritable = write_view(o);
  ASSERT_FALSE(unwritable);
  EXPECT_NE(unwritable.error().message.find("cannot write it"), std::string::npos);
  EXPECT_FALSE(fs::exists(s.path / "no_such_folder"));
  o.page.clear();
  auto ok = write_view(o);
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ok->frames, 2u);
  EXPECT_EQ(ok->bodies, 3u);
  EXPECT_TRUE(fs::exists(run / "view.html"));
  EXPECT_FALSE(fs::exists(run / "view.html.partial"));
}

}  // namespace
}  // namespace jb::view
