// The FOLDED cycle's message pattern (docs/performance.md, "Messages per FOLDED cycle"), with no
// computation: who sends what to whom, in which causal order, and how big it is. A process reacts
// to the messages of the cycle it is in; a message of a later cycle starts that cycle (a cycle
// lost to a dropped datagram is abandoned, not waited for).
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <span>
#include <utility>
#include <vector>

namespace jb::bench {

constexpr int kSim = 0, kJ1 = 1, kJ4 = 4, kPlanner = 5, kProcesses = 6;

enum class Kind : std::uint8_t {
  State,     ///< the simulator's q and rates, one sample read by the four joints
  Cycle,     ///< CYCLE to the last joint: the backward pass starts there
  KinBack,   ///< the kinematic backward message, joint j to j-1
  PoseReq,   ///< joint 1 to the planner
  Err,       ///< the planner's error back to joint 1
  Forward,   ///< joint j to j+1, the dynamics' forward step riding on it
  Residual,  ///< LAST_LINK's residual to FIRST_LINK
  DynBack,   ///< the dynamics' backward message, joint j to j-1
  Torque,    ///< a joint's torque (with its rate, damping, limit flag) to the simulator
};

struct Message {
  Kind kind;
  int from, to;
  std::uint64_t cycle;
};

using OnMessage = std::function<void(Message)>;

/// The real messages' wire sizes (payload behind the header): the state 4 x (q, qd) + time, a
/// link message a pose and a twist, a torque message 29 bytes.
inline std::size_t payload(Kind k) {
  switch (k) {
    case Kind::State:
      return 72;
    case Kind::Cycle:
      return 8;
    case Kind::KinBack:
    case Kind::Forward:
      return 108;
    case Kind::PoseReq:
      return 60;
    case Kind::Err:
      return 52;
    case Kind::Residual:
    case Kind::DynBack:
      return 56;
    case Kind::Torque:
      return 29;
  }
  return 0;
}

constexpr std::size_t kHeader = 11;  // kind, from, to, cycle

inline std::span<const std::byte> encode(const Message& m, std::span<std::byte> buf) {
  buf[0] = static_cast<std::byte>(m.kind);
  buf[1] = static_cast<std::byte>(m.from);
  buf[2] = static_cast<std::byte>(m.to);
  std::memcpy(buf.data() + 3, &m.cycle, 8);
  return buf.first(kHeader + payload(m.kind));
}

inline Message decode(std::span<const std::byte> b) {
  Message m{static_cast<Kind>(b[0]), static_cast<int>(b[1]), static_cast<int>(b[2]), 0};
  std::memcpy(&m.cycle, b.data() + 3, 8);
  return m;
}

/// Who receives a message (the state: all four joints). No allocation: the floor it measures
/// must cost what a datagram costs, nothing of the benchmark's own.
inline std::span<const int> receivers(const Message& m) {
  static constexpr int kJoints[] = {1, 2, 3, 4};
  if (m.kind == Kind::State) return kJoints;
  return {&m.to, 1};
}

/// Every (from, to) pair with a channel of its own (the state has a topic instead).
inline std::vector<std::pair<int, int>> channels() {
  std::vector<std::pair<int, int>> c = {{kSim, kJ4}, {1, kPlanner}, {kPlanner, 1}, {kJ4, 1}};
  for (int j = 1; j < kJ4; ++j) {
    c.push_back({j + 1, j});  // backward, dynamics backward
    c.push_back({j, j + 1});  // forward
  }
  for (int j = kJ1; j <= kJ4; ++j) c.push_back({j, kSim});  // torques
  return c;
}

/// A joint's or the planner's part of one cycle.
class Reactor {
 public:
  using Send = std::function<void(Message)>;
  explicit Reactor(int self) : self_(self) {}

  void receive(const Message& in, const Send& send) {
    if (in.cycle < cycle_) return;
    if (in.cycle > cycle_) {
      cycle_ = in.cycle;
      got_ = {};
      sent_back_ = sent_forward_ = sent_dyn_ = false;
    }
    if (self_ == kPlanner) {
      if (in.kind == Kind::PoseReq) send({Kind::Err, kPlanner, kJ1, cycle_});
      return;
    }
    got_.state |= in.kind == Kind::State;
    got_.back |= in.kind == Kind::KinBack || in.kind == Kind::Cycle;
    got_.forward |= in.kind == Kind::Forward || in.kind == Kind::Err;
    got_.dyn |= in.kind == Kind::DynBack;
    got_.residual |= in.kind == Kind::Residual;
    step(send);
  }

 private:
  void step(const Send& send) {
    const std::uint64_t k = cycle_;
    if (!sent_back_ && got_.state && got_.back) {
      sent_back_ = true;
      if (self_ > kJ1)
        send({Kind::KinBack, self_, self_ - 1, k});
      else
        send({Kind::PoseReq, kJ1, kPlanner, k});
    }
    if (!sent_forward_ && sent_back_ && got_.forward) {
      sent_forward_ = true;
      if (self_ < kJ4) {
        send({Kind::Forward, self_, self_ + 1, k});
      } else {  // the tool end: the residual, then the dynamics' backward pass begins
        send({Kind::Residual, kJ4, kJ1, k});
        send({Kind::DynBack, kJ4, kJ4 - 1, k});
        send({Kind::Torque, kJ4, kSim, k});
        sent_dyn_ = true;
      }
    }
    if (!sent_dyn_ && sent_forward_ && got_.dyn && (self_ != kJ1 || got_.residual)) {
      sent_dyn_ = true;
      if (self_ > kJ1) send({Kind::DynBack, self_, self_ - 1, k});
      send({Kind::Torque, self_, kSim, k});
    }
  }

  int self_;
  std::uint64_t cycle_ = 0;
  struct {
    bool state = false, back = false, forward = false, dyn = false, residual = false;
  } got_;
  bool sent_back_ = false, sent_forward_ = false, sent_dyn_ = false;
};

/// The simulator's part: a cycle is done when the four torques of it are in.
class SimReactor {
 public:
  void begin(std::uint64_t k) {
    cycle_ = k;
    torques_ = 0;
  }
  /// True when `in` completes the cycle.
  bool receive(const Message& in) {
    if (in.kind != Kind::Torque || in.cycle != cycle_) return false;
    return ++torques_ == 4;
  }

 private:
  std::uint64_t cycle_ = 0;
  int torques_ = 0;
};

}  // namespace jb::bench
