// The drive a block under `jb test` binds to. While the sequences run it is registered as
// 'test_drive', so a service block (GET_ANGLE, SET_TORQUE) can be tested with no arm. Its joints
// rest, joint k (1-based) at k/8 rad, so a reading shows which joint was bound; it keeps the
// torques written, as a fieldbus node would.
#pragma once

#include <array>
#include <cstddef>

#include "jointblocks/blocks/drive.hpp"

namespace jb::cli {

class RestingTestDrive final : public jb::blocks::JointDrive {
 public:
  static constexpr int kJoints = 16;
  static constexpr const char* kName = "test_drive";

  RestingTestDrive() { events_.resize(kJoints); }
  int dof() const override { return kJoints; }
  void read(int joint, std::uint64_t, double& q, double& qd) const override {
    q = 0.125 * (joint + 1);
    qd = 0.0;
  }
  void write(int joint, std::uint64_t, double tau) override {
    torques_[static_cast<std::size_t>(joint)] = tau;
  }
  double torque(int joint) const { return torques_[static_cast<std::size_t>(joint)]; }

 private:
  std::array<double, kJoints> torques_{};
};

}  // namespace jb::cli
