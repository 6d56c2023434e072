// Scale: generated chains of 16, 32 and 64 joints (a DH table each, tests/support/snake_chain.hpp)
// load, run in one process through the same generator, loader and blocks as the SCARA, and
// track a 0.4 m line in torque mode on Bullet. The cycle time against n is a benchmark
// (bench_controller, docs/performance.md), not a test.
#include <gtest/gtest.h>

#include <cmath>

#include "jointblocks/scenario/tracking_run.hpp"
#include "snake_chain.hpp"

namespace jb {
namespace {

class Scale : public ::testing::TestWithParam<int> {};

TEST_P(Scale, AGeneratedChainTracksItsLine) {
  const int n = GetParam();
  scenario::TrackingTask task;
  task.controller_model = task.sim_model = test::write_snake_dh_table(n).string();
  task.controller.system = task.controller.application = "Snake" + std::to_string(n);
  task.controller.points = {Vec3(0.5, -0.2, 0.4), Vec3(0.5, 0.2, 0.4)};
  task.seed.assign(static_cast<std::size_t>(n), 0.1);  // a gentle curve to start the search
  task.timing = scenario::TimingCheck::Auto;
  const auto file =
      std::filesystem::temp_directory_path() / ("jb_snake_" + std::to_string(n) + ".sys");
  auto r = scenario::run_tracking(task, file);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->n, n);
  // Measured 0.0063, 0.027 and 0.0106 mm (16, 32, 64 joints; docs/performance.md): bound at
  // 0.05 mm, twice the worst; the end reached to a micrometre.
  double worst = 0.0;
  for (double d : r->deviation) worst = std::max(worst, d);
  EXPECT_LT(worst, 0.05e-3) << n << " joints";
  EXPECT_LT(r->final_error, 1e-6) << n << " joints";
  for (int limited : r->rate_limited) EXPECT_EQ(limited, 0);
  for (int saturated : r->events.torque_saturations) EXPECT_EQ(saturated, 0);
  for (double tau : r->tau) ASSERT_TRUE(std::isfinite(tau));
}

INSTANTIATE_TEST_SUITE_P(Joints, Scale, ::testing::Values(16, 32, 64));

}  // namespace
}  // namespace jb
