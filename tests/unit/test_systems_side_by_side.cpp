// A system is an object: two in one process, each with its drive 'arm', its own buses and its
// own test report, run at once and each computes what it computes alone. Before every system
// had its services, the second arm named 'arm' replaced the first in a process-wide registry
// and both controllers drove one arm.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <thread>

#include "command.hpp"
#include "jointblocks/scenario/tracking_run.hpp"

namespace jb {
namespace {

namespace fs = std::filesystem;
using scenario::TrackingRecord;
using scenario::TrackingTask;

Result<TrackingRecord> run(const TrackingTask& task, const fs::path& file) {
  return scenario::run_tracking(task, file);
}

/// The same q, rates and torques in every cycle and the same final state, to the bit.
void expect_same_run(const TrackingRecord& a, const TrackingRecord& b, const char* what) {
  EXPECT_EQ(a.q, b.q) << what;
  EXPECT_EQ(a.qd, b.qd) << what;
  EXPECT_EQ(a.tau, b.tau) << what;
  EXPECT_EQ(a.final_q, b.final_q) << what;
  EXPECT_EQ(a.t.size(), b.t.size()) << what;
}

TEST(SystemsSideBySide, TwoScaraSystemsWithTheSameDriveNameRunAtOnceEachToItsOwnResult) {
  test::ScratchDir dir("jb_side_by_side");
  const TrackingTask task = scenario::paper_scara_task(JB_EXAMPLES_DIR);
  auto alone = run(task, dir.path / "alone.sys");
  ASSERT_TRUE(alone) << alone.error().message;
  ASSERT_EQ(alone->t.size(), 1500u);
  // The second runs another line (a nearer end): its result differs from the first's, so a
  // controller that drove the other's arm could not give both their own.
  TrackingTask other = task;
  other.controller.points.back() = Vec3(-0.300, -0.700, 0.160);
  auto other_alone = run(other, dir.path / "other_alone.sys");
  ASSERT_TRUE(other_alone) << other_alone.error().message;
  ASSERT_NE(alone->final_q, other_alone->final_q);

  Result<TrackingRecord> second = Error{"not run"};
  std::thread t([&] { second = run(other, dir.path / "second.sys"); });
  auto first = run(task, dir.path / "first.sys");
  t.join();
  ASSERT_TRUE(first) << first.error().message;
  ASSERT_TRUE(second) << second.error().message;
  expect_same_run(*first, *alone, "the first system, run beside the second");
  expect_same_run(*second, *other_alone, "the second system, run beside the first");
}

TEST(SystemsSideBySide, AnInProcessSystemAndADistributedOneRunAtOnce) {
  test::ScratchDir dir("jb_side_by_side");
  const TrackingTask task = scenario::paper_scara_task(JB_EXAMPLES_DIR);
  auto alone = run(task, dir.path / "alone.sys");
  ASSERT_TRUE(alone) << alone.error().message;
  TrackingTask distributed = task;
  distributed.distribution.enabled = true;
  distributed.distribution.jb = JB_BINARY;
  distributed.distribution.logs = dir.path / "devices";
  distributed.distribution.domain = 120 + getpid() % 80;
  distributed.distribution.watchdog_s = 0.5;  // two cores shared by seven processes and a run
  distributed.controller.system = distributed.controller.application = "ScaraDistributed";

  Result<TrackingRecord> far = Error{"not run"};
  std::thread t([&] { far = run(distributed, dir.path / "distributed.sys"); });
  auto here = run(task, dir.path / "here.sys");
  t.join();
  ASSERT_TRUE(here) << here.error().message;
  ASSERT_TRUE(far) << far.error().message;
  ASSERT_TRUE(far->distributed);
  EXPECT_TRUE(far->distributed->failure.empty()) << far->distributed->failure;
  expect_same_run(*here, *alone, "the in-process system, run beside the distributed one");
  // The distributed controller computes what the in-process one does, to the bit
  // (docs/distribution.md), while the other runs in the same process.
  EXPECT_EQ(far->q, alone->q);
  EXPECT_EQ(far->tau, alone->tau);
  EXPECT_EQ(far->final_q, alone->final_q);
  // And what the joints report with their torques.
  EXPECT_EQ(far->qd_des, alone->qd_des);
  EXPECT_EQ(far->p, alone->p);
  EXPECT_EQ(far->rate_limited, alone->rate_limited);
}

}  // namespace
}  // namespace jb
