// `jb robot` from the outside: real processes, their JSON, their exit codes.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "external_data.hpp"
#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

struct CommandResult {
  int code;
  std::string out;  // stdout and stderr together
};

CommandResult run(const std::string& args) {
  const std::string cmd = std::string(JB_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::size_t n = fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::vector<double> numbers_after(const std::string& json, const std::string& key) {
  const auto pos = json.find("\"" + key + "\": [");
  EXPECT_NE(pos, std::string::npos) << json;
  if (pos == std::string::npos) return {};
  const auto end = json.find(']', pos);
  std::vector<double> out;
  std::string body = json.substr(pos + key.size() + 5, end - pos - key.size() - 5);
  std::stringstream ss(body);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(std::stod(cell));
  return out;
}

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
  Eigen::Map<const Eigen::Vector4d> v(qdot.data());
  EXPECT_NEAR((J * v)(0), 0.1, 1e-12);
  EXPECT_NEAR((J * v)(1), 0.0, 1e-12);

  const CommandResult fk = run("robot fk " + kScara + " --q 0,0,0,0.24 --json");
  ASSERT_EQ(fk.code, 0) << fk.out;
  const auto p = numbers_after(fk.out, "p");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0], 0.8, 1e-15);
  EXPECT_NEAR(p[2], 0.16, 1e-15);
}

TEST(Cli, InfoListsTheJoints) {
  JB_REQUIRE_EXTERNAL("robots/franka_panda/panda.urdf");
  const CommandResult r = run("robot info " + test::external("robots/franka_panda/panda.urdf") +
                              " --tip panda_hand --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("\"dof\": 7"), std::string::npos);
  EXPECT_NE(r.out.find("\"panda_joint7\""), std::string::npos);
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

TEST(Cli, RunAndCheckSystems) {
  const std::string blinky = test::examples("blinky.sys");
  const CommandResult check = run("check " + blinky);
  EXPECT_EQ(check.code, 0) << check.out;
  EXPECT_NE(check.out.find("ok (5 blocks in 1 resources)"), std::string::npos) << check.out;
  const CommandResult r = run("run " + blinky + " --for 600ms");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("lamp TRUE\nlamp FALSE"), std::string::npos) << r.out;
  const CommandResult export_types = run("types --export /tmp/jb_cli_types");
  EXPECT_EQ(export_types.code, 0) << export_types.out;
  EXPECT_TRUE(std::filesystem::exists("/tmp/jb_cli_types/E_CTU.fbt"));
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
  const CommandResult bad = run("check " + test::external("iec61499/Skills.sys"));
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("unknown block type 'IAS_Skill_Full'"), std::string::npos) << bad.out;
  // A tree that is not a chain.
  const CommandResult panda = run("robot info " + test::external("robots/franka_panda/panda.urdf"));
  EXPECT_EQ(panda.code, 2) << panda.out;
  EXPECT_NE(panda.out.find("not a chain"), std::string::npos) << panda.out;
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
  std::ifstream summary(dir / "summary.json");
  std::stringstream json;
  json << summary.rdbuf();
  for (const char* key :
       {"max_path_deviation_mm", "max_path_deviation_undamped_mm", "rms_path_deviation_mm",
        "final_error_mm", "max_joint_rate", "max_torque", "damped_fraction", "cycles",
        "cycle_time_us", "sim_time_s", "max_path_deviation_nu0_mm"})
    EXPECT_NE(json.str().find(std::string("\"") + key + "\""), std::string::npos) << key;
  EXPECT_EQ(numbers_after(json.str(), "max_joint_rate").size(), 4u);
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

TEST(JbDemo, BadArgumentsAreRefusedWithExitCode2) {
  EXPECT_EQ(run("demo scara --M 0 --no-plots --out /tmp/jb_cli_bad").code, 2);
  const CommandResult r = run("demo no_such_robot.urdf --from 0,0,0 --to 1,0,0 --no-plots");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.out.find("no_such_robot.urdf"), std::string::npos) << r.out;
  EXPECT_NE(
      run("demo " JB_EXAMPLES_DIR "/robots/ur5_dh.csv --no-plots").out.find("--from and --to"),
      std::string::npos);
}

}  // namespace
}  // namespace jb
