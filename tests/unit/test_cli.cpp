// `jb robot` from the outside: real processes, their JSON, their exit codes.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "external_data.hpp"
#include "jointblocks/common/number_text.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/runtime/xml_loader.hpp"
#include "standard_options.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

using test::CommandResult;

/// `jb ARGS` through the shell, its stdout and stderr together.
CommandResult run(const std::string& args) {
  return test::shell(std::string(JB_BINARY) + " " + args);
}

/// The JSON document a command printed (or wrote), parsed by a JSON library.
nlohmann::json parse_json(const std::string& text) {
  auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  EXPECT_FALSE(j.is_discarded()) << text;
  return j;
}

std::vector<double> numbers_after(const std::string& json, const std::string& key) {
  const nlohmann::json j = parse_json(json);
  if (j.is_discarded() || !j.contains(key)) {
    ADD_FAILURE() << "no '" << key << "' in " << json;
    return {};
  }
  return j.at(key).get<std::vector<double>>();
}

using test::read_file;

const std::string kScara = test::examples("robots/scara.urdf");

TEST(Cli, InverseDynamicsJsonEqualsTheLibrary) {
  const CommandResult r =
      run("robot id " + kScara + " --q 0.1,0.2,0.3,0.2 --qd 1,0,0,0 --qdd 0,1,0,0 --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto tau = numbers_after(r.out, "tau");
  const auto c = load_robot(kScara);
  std::vector<double> ref(4);
  inverse_dynamics(*c, std::vector<double>{0.1, 0.2, 0.3, 0.2}, std::vector<double>{1, 0, 0, 0},
                   std::vector<double>{0, 1, 0, 0}, Vec3(0, 0, -9.81), ref);
  ASSERT_EQ(tau.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(tau[i], ref[i]);
}

TEST(Cli, InverseKinematicsAndForwardKinematics) {
  const CommandResult ik =
      run("robot ik " + kScara + " --q 0.3,0.4,0,0.2 --xdot 0.1,0,0,0,0,0 --M 20 --json");
  ASSERT_EQ(ik.code, 0) << ik.out;
  const auto qdot = numbers_after(ik.out, "qdot");
  const auto c = load_robot(kScara);
  const auto J = jacobian(*c, std::vector<double>{0.3, 0.4, 0, 0.2});
  ASSERT_EQ(qdot.size(), 4u);
  Eigen::Map<const Eigen::Vector4d> v(qdot.data());
  // The SCARA controls x, y, z and yaw: the flange moves at 0.1 m/s along x and nothing else.
  const Twist moved = J * v;
  for (int row : {0, 1, 2, 5})
    EXPECT_NEAR(moved(row), row == 0 ? 0.1 : 0.0, 1e-12) << "row " << row;

  const CommandResult fk = run("robot fk " + kScara + " --q 0,0,0,0.24 --json");
  ASSERT_EQ(fk.code, 0) << fk.out;
  const auto p = parse_json(fk.out)["pose"]["p"].get<std::vector<double>>();
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0], 0.8, 1e-15);
  EXPECT_NEAR(p[1], 0.0, 1e-15);
  EXPECT_NEAR(p[2], 0.16, 1e-15);
}

TEST(Cli, InfoListsTheJoints) {
  JB_REQUIRE_EXTERNAL("robots/franka_panda/panda.urdf");
  const CommandResult r = run("robot info " + test::external("robots/franka_panda/panda.urdf") +
                              " --tip panda_hand --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = parse_json(r.out);
  EXPECT_EQ(j["dof"], 7);
  ASSERT_EQ(j["joints"].size(), 7u);
  EXPECT_EQ(j["joints"][6]["name"], "panda_joint7");
}

TEST(Cli, BadInputExitsWithCode2AndOneLine) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"robot id " + kScara + " --q 0.1,0.2", "--q has 2 values; the chain has 4 joints"},
      {"robot id " + kScara + " --q 0.1,abc,0,0", "--q: 'abc' is not a finite number"},
      {"robot ik " + kScara + " --q 0,0,0,0 --xdot 1,2", "--xdot has 2 values"},
      {"robot ik " + kScara + " --q 0,0,0,0 --xdot 1,0,0,0,0,0 --mode spiral", "--mode"},
      {"robot info /nonexistent.urdf", "/nonexistent.urdf: cannot open the file"},
      {"robot fk " + kScara, "--q"},
      {"robot frobnicate", "frobnicate"},
  };
  for (const auto& [args, expected] : cases) {
    const CommandResult r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(expected), std::string::npos) << args << "\n" << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << args << "\n" << r.out;
  }
}

TEST(Cli, UserDrawnBlocksRunFromTheirFiles) {
  // examples/st_blocks: three types drawn as basic and simple FBs (no C++ of their own), run by
  // jb run from their .fbt files. What is printed does not depend on the timing: the debounced
  // edges count 1, 2, 3... (its test signal's one-sample glitch is not one), and the light goes
  // red, green, yellow, red...
  const std::string sys = test::examples("st_blocks/st_blocks.sys");
  EXPECT_EQ(run("check " + sys).code, 0);
  const CommandResult r = run("run " + sys + " --for 200ms");
  ASSERT_EQ(r.code, 0) << r.out;
  std::stringstream ss(r.out);
  int edges = 0, lights = 0;
  for (std::string line; std::getline(ss, line);) {
    if (line.rfind("edges ", 0) == 0) {
      EXPECT_EQ(line, "edges " + std::to_string(++edges)) << r.out;
    } else if (line.rfind("light ", 0) == 0) {
      EXPECT_EQ(line, "light " + std::to_string(lights++ % 3)) << r.out;
    }
  }
  EXPECT_GE(edges, 2) << r.out;
  EXPECT_GE(lights, 3) << r.out;
  // jb types says how each runs.
  const CommandResult types = run("types --types " + test::examples("st_blocks"));
  ASSERT_EQ(types.code, 0) << types.out;
  for (const char* line : {"Debounce         basic FB (file, Structured Text)",
                           "Signal           simple FB (file, Structured Text)",
                           "TrafficLight     basic FB (file, Structured Text)"})
    EXPECT_NE(types.out.find(line), std::string::npos) << line << "\n" << types.out;
}

TEST(Cli, RunAndCheckSystems) {
  const std::string blinky = test::examples("blinky.sys");
  const CommandResult check = run("check " + blinky);
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_NE(check.out.find("ok (5 blocks in 1 resources)"), std::string::npos) << check.out;
  const CommandResult r = run("run " + blinky + " --for 600ms");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("lamp TRUE\nlamp FALSE"), std::string::npos) << r.out;
  const std::string types_dir = (std::filesystem::temp_directory_path() / "jb_cli_types").string();
  std::filesystem::remove_all(types_dir);
  const CommandResult export_types = run("types --export " + types_dir);
  EXPECT_EQ(export_types.code, 0) << export_types.out;
  // What it wrote is E_CTU's interface, as the loader reads it back.
  rt::TypeLibrary types = jb::test::standard_types();
  auto ctu = rt::load_type_file(types_dir + "/E_CTU.fbt", types);
  ASSERT_TRUE(ctu) << ctu.error().message;
  EXPECT_EQ(ctu->interface.event_inputs.size(), 2u);  // CU, R
  EXPECT_EQ(ctu->interface.data_outputs.size(), 2u);  // Q, CV
  // A joint block's service sequences go with its export (the IDE draws them), and run there.
  const CommandResult exported = run("test " + types_dir + "/RATE_LAW.fbt");
  std::filesystem::remove_all(types_dir);
  EXPECT_EQ(exported.code, 0) << exported.out;
  EXPECT_NE(exported.out.find("3 passed, 0 failed"), std::string::npos) << exported.out;
}

TEST(Cli, CheckSaysWhatIsMappedAndChecksWhatIsNot) {
  // A file as the IDE's application editor leaves it: an application, a device, no Mapping.
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_unmapped";
  std::filesystem::create_directories(dir);
  const std::string app =
      "<System Name=\"S\"><Application Name=\"A\"><SubAppNetwork><FB Name=\"C\" "
      "Type=\"E_CTU\"/><FB Name=\"W\" Type=\"E_SWITCH\"/><EventConnections><Connection "
      "Source=\"C.CUO\" Destination=\"W.EI\"/></EventConnections><DataConnections><Connection "
      "Source=\"C.OUT\" Destination=\"W.G\"/></DataConnections></SubAppNetwork></Application>"
      "<Device Name=\"D\" Type=\"FORTE_PC\"><Resource Name=\"R\" Type=\"EMB_RES\"/></Device>"
      "</System>";
  auto write = [&](const std::string& name, const std::string& port) {
    std::string text = app;
    text.replace(text.find("C.OUT"), 5, "C." + port);
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const CommandResult ok = run("check " + write("ok.sys", "Q"));
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_NE(ok.out.find("no application is mapped to a device"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("application A: 2 blocks and 2 connections check out"), std::string::npos)
      << ok.out;
  // Its network is checked all the same: a UINT into a BOOL is the usual located error.
  const CommandResult bad = run("check " + write("bad.sys", "CV"));
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("bad.sys:1: Connection \"C.CV\" -> \"W.G\": type mismatch"),
            std::string::npos)
      << bad.out;
}

TEST(Cli, TypesListsWhatTheRuntimeKnows) {
  const CommandResult r = run("types");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* line :
       {"E_CTU            C++ block", "CLIENT_m_n       C++ block, generic family",
        "SET_TORQUE       C++ block", "JOINT_MODULE     composite (file)",
        "KIN_LINK         adapter (file)"})
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
}

TEST(Cli, RunsForteSystemTestsAndNamesWhatItCannotRun) {
  JB_REQUIRE_EXTERNAL("iec61499");
  // FORTE's negative system test: the run ends at STEST_END, prints the tally, exits 1.
  const CommandResult fail = run("run " + test::external("iec61499/SystemTests/SystemTests.sys") +
                                 " --app Fail_Example --for 10s");
  EXPECT_EQ(fail.code, 1) << fail.out;
  EXPECT_NE(fail.out.find("[TEST_CONDITION_FAILED] Fail_Example.SHOULD_FAIL_1 failed"),
            std::string::npos)
      << fail.out;
  EXPECT_NE(fail.out.find("\n1 passed, 2 failed\n"), std::string::npos) << fail.out;
  const CommandResult pass =
      run("run " + test::external("iec61499/hard_pass_example.fboot") + " --for 10s");
  EXPECT_EQ(pass.code, 0) << pass.out;
  EXPECT_NE(pass.out.find("1 passed, 0 failed"), std::string::npos) << pass.out;
  // Bad input: a precise one-line message, exit code 2.
  // A file of several applications: each checked on its own, what does not load here said.
  const CommandResult bad = run("check " + test::external("iec61499/Skills.sys"));
  EXPECT_EQ(bad.code, 0) << bad.out;
  EXPECT_NE(bad.out.find("warning: application SkillsApp does not load here"), std::string::npos)
      << bad.out;
  EXPECT_NE(bad.out.find("type 'String2LocalizedText'"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("1 of 2 applications load"), std::string::npos) << bad.out;
  // One application's error is an error.
  const CommandResult one =
      run("check " + test::external("iec61499/Skills.sys") + " --app SkillsApp");
  EXPECT_EQ(one.code, 2) << one.out;
  // A tree that is not a chain.
  const CommandResult panda = run("robot info " + test::external("robots/franka_panda/panda.urdf"));
  EXPECT_EQ(panda.code, 2) << panda.out;
  EXPECT_NE(panda.out.find("not a chain"), std::string::npos) << panda.out;
}

TEST(Cli, TestRunsTheExamplesOwnSequences) {
  // The README's: the user-drawn Debounce's sequences, on a clone alone.
  const CommandResult r = run("test " + test::examples("st_blocks"));
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("Debounce: a bounce is not an edge passed\nDebounce: held high counts "
                       "once passed\n2 passed, 0 failed\n"),
            std::string::npos)
      << r.out;
  // Today's behaviour pinned down: a table of inputs recorded as a third sequence, which passes.
  const auto dir =
      std::filesystem::temp_directory_path() / ("jb_test_record_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "in.csv") << "event,IN\nREQ,TRUE\nREQ,TRUE\nREQ,FALSE\n";
  const CommandResult rec =
      run("test " + test::examples("st_blocks/Debounce.fbt") + " --record " +
          (dir / "in.csv").string() + " --sequence pinned -o " + (dir / "Debounce.fbt").string());
  EXPECT_EQ(rec.code, 0) << rec.out;
  EXPECT_NE(rec.out.find("recorded 'pinned' (3 transactions)"), std::string::npos) << rec.out;
  const CommandResult again = run("test " + (dir / "Debounce.fbt").string());
  EXPECT_EQ(again.code, 0) << again.out;
  EXPECT_NE(again.out.find("Debounce: pinned passed\n3 passed, 0 failed"), std::string::npos)
      << again.out;
  std::filesystem::remove_all(dir);
}

TEST(Cli, TestRunsTheJointBlocksOwnSequences) {
  // The joint-module blocks' files carry sequences (blocks/joint/types): run by type name.
  const CommandResult r =
      run("test RATE_LAW ERROR_VAL KIN_BACKWARD KIN_FORWARD SET_TORQUE GET_ANGLE");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("RATE_LAW: a rate past its limit is clamped, both ways passed"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("ERROR_VAL: before INIT it commands no motion passed"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("KIN_BACKWARD: the flange turned a quarter about z: V in the flange frame, "
                       "zeta in the joint's passed"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("SET_TORQUE: clamps past TAU_MAX and holds the last torque on a NaN passed"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("\n19 passed, 0 failed\n"), std::string::npos) << r.out;
}

TEST(Cli, TestRunsATypesServiceSequencesAndWritesJUnit) {
  JB_REQUIRE_EXTERNAL("iec61499/SystemTests/events/E_PERMIT.fbt");
  const std::string permit = test::external("iec61499/SystemTests/events/E_PERMIT.fbt");
  const auto junit = std::filesystem::temp_directory_path() /
                     ("jb_test_junit_" + std::to_string(::getpid()) + ".xml");
  const CommandResult one =
      run("test " + permit + " --sequence EventPropagationTest --junit " + junit.string());
  EXPECT_EQ(one.code, 0) << one.out;
  EXPECT_NE(one.out.find("E_PERMIT: EventPropagationTest passed\n1 passed, 0 failed\n"),
            std::string::npos)
      << one.out;
  const std::string xml = read_file(junit);
  EXPECT_NE(xml.find("<testsuites name=\"jb test\" tests=\"1\" failures=\"0\""), std::string::npos)
      << xml;
  EXPECT_NE(xml.find("<testcase classname=\"E_PERMIT\" name=\"EventPropagationTest\""),
            std::string::npos)
      << xml;
  std::filesystem::remove(junit);
  // All three: the file's negative test fails, as it must, and the exit code says so.
  const CommandResult all = run("test " + permit);
  EXPECT_EQ(all.code, 1) << all.out;
  EXPECT_NE(all.out.find("E_PERMIT: Negative Test failed: transaction 1: expected no output "
                         "event, got EO"),
            std::string::npos)
      << all.out;
  EXPECT_NE(all.out.find("\n2 passed, 1 failed\n"), std::string::npos) << all.out;
  // Bad input: one line, exit code 2.
  const CommandResult none = run("test NO_SUCH_TYPE");
  EXPECT_EQ(none.code, 2) << none.out;
  EXPECT_NE(none.out.find("NO_SUCH_TYPE: no such file or folder, and no NO_SUCH_TYPE.fbt"),
            std::string::npos)
      << none.out;
}

TEST(Cli, VersionAndLogLevel) {
  const CommandResult v = run("--version");
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("jb (jointblocks) "), std::string::npos) << v.out;
  EXPECT_EQ(run("--log-level loud robot info " + kScara).code, 2);
  // A type file naming a data type defined nowhere: a warning by default, nothing when off.
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_log";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "ODD.fbt") << "<FBType Name=\"ODD\"><InterfaceList><InputVars>"
                                    "<VarDeclaration Name=\"X\" Type=\"NO_SUCH_T\"/></InputVars>"
                                    "</InterfaceList><FBNetwork/></FBType>";
  std::ofstream(dir / "odd.sys")
      << "<System Name=\"S\"><Application Name=\"A\"><SubAppNetwork><FB Name=\"O\" "
         "Type=\"ODD\"/></SubAppNetwork></Application><Device Name=\"D\"><Resource "
         "Name=\"R\"/></Device><Mapping From=\"A.O\" To=\"D.R.O\"/></System>";
  const CommandResult warned = run("check " + (dir / "odd.sys").string());
  EXPECT_EQ(warned.code, 0) << warned.out;
  EXPECT_NE(warned.out.find("jb: warning: "), std::string::npos) << warned.out;
  EXPECT_NE(warned.out.find("data type 'NO_SUCH_T' is defined nowhere"), std::string::npos)
      << warned.out;
  const CommandResult quiet = run("--log-level off check " + (dir / "odd.sys").string());
  EXPECT_EQ(quiet.out.find("warning"), std::string::npos) << quiet.out;
}

TEST(Cli, HelpForEachSubcommand) {
  for (const char* sub : {"robot info", "robot fk", "robot ik", "robot id"}) {
    const CommandResult r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(JbDemo, WritesTheSummaryTheTraceAndTheController) {
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_demo";
  std::filesystem::remove_all(dir);
  const CommandResult r = run("demo scara --no-plots --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("torque control: cycle 1500 / 1500"), std::string::npos) << r.out;
  const nlohmann::json summary = parse_json(read_file(dir / "summary.json"));
  for (const char* key :
       {"max_path_deviation_mm", "max_path_deviation_undamped_mm", "rms_path_deviation_mm",
        "final_error_mm", "max_joint_rate", "max_torque", "damped_fraction", "cycles",
        "cycle_time_us", "sim_time_s", "max_path_deviation_nu0_mm"})
    EXPECT_TRUE(summary.contains(key)) << key;
  EXPECT_EQ(summary["max_joint_rate"].size(), 4u);
  EXPECT_EQ(summary["cycles"], 1500);
  // The figures the README quotes for this run (within rounding of their last digit).
  EXPECT_NEAR(summary["max_path_deviation_undamped_mm"].get<double>(), 0.0270, 0.00051);
  EXPECT_NEAR(summary["deviation_reduction_by_nu"].get<double>(), 7.7, 0.051);
  EXPECT_EQ(summary["sim_model"], std::string(JB_EXAMPLES_DIR) + "/robots/scara.urdf");
  // Not a terminal: progress as whole lines, at most one per 10 % of each of the two runs.
  EXPECT_EQ(r.out.find('\r'), std::string::npos);
  int progress_lines = 0;
  for (std::size_t at = r.out.find("cycle "); at != std::string::npos;
       at = r.out.find("cycle ", at + 1))
    ++progress_lines;
  EXPECT_GE(progress_lines, 10);
  EXPECT_LE(progress_lines, 22);
  std::ifstream trace(dir / "trace.csv");
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header.rfind("t,q1,q2,q3,q4,qd1,qd2,qd3,qd4,qd_des1,", 0), 0u) << header;
  EXPECT_NE(header.find(",tau4,x,y,z,x_des,y_des,z_des,p1,p2,p3,p4"), std::string::npos) << header;
  int rows = 0;
  for (std::string line; std::getline(trace, line);) ++rows;
  EXPECT_EQ(rows, 1500);
  EXPECT_TRUE(std::filesystem::exists(dir / "controller.sys"));
}

TEST(JbDemo, AFileItCannotWriteIsAnError) {
  // trace.csv is a directory here: the demo cannot write it and must say so, with exit code 1.
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_unwritable";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "trace.csv");
  const CommandResult r = run("demo scara --no-plots --no-compare --out " + dir.string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("cannot write " + (dir / "trace.csv").string()), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "summary.json"));
}

TEST(JbDemo, ASimulatorModelIsHonouredOrRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_sim_model";
  std::filesystem::remove_all(dir);
  const std::string dh = JB_EXAMPLES_DIR "/robots/scara_dh.csv";
  const CommandResult r =
      run("demo scara --sim-model " + dh + " --no-plots --no-compare --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(parse_json(read_file(dir / "summary.json"))["sim_model"], dh);
  EXPECT_NE(read_file(dir / "controller.sys").find("scara_dh.csv"), std::string::npos);
  const CommandResult bad =
      run("demo scara --sim-model " JB_EXAMPLES_DIR "/robots/ur5_dh.csv --no-plots --out " +
          dir.string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("has 6 joints; the SCARA's controller drives 4"), std::string::npos)
      << bad.out;
}

/// The example SCARA with `link`'s <inertial> taken out (a URDF link that has none).
std::filesystem::path scara_without_inertial(const std::string& link, const std::string& file) {
  std::string urdf = read_file(kScara);
  const std::size_t at = urdf.find("<link name=\"" + link + "\">");
  const std::size_t begin = urdf.find("<inertial>", at);
  const std::size_t end = urdf.find("</inertial>", begin) + std::string("</inertial>").size();
  EXPECT_TRUE(at != std::string::npos && begin != std::string::npos);
  urdf.erase(begin, end - begin);
  const auto path = std::filesystem::temp_directory_path() / file;
  std::ofstream(path) << urdf;
  return path;
}

TEST(JbDemo, AMasslessLinkIsNotedAndTrackedOrRefusedWhereNothingCanMoveIt) {
  // A wrist without <inertial>: massless, said so, and the arm still tracks its line.
  const auto wrist = scara_without_inertial("wrist", "jb_cli_massless_wrist.urdf");
  const CommandResult info = run("robot info " + wrist.string());
  ASSERT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("note: link 'wrist' (moved by joint 'q3')"), std::string::npos)
      << info.out;
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_massless";
  std::filesystem::remove_all(dir);
  const CommandResult r = run("demo " + wrist.string() +
                              " --from 0.738,0.307,0.160 --to -0.338,-0.728,0.160 --no-plots "
                              "--no-compare --out " +
                              dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json summary = parse_json(read_file(dir / "summary.json"));
  // The example SCARA's own figure is 0.125 mm (docs/results.md); without the wrist's 0.5 kg
  // the controller can do as well: the bound of the paper run's test, 0.16 mm.
  EXPECT_LT(summary["max_path_deviation_mm"].get<double>(), 0.16) << r.out;
  // The quill without <inertial>: joint q4 moves no mass, torque control cannot drive it.
  const auto quill = scara_without_inertial("quill", "jb_cli_massless_quill.urdf");
  const CommandResult bad = run("demo " + quill.string() +
                                " --from 0.738,0.307,0.160 --to -0.338,-0.728,0.160 --no-plots "
                                "--no-compare --out " +
                                dir.string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("joint 'q4' moves no mass"), std::string::npos) << bad.out;
}

/// A file's text without its comments (<!-- ... --> and the Comment attributes' line).
std::string without_comments(std::string text) {
  for (std::size_t a; (a = text.find("<!--")) != std::string::npos;)
    text.erase(a, text.find("-->", a) + 3 - a);
  const std::size_t c = text.find(" Comment=\"");
  if (c != std::string::npos) text.erase(c, text.find('"', c + 10) + 1 - c);
  return text;
}

/// SIM_CONTROL's MODEL of a system file, as the file that names it resolves it (its folder).
std::filesystem::path model_of(const std::filesystem::path& sys) {
  const std::string model = test::model_of(read_file(sys));
  if (model.empty()) return {};
  return std::filesystem::weakly_canonical(sys.parent_path() / model);
}

/// The text with SIM_CONTROL's MODEL taken out (each file names it relative to its own folder).
std::string without_model(std::string text) {
  const auto at = text.find("<Parameter Name=\"MODEL\"");
  if (at != std::string::npos) text.erase(at, text.find('\n', at) - at);
  return text;
}

using test::final_state;

TEST(JbGen, WritesTheSystemJbDemoRunsAndJbRunRunsItToTheSameLastBit) {
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_gen";
  std::filesystem::remove_all(dir);
  const std::string line = " --from 0.738,0.307,0.160 --to -0.338,-0.728,0.160 --duration 1";
  const CommandResult gen = run("gen " + kScara + line + " -o " + (dir / "scara.sys").string());
  ASSERT_EQ(gen.code, 0) << gen.out;
  EXPECT_NE(gen.out.find("run it with: jb run " + (dir / "scara.sys").string()), std::string::npos)
      << gen.out;
  const CommandResult check = run("check " + (dir / "scara.sys").string());
  EXPECT_EQ(check.code, 0) << check.out;
  // The file jb demo writes for the same task and runs is this one (but for its comment).
  const CommandResult demo =
      run("demo " + kScara + line + " --no-plots --no-compare --out " + (dir / "demo").string());
  ASSERT_EQ(demo.code, 0) << demo.out;
  const std::string generated = read_file(dir / "scara.sys");
  EXPECT_EQ(without_model(without_comments(generated)),
            without_model(without_comments(read_file(dir / "demo/controller.sys"))));
  // Each names the same robot file, relative to its own folder.
  EXPECT_EQ(model_of(dir / "scara.sys"), std::filesystem::weakly_canonical(kScara));
  EXPECT_EQ(model_of(dir / "demo/controller.sys"), std::filesystem::weakly_canonical(kScara));
  // jb run: SIM_CONTROL builds the arm from the file's MODEL and runs every cycle; run twice,
  // the arm ends in the same state to the last bit, after the cycles the file asks for.
  const CommandResult first = run("run " + (dir / "scara.sys").string());
  ASSERT_EQ(first.code, 0) << first.out;
  EXPECT_NE(final_state(first.out).find("made 1500 steps"), std::string::npos) << first.out;
  EXPECT_EQ(final_state(run("run " + (dir / "scara.sys").string()).out), final_state(first.out));
  // One device per joint module: the layout jb deploy runs.
  const CommandResult per_joint = run("gen " + kScara + line + " --devices per-joint -o " +
                                      (dir / "scara_per_joint.sys").string());
  ASSERT_EQ(per_joint.code, 0) << per_joint.out;
  const CommandResult listed = run("check " + (dir / "scara_per_joint.sys").string());
  EXPECT_EQ(listed.code, 0) << listed.out;
  for (const char* device : {"Joint1", "Joint4", "Task", "Sim"})
    EXPECT_NE(listed.out.find(device), std::string::npos) << device << "\n" << listed.out;
  // Bad input is refused with exit code 2 and nothing written.
  const CommandResult bad =
      run("gen " + kScara + " --from 5,5,5 --to 0,0,0 -o " + (dir / "bad.sys").string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("out of reach"), std::string::npos) << bad.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.sys"));
}

/// `jb robot id` of a robot file at one state, as numbers.
std::vector<double> torques(const std::string& robot, const std::vector<double>& q,
                            const std::vector<double>& qd, const std::vector<double>& qdd) {
  auto list = [](const std::vector<double>& v) {
    std::string s;
    for (double x : v) s += (s.empty() ? "" : ",") + shortest_text(x);
    return s;
  };
  const CommandResult r = run("robot id " + robot + " --q " + list(q) + " --qd " + list(qd) +
                              " --qdd " + list(qdd) + " --json");
  EXPECT_EQ(r.code, 0) << r.out;
  return numbers_after(r.out, "tau");
}

TEST(JbModule, SplitThenJoinGivesTheSameTorquesAndTheSameController) {
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_module";
  std::filesystem::remove_all(dir);
  std::mt19937 rng(2);
  for (const char* file : {"robots/scara.urdf", "robots/iiwa14_dh.csv"}) {
    const std::string robot = test::examples(file);
    const std::string stem = std::filesystem::path(file).stem().string();
    const CommandResult split = run("module split " + robot + " -o " + (dir / stem).string());
    ASSERT_EQ(split.code, 0) << split.out;
    const CommandResult join =
        run("module join " + (dir / stem).string() + " -o " + (dir / (stem + ".urdf")).string());
    ASSERT_EQ(join.code, 0) << join.out;
    const int n = load_robot(robot)->size();
    for (int trial = 0; trial < 5; ++trial) {
      const auto q = test::random_vector(n, rng, 1.0);
      const auto qd = test::random_vector(n, rng, 2.0);
      const auto qdd = test::random_vector(n, rng, 4.0);
      const auto a = torques(robot, q, qd, qdd);
      const auto b = torques((dir / (stem + ".urdf")).string(), q, qd, qdd);
      ASSERT_EQ(a.size(), b.size());
      double scale = 1.0;
      for (double t : a) scale = std::max(scale, std::abs(t));
      for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(a[i], b[i], 1e-12 * scale) << file;
    }
  }
  // The modules in chain order, each on the one before.
  const CommandResult check = run("module check " + (dir / "scara").string());
  ASSERT_EQ(check.code, 0) << check.out;
  const auto at = [&](const char* s) { return check.out.find(s); };
  EXPECT_LT(at("1. q1"), at("2. q2")) << check.out;
  EXPECT_LT(at("2. q2"), at("3. q3")) << check.out;
  EXPECT_LT(at("3. q3"), at("4. q4")) << check.out;
  EXPECT_NE(at("prismatic  on q3"), std::string::npos) << check.out;
  // jb gen writes a controller for the joined arm, as for any URDF.
  const CommandResult gen =
      run("gen " + (dir / "scara.urdf").string() +
          " --from 0.738,0.307,0.160 --to -0.338,-0.728,0.160 -o " + (dir / "joined.sys").string());
  EXPECT_EQ(gen.code, 0) << gen.out;

  // A module file with a negative mass: refused, naming the file and the field.
  const auto q2 = dir / "scara" / "02_q2.module";
  std::string text = read_file(q2);
  text.replace(text.find("<mass value=\"3\"/>"), 17, "<mass value=\"-3\"/>");
  { std::ofstream(dir / "bad.module") << text; }
  const CommandResult bad = run("module check " + (dir / "bad.module").string());
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find((dir / "bad.module").string() + ": module 'q2': link mass -3 kg is not "
                                                         "positive"),
            std::string::npos)
      << bad.out;
  // Without q2 the chain has a gap: refused, nothing joined.
  std::filesystem::remove(q2);
  const CommandResult gap =
      run("module join " + (dir / "scara").string() + " -o " + (dir / "gap.urdf").string());
  EXPECT_EQ(gap.code, 2) << gap.out;
  EXPECT_NE(gap.out.find("attaches to 'q2', which is not present: the chain has a gap"),
            std::string::npos)
      << gap.out;
  EXPECT_FALSE(std::filesystem::exists(dir / "gap.urdf"));
  std::filesystem::remove_all(dir);
}

TEST(JbGen, ThePandaThroughItsTipLinkInTheDurationItCanFollow) {
  JB_REQUIRE_EXTERNAL("robots/franka_panda/panda.urdf");
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_gen_panda";
  std::filesystem::remove_all(dir);
  const std::string panda = test::external("robots/franka_panda/panda.urdf");
  const std::string line = " --tip panda_hand --from 0.4,-0.2,0.5 --to 0.4,0.2,0.5";
  // 0.4 m in 0.3 s is more than the Panda's joints can do; auto picks what they can.
  const CommandResult fast =
      run("gen " + panda + line + " --duration 0.3 -o " + (dir / "fast.sys").string());
  EXPECT_EQ(fast.code, 2) << fast.out;
  EXPECT_NE(fast.out.find("cannot be followed in 0.3 s"), std::string::npos) << fast.out;
  const CommandResult gen =
      run("gen " + panda + line + " --duration auto -o " + (dir / "panda.sys").string());
  ASSERT_EQ(gen.code, 0) << gen.out;
  EXPECT_NE(read_file(dir / "panda.sys").find("Name=\"TIP\" Value=\"&apos;panda_hand&apos;\""),
            std::string::npos);
  const std::size_t at = gen.out.find(" cycles of 1 ms");
  ASSERT_NE(at, std::string::npos) << gen.out;
  const std::string cycles =
      gen.out.substr(gen.out.rfind(' ', at - 1) + 1, at - gen.out.rfind(' ', at - 1) - 1);
  const CommandResult r = run("run " + (dir / "panda.sys").string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(final_state(r.out).find("made " + cycles + " steps"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("clamped"), std::string::npos) << r.out;  // no torque beyond a limit
}

TEST(JbDemo, ADurationTheJointsCannotFollowIsRefusedWithOneTheyCan) {
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_timing";
  std::filesystem::remove_all(dir);
  // The paper's line in 0.5 s needs q1 at about 20 rad/s; its limit is 12.
  const CommandResult fast =
      run("demo scara --duration 0.5 --no-plots --no-compare --out " + (dir / "fast").string());
  EXPECT_EQ(fast.code, 2) << fast.out;
  EXPECT_NE(fast.out.find("joint 'q1' would need"), std::string::npos) << fast.out;
  const std::size_t at = fast.out.find("it can in ");
  ASSERT_NE(at, std::string::npos) << fast.out;
  const std::string suggested = fast.out.substr(at + 10, fast.out.find(' ', at + 10) - at - 10);
  EXPECT_FALSE(std::filesystem::exists(dir / "fast" / "controller.sys"));
  // The duration it names is followed: no joint rate-limited, every rate within its limit.
  auto within_limits = [&](const std::string& name, const std::string& duration) {
    const CommandResult r = run("demo scara --duration " + duration +
                                " --no-plots --no-compare --out " + (dir / name).string());
    EXPECT_EQ(r.code, 0) << r.out;
    const nlohmann::json j = parse_json(read_file(dir / name / "summary.json"));
    for (const auto& limited : j["safety"]["rate_limited_cycles"])
      EXPECT_EQ(limited.get<int>(), 0) << name << "\n" << r.out;
    const auto rates = j["max_joint_rate"].get<std::vector<double>>();
    const auto limits = j["joint_rate_limit"].get<std::vector<double>>();
    for (std::size_t i = 0; i < rates.size(); ++i) EXPECT_LT(rates[i], limits[i]) << name;
    return j;
  };
  const nlohmann::json named = within_limits("named", suggested);
  // auto chooses that duration, and leaves the documented margin in its rehearsal.
  const nlohmann::json automatic = within_limits("auto", "auto");
  EXPECT_NEAR(automatic["duration_s"].get<double>(), std::stod(suggested), 1e-9);
  EXPECT_LE(automatic["rehearsal"]["peak_rate_ratio"].get<double>(), 0.9);
  EXPECT_GT(automatic["rehearsal"]["peak_rate_ratio"].get<double>(), 0.85);  // the shortest
  // --force runs the fast line anyway: rate-limited, and far off the line (what the check
  // spares the user).
  const CommandResult forced =
      run("demo scara --duration 0.5 --force --no-plots --no-compare "
          "--out " +
          (dir / "forced").string());
  ASSERT_EQ(forced.code, 0) << forced.out;
  const nlohmann::json f = parse_json(read_file(dir / "forced" / "summary.json"));
  EXPECT_GT(f["safety"]["rate_limited_cycles"][0].get<int>(), 0);
  EXPECT_GT(f["max_path_deviation_mm"].get<double>(),
            10.0 * named["max_path_deviation_mm"].get<double>());
}

TEST(JbDemo, ALineThatTakesAJointPastItsLimitsIsRefusedBeforeTheRun) {
  // The example SCARA with an elbow that stops at 1.5 rad: the paper's line needs 2.39.
  std::string table = read_file(JB_EXAMPLES_DIR "/robots/scara_dh.csv");
  const std::string row = "-2.6,2.6,12.0,150.0";
  ASSERT_NE(table.find(row), std::string::npos);
  table.replace(table.find(row), row.size(), "-1.5,1.5,12.0,150.0");
  const auto file = std::filesystem::temp_directory_path() / "jb_cli_scara_elbow.csv";
  const std::string args =
      " --from 0.738,0.307,0.160 --to -0.338,-0.728,0.160 --seed 0.4,-0.1,-0.5,0.24 --no-plots "
      "--no-compare --out " +
      (std::filesystem::temp_directory_path() / "jb_cli_elbow").string();
  std::ofstream(file) << table;
  const CommandResult r = run("demo " + file.string() + args);
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("takes joint 'q2'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("no duration can follow it"), std::string::npos) << r.out;
  // The same with no rate limit on any joint (a table may leave them infinite): still refused.
  for (const char* rate : {",12.0,600.0", ",12.0,150.0", ",20.0,20.0", ",1.0,200.0"}) {
    const std::size_t at = table.find(rate);
    ASSERT_NE(at, std::string::npos) << rate;
    table.replace(at + 1, std::string(rate).find(',', 1) - 1, "inf");
  }
  std::ofstream(file, std::ios::trunc) << table;
  const CommandResult unlimited = run("demo " + file.string() + args);
  EXPECT_EQ(unlimited.code, 2) << unlimited.out;
  EXPECT_NE(unlimited.out.find("takes joint 'q2'"), std::string::npos) << unlimited.out;
}

TEST(JbDemo, AFiveJointArmTracksThePositionOfItsLineAndHoldsItsRoll) {
  // examples/robots/arm5_dh.csv (base yaw, three pitch joints, wrist roll) cannot hold the
  // flange's orientation along a line: --task auto tracks the position and the rotation about
  // the wrist roll's axis (the flange's z), and a 0.2 m line is followed within 0.5 mm
  // (measured 0.0029 mm), its end reached.
  const auto dir = std::filesystem::temp_directory_path() / "jb_cli_arm5";
  std::filesystem::remove_all(dir);
  const std::string arm = JB_EXAMPLES_DIR "/robots/arm5_dh.csv";
  const std::string line =
      " --from 0.4,-0.1,0.3 --to 0.4,0.1,0.3 --duration auto --no-plots "
      "--no-compare --out ";
  const CommandResult r = run("demo " + arm + line + (dir / "auto").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = parse_json(read_file(dir / "auto" / "summary.json"));
  EXPECT_LT(j["max_path_deviation_mm"].get<double>(), 0.5);
  EXPECT_LT(j["final_error_mm"].get<double>(), 0.01);
  EXPECT_NE(read_file(dir / "auto" / "controller.sys")
                .find("Name=\"TASK\" Value=\"[1.0, 1.0, 1.0, 0.0, 0.0, 1.0]\""),
            std::string::npos);
  EXPECT_EQ(run("check " + (dir / "auto" / "controller.sys").string()).code, 0);
  // Holding the roll, the wrist turns against the base's yaw (which turns the tool about its
  // axis); with the position alone it stays where it is.
  EXPECT_GT(j["max_joint_rate"][4].get<double>(), 0.5);
  const CommandResult xyz = run("demo " + arm + " --task xyz" + line + (dir / "xyz").string());
  ASSERT_EQ(xyz.code, 0) << xyz.out;
  const nlohmann::json x = parse_json(read_file(dir / "xyz" / "summary.json"));
  EXPECT_LT(x["max_path_deviation_mm"].get<double>(), 0.5);
  EXPECT_LT(x["max_joint_rate"][4].get<double>(), 0.01);
  EXPECT_NE(read_file(dir / "xyz" / "controller.sys")
                .find("Name=\"TASK\" Value=\"[1.0, 1.0, 1.0, 0.0, 0.0, 0.0]\""),
            std::string::npos);
  // Asked for the whole pose, the joints fight over the orientation: the wrist roll spins and
  // the flange ends centimetres from the line's end (14 mm measured).
  const CommandResult pose = run("demo " + arm + " --task pose" + line + (dir / "pose").string());
  ASSERT_EQ(pose.code, 0) << pose.out;
  const nlohmann::json p = parse_json(read_file(dir / "pose" / "summary.json"));
  EXPECT_GT(p["final_error_mm"].get<double>(), 5.0);
  EXPECT_GT(p["max_joint_rate"][4].get<double>(), 1.0);
  // Weights: the orientation as far as the position allows (weighted least squares); the
  // position wins, the flange ends on the line's end (0.10 mm measured, against 14 mm).
  const CommandResult weighted =
      run("demo " + arm + " --task 1,1,1,0.01,0.01,0.01" + line + (dir / "weighted").string());
  ASSERT_EQ(weighted.code, 0) << weighted.out;
  const nlohmann::json wj = parse_json(read_file(dir / "weighted" / "summary.json"));
  EXPECT_LT(wj["max_path_deviation_mm"].get<double>(), 0.5);
  EXPECT_LT(wj["final_error_mm"].get<double>(), 0.5);
  const std::string wsys = read_file(dir / "weighted" / "controller.sys");
  const std::string wtask = R"(Name="TASK" Value="[1.0, 1.0, 1.0, 0.01, 0.01, 0.01]")";
  EXPECT_NE(wsys.find(wtask), wsys.rfind(wtask)) << "on FIRST_LINK and LAST_LINK both";
  for (const char* bad : {"1,1,1,-0.1,0,0", "1,1,1,0,0", "0,0,0,0,0,0"}) {
    const CommandResult refused =
        run("demo " + arm + " --task " + bad + line + (dir / "bad").string());
    EXPECT_EQ(refused.code, 2) << bad;
    EXPECT_NE(refused.out.find(std::string("--task '") + bad + "'"), std::string::npos)
        << refused.out;
  }
  // A task that does not parse is named; a yaw of the world, about no fixed axis of this arm's
  // flange, is refused before the run with the joint that makes it so.
  const CommandResult bad = run("demo " + arm + " --task xyz,spin" + line + (dir / "bad").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("'spin' is none of pose, xyz, rx, ry, rz, yaw"), std::string::npos)
      << bad.out;
  const CommandResult yaw = run("demo " + arm + " --task xyz,yaw" + line + (dir / "yaw").string());
  EXPECT_EQ(yaw.code, 2);
  EXPECT_NE(yaw.out.find("joint 'shoulder' does not"), std::string::npos) << yaw.out;
  // The SCARA's flange z stays vertical: the base's yaw is its rz.
  const CommandResult scara_yaw = run("gen " + kScara +
                                      " --from 0.738,0.307,0.160 --to -0.338,-0.728,0.160 "
                                      "--task xyz,yaw -o " +
                                      (dir / "scara_yaw.sys").string());
  ASSERT_EQ(scara_yaw.code, 0) << scara_yaw.out;
  EXPECT_NE(read_file(dir / "scara_yaw.sys")
                .find("Name=\"TASK\" Value=\"[1.0, 1.0, 1.0, 0.0, 0.0, 1.0]\""),
            std::string::npos);
}

TEST(JbDemo, BadArgumentsAreRefusedWithExitCode2) {
  const auto bad = std::filesystem::temp_directory_path() / "jb_cli_bad";
  EXPECT_EQ(run("demo scara --M 0 --no-plots --out " + bad.string()).code, 2);
  for (const char* args : {"--from 0.7x,0,0 --to 0,0,0", "--from 0.7,,0 --to 0,0,0",
                           "--from 0.7,0,0 --to 0,0,nan", "--seed 1,2,three"}) {
    const CommandResult strict = run(std::string("demo scara ") + args + " --no-plots");
    EXPECT_EQ(strict.code, 2) << args << "\n" << strict.out;
    EXPECT_NE(strict.out.find("is not a finite number"), std::string::npos) << strict.out;
  }
  const CommandResult r = run("demo no_such_robot.urdf --from 0,0,0 --to 1,0,0 --no-plots");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no_such_robot.urdf"), std::string::npos) << r.out;
  EXPECT_NE(
      run("demo " JB_EXAMPLES_DIR "/robots/ur5_dh.csv --no-plots").out.find("--from and --to"),
      std::string::npos);
}

}  // namespace
}  // namespace jb
