// libFuzzer target for the robot importers: arbitrary bytes as a URDF and as a DH table. What
// parses is then validated and run through the whole-chain algorithms at a few states. It must
// never crash, hang or leak; bad input is an Error value. Run: scripts/fuzz.sh robot [seconds].
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "jointblocks/robot/algorithms.hpp"
#include "jointblocks/robot/dh_table.hpp"
#include "jointblocks/robot/urdf_import.hpp"

namespace {

void exercise(const jb::Chain& chain) {
  if (!jb::validate_chain(chain, "fuzz")) return;
  const int n = chain.size();
  std::vector<double> q(static_cast<std::size_t>(n)), qd(q.size()), qdd(q.size()), tau(q.size());
  for (int i = 0; i < n; ++i) {
    q[static_cast<std::size_t>(i)] = 0.3 * (i + 1);
    qd[static_cast<std::size_t>(i)] = -0.2 * i;
    qdd[static_cast<std::size_t>(i)] = 0.5;
  }
  (void)jb::forward_kinematics(chain, q);
  jb::inverse_dynamics(chain, q, qd, qdd, jb::Vec3(0, 0, -9.81), tau);
  jb::DpWorkspace ws;
  jb::Twist xdot;
  xdot << 0.1, 0.0, -0.1, 0.0, 0.2, 0.0;
  std::vector<double> qdot(q.size());
  jb::dp_solve(chain, q, xdot, {20, {0.1, 0.05}, jb::IterationMode::Folded}, qdot, ws);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (auto urdf = jb::parse_urdf_chain(text, "fuzz.urdf", {})) exercise(*urdf);
  if (auto dh = jb::parse_dh_table(text, "fuzz.csv")) exercise(*dh);
  return 0;
}
