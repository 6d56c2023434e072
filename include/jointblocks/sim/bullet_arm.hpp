// A serial chain simulated by Bullet's Featherstone btMultiBody, in pure torque mode: fixed base,
// gravity, no motors, no damping, a fixed time step. Built from the same Chain the controller
// uses, so the simulator and the controller share one model and nothing else.
#pragma once

#include <memory>
#include <span>

#include "jointblocks/robot/chain.hpp"

namespace jb {

/// What the simulated body gets where the model has less (a massless link, a point mass):
/// Bullet's articulated-body inertia must be invertible.
inline constexpr double kMinSimulatedMass = 1e-3;    ///< kg
inline constexpr double kMinSimulatedMoment = 1e-6;  ///< kg m², each principal moment

struct BulletArmOptions {
  Vec3 gravity = Vec3(0.0, 0.0, -9.81);
  double time_step = 1e-3;  ///< one stepSimulation(dt, 0): exactly one substep of dt
};

class BulletArm {
 public:
  /// Fails (with the link named) for a link whose mass or inertia is not finite; a massless link
  /// or a zero principal moment is simulated with the floors above.
  static Result<std::unique_ptr<BulletArm>> create(const Chain& chain,
                                                   const BulletArmOptions& options = {});
  ~BulletArm();
  BulletArm(const BulletArm&) = delete;
  BulletArm& operator=(const BulletArm&) = delete;

  int dof() const;
  double time_step() const;
  void set_state(std::span<const double> q, std::span<const double> qd);
  void get_state(std::span<double> q, std::span<double> qd) const;
  /// Joint torques (forces for prismatic joints) for the next step only.
  void set_torques(std::span<const double> tau);
  /// Advances by one time step (semi-implicit Euler: qd += dt qdd(q, qd, tau); q += dt qd).
  void step();
  /// Pose of the flange frame F_n in the base frame F_0, from Bullet's own state.
  Pose flange_pose() const;

 private:
  struct Impl;
  explicit BulletArm(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace jb
