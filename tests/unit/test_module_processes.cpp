// Plug and produce with real processes: every joint module a `jb module run` started with only
// its own file, one `jb assemble` holding the body and the planner, Fast DDS between them on
// loopback. The arm assembled runs the controller `jb gen` writes for the joined URDF and gives
// the same q to the last bit (the SCARA and a 7-joint arm); what is not an arm is refused and
// nothing moves.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "command.hpp"
#include "jointblocks/common/child_process.hpp"
#include "test_chains.hpp"

namespace jb {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kJb = JB_BINARY;
const std::string kScaraLine = "--from 0.738,0.307,0.160 --to -0.338,-0.728,0.160";

using test::read_file;

using test::final_state;

/// A robot name no other run on this host uses.
std::string robot_name(const std::string& what) {
  return what + std::to_string(::getpid());
}

/// One `jb module run` per file, its output into DIR/<file>.log.
std::vector<ChildProcess> start_modules(const std::vector<fs::path>& files,
                                        const std::string& robot, const fs::path& dir) {
  std::vector<ChildProcess> out;
  for (const auto& f : files) {
    auto p = ChildProcess::spawn(
        {kJb, "module", "run", f.string(), "--robot", robot, "--wait", "60s"},
        dir / (f.filename().string() + "." + std::to_string(out.size()) + ".log"));
    EXPECT_TRUE(p) << p.error().message;
    out.push_back(std::move(*p));
  }
  return out;
}

std::vector<fs::path> module_files(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".module") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

/// Assembles the arm of `files`, runs its line, and checks it against `jb gen` + `jb run` of the
/// joined URDF: the same system (but for the comment and MODEL's path) and the same final q.
void expect_assembled_as_generated(const std::vector<fs::path>& files, const std::string& line,
                                   const std::string& what) {
  const test::ScratchDir dir("jb_assemble_" + what);
  const std::string robot = robot_name(what);
  auto modules = start_modules(files, robot, dir.path);
  // The watchdog is test_faults' subject; here nine processes share two cores, and a process
  // held by the host for longer than a lockstep cycle's 15 ms is not what is checked.
  const test::CommandResult assembled = test::shell(
      kJb + " assemble --robot " + robot + " --modules " + std::to_string(files.size()) + " " +
      line + " --watchdog 2s --out " + (dir.path / "out").string());
  if (assembled.code != 0) {
    for (auto& m : modules) m.stop(5000);
    std::string logs;
    for (const auto& e : fs::directory_iterator(dir.path)) {
      if (e.path().extension() == ".log")
        logs += "--- " + e.path().filename().string() + "\n" + read_file(e.path());
    }
    FAIL() << assembled.out << "\nthe modules' logs:\n" << logs;
  }
  EXPECT_NE(assembled.out.find("an arm of " + std::to_string(files.size()) + " modules"),
            std::string::npos)
      << assembled.out;
  for (auto& m : modules) {
    const int status = m.stop(20000);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << describe_wait_status(status);
  }
  const fs::path urdf = dir.path / "out" / (robot + ".urdf");
  const test::CommandResult gen =
      test::shell(kJb + " gen " + urdf.string() + " " + line + " --devices per-joint -o " +
                  (dir.path / "gen" / "controller.sys").string());
  ASSERT_EQ(gen.code, 0) << gen.out;
  auto without_comments_and_model = [](std::string s) {
    for (std::size_t a; (a = s.find("<!--")) != std::string::npos;)
      s.erase(a, s.find("-->", a) + 3 - a);
    const auto m = s.find("Name=\"MODEL\"");
    if (m != std::string::npos) s.erase(m, s.find("/>", m) - m);
    return s;
  };
  EXPECT_EQ(without_comments_and_model(read_file(dir.path / "out" / "controller.sys")),
            without_comments_and_model(read_file(dir.path / "gen" / "controller.sys")));
  // The same controller in one process, from jb gen's file: the same q to the last bit.
  const test::CommandResult single =
      test::shell(kJb + " run " + (dir.path / "gen" / "controller.sys").string());
  ASSERT_EQ(single.code, 0) << single.out;
  EXPECT_EQ(final_state(assembled.out), final_state(single.out));
  EXPECT_NE(final_state(single.out).find("made "), std::string::npos) << single.out;
}

TEST(ModuleProcesses, TheScaraAssembledFromItsModulesRunsAsJbGenWritesIt) {
  expect_assembled_as_generated(module_files(test::examples("modules/scara")), kScaraLine, "scara");
}

TEST(ModuleProcesses, ASevenJointArmAssembledFromItsModulesRunsAsJbGenWritesIt) {
  const test::ScratchDir split("jb_assemble_split");
  const test::CommandResult r =
      test::shell(kJb + " module split " + test::examples("robots/iiwa14_dh.csv") + " -o " +
                  split.path.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto files = module_files(split.path);
  ASSERT_EQ(files.size(), 7u);
  expect_assembled_as_generated(files, "--from 0.55,-0.3,0.45 --to 0.45,0.35,0.6 --duration 2",
                                "iiwa");
}

/// Waits (up to `within`) until `file` holds `text`; false if it never does.
bool wait_for_text(const fs::path& file, const std::string& text,
                   std::chrono::milliseconds within = 60000ms) {
  const auto until = std::chrono::steady_clock::now() + within;
  while (std::chrono::steady_clock::now() < until) {
    if (read_file(file).find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(20ms);
  }
  return false;
}

/// The assembler's line that says where generation `g` started (the options a fresh
/// assembler takes to start there), as options.
std::string start_of(const std::string& log, int g) {
  const std::string key = "generation " + std::to_string(g) + ": placed";
  const auto at = log.find(key);
  if (at == std::string::npos) return "";
  const auto from = log.find("its start: ", at) + 11;
  return log.substr(from, log.find('\n', from) - from);
}

/// The last final state of the log (each generation's Sim reports one).
std::string last_final_state(const std::string& log) {
  const auto at = log.rfind("drive 'arm' made");
  return at == std::string::npos ? "(none)" : final_state(log.substr(at));
}

/// `jb assemble --robot ROBOT --modules 4` on a short line (6 s) the arm can follow again from
/// wherever it is held, `extra` options after it, its output into DIR/assemble.log.
Result<ChildProcess> start_assembler(const std::string& robot, const fs::path& dir,
                                     const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {kJb,          "assemble",
                                   "--robot",    robot,
                                   "--modules",  "4",
                                   "--from",     "0.55,0.25,0.16",
                                   "--to",       "0.35,0.5,0.16",
                                   "--duration", "6",
                                   "--watchdog", "2s",
                                   "--out",      (dir / "out").string()};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return ChildProcess::spawn(argv, dir / "assemble.log");
}

/// Waits for `p` to end; its wait status.
int wait_for_end(ChildProcess& p) {
  while (!p.poll()) std::this_thread::sleep_for(50ms);
  return *p.poll();
}

TEST(ModuleProcesses, AQuillSwappedWhileTheArmTracksReformsItAndRunsOnAsAFreshAssembly) {
  // The SCARA tracks its line; its quill's process is stopped (a removal at the tool: the arm
  // re-forms at once with three modules), then a longer, heavier quill is plugged in (an
  // addition: four again). The modules that stay keep their processes; what runs after the
  // last change is what a fresh assembler started from that state runs, to the last bit.
  const test::ScratchDir dir("jb_reform");
  const std::string robot = robot_name("reform");
  const fs::path scara = test::examples("modules/scara");
  auto modules = start_modules(module_files(scara), robot, dir.path);
  const fs::path log = dir.path / "assemble.log";
  auto assembler = start_assembler(robot, dir.path);
  ASSERT_TRUE(assembler) << assembler.error().message;
  ASSERT_TRUE(wait_for_text(log, "generation 1: placed")) << read_file(log);
  std::this_thread::sleep_for(1000ms);
  const int q4_status = modules[3].stop(10000);
  EXPECT_TRUE(WIFEXITED(q4_status)) << describe_wait_status(q4_status);
  ASSERT_TRUE(wait_for_text(log, "generation 2: its first cycle")) << read_file(log);
  std::this_thread::sleep_for(500ms);
  auto longer = start_modules({test::examples("modules/parts/q4_long.module")}, robot, dir.path);
  const int status = wait_for_end(*assembler);
  const std::string out = read_file(log);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_NE(out.find("change: went: q4 (pid " + std::to_string(modules[3].pid())),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("generation 2: placed 3 modules (q1 q2 q3)"), std::string::npos) << out;
  EXPECT_NE(out.find("change: came: q4_long (pid " + std::to_string(longer[0].pid())),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("generation 3: placed 4 modules (q1 q2 q3 q4_long)"), std::string::npos)
      << out;
  EXPECT_EQ(out.find("generation 4"), std::string::npos) << out;
  // q1, q2 and q3 ran every generation in the process they started in.
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string m = read_file(
        dir.path / (module_files(scara)[k].filename().string() + "." + std::to_string(k) + ".log"));
    for (int g = 1; g <= 3; ++g)
      EXPECT_NE(m.find("placed as Joint" + std::to_string(k + 1) + " (generation " +
                       std::to_string(g) + ")"),
                std::string::npos)
          << m;
  }
  // Each re-formation recorded, from the change to the new controller's first cycle.
  const std::string record = read_file(dir.path / "out" / "reconfigurations.json");
  EXPECT_NE(record.find("\"modules_after\": [\n      \"q1\",\n      \"q2\",\n      \"q3\"\n    ]"),
            std::string::npos)
      << record;
  EXPECT_NE(record.find("\"q4_long\""), std::string::npos) << record;
  EXPECT_EQ(record.find("\"resumed_after_ms\": null"), std::string::npos) << record;
  for (auto& m : modules) m.stop(5000);
  for (auto& m : longer) m.stop(5000);

  // A fresh assembler of the same four modules, started where generation 3 started.
  const std::string start = start_of(out, 3);
  ASSERT_NE(start.find("--qd0="), std::string::npos) << out;
  const std::string fresh_robot = robot_name("fresh");
  auto fresh_modules =
      start_modules({module_files(scara)[0], module_files(scara)[1], module_files(scara)[2],
                     test::examples("modules/parts/q4_long.module")},
                    fresh_robot, dir.path / "out");
  const test::CommandResult fresh =
      test::shell(kJb + " assemble --robot " + fresh_robot + " --modules 4 " + start +
                  " --duration 6 --watchdog 2s --out " + (dir.path / "fresh").string());
  for (auto& m : fresh_modules) m.stop(5000);
  ASSERT_EQ(fresh.code, 0) << fresh.out;
  EXPECT_EQ(start_of(fresh.out, 1), start) << fresh.out;
  EXPECT_EQ(last_final_state(out), last_final_state(fresh.out)) << out << "\n" << fresh.out;
  EXPECT_NE(last_final_state(fresh.out).find("made 6500 steps"), std::string::npos) << fresh.out;
}

TEST(ModuleProcesses, AModuleInsertedBetweenTwoWhileTheArmTracksReformsTheArmAroundIt) {
  // A short wrist (q2b) plugged in after q2: refused while q2's output holds q3. Then q3 is
  // remounted on it: its file now says so, and SIGHUP makes its process announce that (a new
  // description: a swap). The arm re-forms with five modules; q3 keeps its process.
  const test::ScratchDir dir("jb_insert");
  const std::string robot = robot_name("insert");
  const fs::path scara = test::examples("modules/scara");
  const std::string q2 = read_file(scara / "02_q2.module");
  std::string q2b = q2;
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"id=\"q2\"", "id=\"q2b\""},
           {"<attach to=\"q1\"/>", "<attach to=\"q2\"/>"},
           {"name=\"q2\"", "name=\"q2b\""},
           {"name=\"forearm\"", "name=\"extension\""},
           {"<origin xyz=\"0.2 0 0\"/>", "<origin xyz=\"0.05 0 0\"/>"},
           {"<mass value=\"3\"/>", "<mass value=\"0.5\"/>"},
           {"<origin xyz=\"0.4 0 0\" rpy=\"3.141592653589793 -0 0\"/>",
            "<origin xyz=\"0.1 0 0\"/>"}}) {
    const auto at = q2b.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    q2b.replace(at, from.size(), to);
  }
  { std::ofstream(dir.path / "q2b.module") << q2b; }
  const fs::path q3_file = dir.path / "03_q3.module";
  fs::copy_file(scara / "03_q3.module", q3_file);
  const auto files = module_files(scara);
  auto modules = start_modules({files[0], files[1], q3_file, files[3]}, robot, dir.path);
  const fs::path log = dir.path / "assemble.log";
  auto assembler = start_assembler(robot, dir.path);
  ASSERT_TRUE(assembler) << assembler.error().message;
  ASSERT_TRUE(wait_for_text(log, "generation 1: placed")) << read_file(log);
  std::this_thread::sleep_for(500ms);
  auto wrist = start_modules({dir.path / "q2b.module"}, robot, dir.path);
  ASSERT_TRUE(wait_for_text(log, "one output holds one module")) << read_file(log);
  std::string q3 = read_file(q3_file);
  q3.replace(q3.find("<attach to=\"q2\"/>"), 17, "<attach to=\"q2b\"/>");
  { std::ofstream(q3_file) << q3; }
  ::kill(modules[2].pid(), SIGHUP);
  const int status = wait_for_end(*assembler);
  const std::string out = read_file(log);
  for (auto& m : modules) m.stop(5000);
  for (auto& m : wrist) m.stop(5000);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  EXPECT_NE(out.find("generation 2: placed 5 modules (q1 q2 q2b q3 q4)"), std::string::npos) << out;
  const std::string pid3 = std::to_string(modules[2].pid());
  EXPECT_NE(out.find("went: q3 (pid " + pid3), std::string::npos) << out;
  EXPECT_NE(out.find("came: q3 (pid " + pid3), std::string::npos) << out;
  const std::string q3_log = read_file(dir.path / ("03_q3.module.2.log"));
  EXPECT_NE(q3_log.find("announced its new description"), std::string::npos) << q3_log;
  EXPECT_NE(q3_log.find("placed as Joint3 (generation 1)"), std::string::npos) << q3_log;
  EXPECT_NE(q3_log.find("placed as Joint4 (generation 2)"), std::string::npos) << q3_log;
  EXPECT_NE(read_file(dir.path / "out" / (robot + ".urdf")).find("name=\"extension\""),
            std::string::npos);
}

TEST(ModuleProcesses, TwoChangesThatOverlapAreTakenOneAfterTheOther) {
  // The quill pulled and the longer one plugged in at once: the second change arrives while
  // the first re-forms (or with it). Neither is lost: the arm ends with the longer quill.
  const test::ScratchDir dir("jb_overlap");
  const std::string robot = robot_name("overlap");
  auto modules = start_modules(module_files(test::examples("modules/scara")), robot, dir.path);
  const fs::path log = dir.path / "assemble.log";
  auto assembler = start_assembler(robot, dir.path);
  ASSERT_TRUE(assembler) << assembler.error().message;
  ASSERT_TRUE(wait_for_text(log, "generation 1: placed")) << read_file(log);
  std::this_thread::sleep_for(500ms);
  ::kill(modules[3].pid(), SIGTERM);
  auto longer = start_modules({test::examples("modules/parts/q4_long.module")}, robot, dir.path);
  const int status = wait_for_end(*assembler);
  const std::string out = read_file(log);
  for (auto& m : modules) m.stop(5000);
  for (auto& m : longer) m.stop(5000);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << out;
  const auto last = out.rfind(": placed ");
  ASSERT_NE(last, std::string::npos) << out;
  EXPECT_EQ(out.find(": placed 4 modules (q1 q2 q3 q4_long)"), last) << out;
  // Each generation starts where the one before held the arm, never at the defaults a
  // generation ended before its body was made would leave (q1 = 0 is not on this line).
  for (int g = 2; !start_of(out, g).empty(); ++g)
    EXPECT_EQ(start_of(out, g).find("--q0=0,"), std::string::npos) << start_of(out, g);
  EXPECT_NE(out.find("went: q4 (pid " + std::to_string(modules[3].pid())), std::string::npos)
      << out;
  EXPECT_NE(out.find("came: q4_long (pid " + std::to_string(longer[0].pid())), std::string::npos)
      << out;
}

TEST(ModuleProcesses, AModuleKilledMidChainHoldsTheArmUntilAnotherClosesTheGapOrRegapEnds) {
  // q2's process killed while the arm tracks: the rest is no arm (q3 hangs on nothing), so the
  // arm is held; a new q2 process closes the gap and the arm re-forms with all four. Killed
  // again with none to follow, the hold ends the run after --regap with the fault's exit code (a
  // killed process is seen gone within the module's 500 ms lease, docs/modules.md).
  const test::ScratchDir dir("jb_regap");
  const std::string robot = robot_name("regap");
  const auto files = module_files(test::examples("modules/scara"));
  auto modules = start_modules(files, robot, dir.path);
  const fs::path log = dir.path / "assemble.log";
  auto assembler = start_assembler(robot, dir.path, {"--regap", "4s"});
  ASSERT_TRUE(assembler) << assembler.error().message;
  ASSERT_TRUE(wait_for_text(log, "generation 1: placed")) << read_file(log);
  std::this_thread::sleep_for(800ms);
  modules[1].kill();
  ASSERT_TRUE(wait_for_text(log, "no arm to re-form yet")) << read_file(log);
  auto again = start_modules({files[1]}, robot, dir.path);
  ASSERT_TRUE(wait_for_text(log, "generation 2: its first cycle")) << read_file(log);
  std::this_thread::sleep_for(500ms);
  again[0].kill();
  const int status = wait_for_end(*assembler);
  const std::string out = read_file(log);
  for (auto& m : modules) m.stop(5000);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 5) << out;
  EXPECT_NE(out.find("change: went: q2 (pid " + std::to_string(modules[1].pid())),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("attaches to 'q2', which is not present"), std::string::npos) << out;
  EXPECT_NE(out.find("generation 2: placed 4 modules (q1 q2 q3 q4)"), std::string::npos) << out;
  EXPECT_NE(out.find("came: q2 (pid " + std::to_string(again[0].pid())), std::string::npos) << out;
  EXPECT_EQ(out.find("generation 3"), std::string::npos) << out;
  EXPECT_NE(out.find("the arm was held for 4s (--regap)"), std::string::npos) << out;
  EXPECT_NE(out.find("state and torques finite"), std::string::npos) << out;
}

TEST(ModuleProcesses, TheModulesDemoSwapsTheQuillMidLineAndReportsTheReconfiguration) {
  const test::ScratchDir dir("jb_demo_modules");
  const test::CommandResult r = test::shell(
      kJb + " demo scara --modules --no-plots --watchdog 2s --out " + (dir.path / "out").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto summary = nlohmann::json::parse(read_file(dir.path / "out" / "summary.json"));
  const auto& c = summary.at("reconfiguration");
  ASSERT_TRUE(c.is_object()) << summary.dump(2);
  EXPECT_EQ(c.at("modules_before"), nlohmann::json({"q1", "q2", "q3", "q4"}));
  EXPECT_EQ(c.at("modules_after"), nlohmann::json({"q1", "q2", "q3", "q4_long"}));
  // One change, the swap: the new quill was refused while q3's output was taken.
  EXPECT_EQ(summary.at("reconfigurations").size(), 1u) << summary.dump(2);
  EXPECT_NE(r.out.find("one output holds one module"), std::string::npos) << r.out;
  // Held after 40 % of the first line's 2.5 s (2 s and the settling: the swap begins there,
  // and the new quill's process takes its time to start), before its end, in the arm's time.
  const double held = c.at("held_at_s").get<double>();
  EXPECT_GT(held, 1.0) << summary.dump(2);
  EXPECT_LT(held, 2.5) << summary.dump(2);
  EXPECT_DOUBLE_EQ(summary.at("generations")[1].at("t0_s").get<double>(), held);
  EXPECT_GT(c.at("resumed_after_ms").get<double>(), 0.0);
  ASSERT_EQ(summary.at("generations").size(), 2u);
  EXPECT_EQ(summary.at("generations")[1].at("cycles"), 2501) << summary.dump(2);
  // The trace runs on through the swap: the second generation starts where the first held.
  const std::string trace = read_file(dir.path / "out" / "trace.csv");
  EXPECT_NE(trace.find("\n1.000000,1,"), std::string::npos);
  char row[40];
  std::snprintf(row, sizeof row, "\n%.6f,2,", held + 2.5);
  EXPECT_NE(trace.find(row), std::string::npos) << row;
}

/// Runs `jb assemble` on the modules of `files` (waiting 5 s for `expect` of them), `during`
/// meanwhile, and returns its result; the modules are stopped after it, and none of them may
/// have run a device.
test::CommandResult refused_assembly(
    const std::vector<fs::path>& files, int expect, const std::string& what,
    const std::function<void(std::vector<ChildProcess>&)>& during = {}) {
  const test::ScratchDir dir("jb_refused_" + what);
  const std::string robot = robot_name(what);
  auto modules = start_modules(files, robot, dir.path);
  auto assembling = std::async(std::launch::async, [&] {
    return test::shell(kJb + " assemble --robot " + robot + " --modules " + std::to_string(expect) +
                       " --wait 5s " + kScaraLine + " --out " + (dir.path / "out").string());
  });
  if (during) during(modules);
  const test::CommandResult r = assembling.get();
  for (auto& m : modules) m.stop(5000);
  for (const auto& e : fs::directory_iterator(dir.path)) {
    if (e.path().extension() != ".log") continue;
    const std::string log = read_file(e.path());
    EXPECT_EQ(log.find("placed as"), std::string::npos) << e.path() << "\n" << log;
  }
  EXPECT_FALSE(fs::exists(dir.path / "out" / "controller.sys"));
  return r;
}

TEST(ModuleProcesses, AGapADuplicateAndALapsedModuleAreRefusedAndNothingMoves) {
  const fs::path scara = test::examples("modules/scara");
  const auto all = module_files(scara);
  // q2 missing: a gap.
  auto gap = refused_assembly({all[0], all[2], all[3]}, 3, "gap");
  EXPECT_EQ(gap.code, 2) << gap.out;
  EXPECT_NE(gap.out.find("attaches to 'q2', which is not present: the chain has a gap"),
            std::string::npos)
      << gap.out;
  EXPECT_NE(gap.out.find("nothing moves"), std::string::npos) << gap.out;
  // Two processes with q1's file: one identifier, two modules.
  auto duplicate = refused_assembly({all[0], all[0], all[1], all[2], all[3]}, 5, "duplicate");
  EXPECT_EQ(duplicate.code, 2) << duplicate.out;
  EXPECT_NE(duplicate.out.find("have the same identifier"), std::string::npos) << duplicate.out;
  // q2's process killed while the assembler waits (for a fifth module): its lease lapses, and
  // the chain has a gap.
  auto lapsed = refused_assembly(all, 5, "lapsed", [](std::vector<ChildProcess>& modules) {
    std::this_thread::sleep_for(2000ms);  // every module announced and heard
    modules[1].kill();
  });
  EXPECT_EQ(lapsed.code, 2) << lapsed.out;
  EXPECT_NE(lapsed.out.find("attaches to 'q2', which is not present"), std::string::npos)
      << lapsed.out;
  EXPECT_NE(lapsed.out.find("module 'q2' (pid "), std::string::npos) << lapsed.out;
  EXPECT_NE(lapsed.out.find("its lease of 500 ms lapsed"), std::string::npos) << lapsed.out;
}

TEST(ModuleProcesses, ABadModuleFileIsNeverAnnounced) {
  const test::ScratchDir dir("jb_bad_module");
  std::string text = read_file(test::examples("modules/scara/02_q2.module"));
  text.replace(text.find("velocity=\"12\""), 13, "velocity=\"0\"");
  { std::ofstream(dir.path / "q2.module") << text; }
  const test::CommandResult r = test::shell(
      kJb + " module run " + (dir.path / "q2.module").string() + " --robot " + robot_name("bad"));
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("q2.module: module 'q2': joint limit velocity 0 is not a positive rate"),
            std::string::npos)
      << r.out;
}

}  // namespace
}  // namespace jb
