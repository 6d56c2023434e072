#include "jointblocks/blocks/simulated_arm.hpp"

#include <cmath>
#include <limits>

namespace jb::blocks {

Result<std::shared_ptr<SimulatedArm>> SimulatedArm::create(const Chain& chain,
                                                           std::span<const double> q0,
                                                           const BulletArmOptions& options,
                                                           std::span<const double> qd0) {
  auto arm = BulletArm::create(chain, options);
  if (!arm) return arm.error();
  auto s = std::shared_ptr<SimulatedArm>(new SimulatedArm());
  s->chain_ = chain;
  s->arm_ = std::move(arm).value();
  s->n_ = chain.size();
  const auto n = static_cast<std::size_t>(s->n_);
  if (!q0.empty() && q0.size() != n) {
    return Error{"the initial configuration has " + std::to_string(q0.size()) +
                 " values for a robot of " + std::to_string(n) + " joints"};
  }
  if (!qd0.empty() && qd0.size() != n) {
    return Error{"the initial rates have " + std::to_string(qd0.size()) +
                 " values for a robot of " + std::to_string(n) + " joints"};
  }
  s->q_.assign(n, 0.0);
  s->qd_.assign(n, 0.0);
  s->tau_.assign(n, 0.0);
  s->applied_.assign(n, 0.0);
  s->has_tau_.assign(n, 0);
  for (std::size_t i = 0; i < q0.size(); ++i) s->q_[i] = q0[i];
  for (std::size_t i = 0; i < qd0.size(); ++i) s->qd_[i] = qd0[i];
  s->arm_->set_state(s->q_, s->qd_);
  s->arm_->get_state(s->q_, s->qd_);
  s->events_.resize(s->n_);
  return s;
}

void SimulatedArm::read(int joint, std::uint64_t, double& q, double& qd) const {
  const auto i = static_cast<std::size_t>(joint);
  if (joint == fault_joint_ && steps_ >= fault_from_ && steps_ < fault_from_ + fault_count_) {
    q = std::numeric_limits<double>::quiet_NaN();
    qd = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  q = q_[i];
  qd = qd_[i];
}

void SimulatedArm::write(int joint, std::uint64_t, double tau) {
  const auto i = static_cast<std::size_t>(joint);
  tau_[i] = tau;
  if (!has_tau_[i]) {
    has_tau_[i] = 1;
    written_.fetch_add(1, std::memory_order_release);
  }
}

void SimulatedArm::step() {
  applied_ = tau_;
  if (observer_) observer_(*this);
  arm_->set_torques(tau_);
  arm_->step();
  ++steps_;
  arm_->get_state(q_, qd_);
  for (auto& h : has_tau_) h = 0;
  written_.store(0, std::memory_order_relaxed);
}

void SimulatedArm::inject_reading_fault(int joint, long from, long count) {
  fault_joint_ = joint;
  fault_from_ = from;
  fault_count_ = count;
}

}  // namespace jb::blocks
