#include "jointblocks/blocks/remote_drive.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <set>
#include <thread>

namespace jb::blocks {

namespace {
std::string state_topic(const std::string& name) {
  return "drive/" + name + "/state";
}
std::string torque_topic(const std::string& name) {
  return "drive/" + name + "/torque";
}
// joint (u32), torque, the joint's desired rate and damping (f64), its rate law's flag (u8)
constexpr std::size_t kTorqueBytes = 4 + 8 + 8 + 8 + 1;
}  // namespace

// ---- the simulator's side -------------------------------------------------------------------

Result<std::unique_ptr<DriveServer>> DriveServer::create(rt::Transport& transport,
                                                         const std::string& name, int dof,
                                                         int devices) {
  if (dof < 1) return Error{"drive '" + name + "' has no joints"};
  auto s = std::unique_ptr<DriveServer>(new DriveServer());
  s->name_ = name;
  s->dof_ = dof;
  s->devices_ = std::max(devices, 1);
  s->buffer_.resize(16 * static_cast<std::size_t>(dof));
  s->run_inline_ = transport.receives_on_own_thread();
  s->pending_ = std::make_unique<Pending[]>(static_cast<std::size_t>(dof));
  const auto n = static_cast<std::size_t>(dof);
  s->reported_rate_.assign(n, std::numeric_limits<double>::quiet_NaN());
  s->reported_damping_.assign(n, std::numeric_limits<double>::quiet_NaN());
  s->reported_limited_.assign(n, 0);
  auto w = transport.topic_writer(state_topic(name), s->buffer_.size());
  if (!w) return w.error();
  s->state_ = *w;
  DriveServer* self = s.get();
  auto r = transport.topic_reader(
      torque_topic(name), kTorqueBytes,
      [self](std::uint64_t, std::uint64_t cycle, std::span<const std::byte> bytes) {
        self->receive(cycle, bytes);
      });
  if (!r) return r.error();
  s->torque_ = *r;
  return s;
}

DriveServer::~DriveServer() {
  stop_watch();
}

namespace {
std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
}  // namespace

void DriveServer::watch(std::chrono::microseconds limit, std::chrono::microseconds period,
                        std::function<std::string()> who) {
  watchdog_ = std::thread([this, limit, period, who = std::move(who)] {
    const std::int64_t limit_ns = limit.count() * 1000;
    const std::int64_t stuck_ns =
        std::max(limit_ns, static_cast<std::int64_t>(kStuckAfter.count()) * 1'000'000);
    const std::int64_t period_ns = period.count() * 1000;
    std::int64_t next_hold = 0;
    // A twentieth of the limit (at most 1 ms): the detection comes at most this much after it,
    // and the simulator's process is not woken thousands of times a second for nothing.
    const auto tick =
        std::clamp(limit / 20, std::chrono::microseconds(100), std::chrono::microseconds(1000));
    const std::int64_t tick_ns = static_cast<std::int64_t>(tick.count()) * 1000;
    while (!stop_.load()) {
      // While cycles complete, the next look is when the cycle in progress would be late (a
      // third of the limit after it began): one wake-up per third of the limit, not one per
      // tick. Past that point (a late cycle, a fault, the start), every tick.
      std::int64_t wake_at = monotonic_ns() + tick_ns;
      if (!faulted()) {
        const std::uint64_t k = cycle_.load(std::memory_order_acquire);
        const std::int64_t began = cycle_began_.load(std::memory_order_acquire);
        if (k > 1 && began > 0) wake_at = std::max(wake_at, began + limit_ns / 3);
      }
      {
        std::unique_lock lock(wake_mutex_);
        wake_.wait_for(lock, std::chrono::nanoseconds(wake_at - monotonic_ns()),
                       [this] { return stop_.load() || (hold_requested_.load() && !faulted()); });
      }
      if (stop_.load()) break;
      const std::int64_t now = monotonic_ns();
      if (!faulted()) {
        const std::uint64_t k = cycle_.load(std::memory_order_acquire);
        const std::int64_t began = cycle_began_.load(std::memory_order_acquire);
        const bool requested = hold_requested_.load(std::memory_order_acquire);
        std::string silent;
        if (!requested) {
          // The first cycle waits for every device's first events (the devices leave their start
          // barriers at different moments): the start, not a fault, unless a device that was there
          // stopped beating (a joint killed before the first step is seen as fast as mid-run).
          const std::int64_t allowed =
              k == 1 ? std::max<std::int64_t>(stuck_ns, 1'000'000'000) : stuck_ns;
          if (k == 0 || began == 0) {
            // No cycle in progress: SIM_CONTROL has not begun stepping (the start), or is done. A
            // device that fails before the first step is a fault all the same.
            if (!who || all_run_.load(std::memory_order_acquire)) continue;
            silent = who();
            if (silent.empty()) continue;
          } else {
            if (torques_in_.load() >= dof_) continue;  // stepping
            // Every torque of the cycle has arrived: the joints did their part; this process is
            // behind (its own thread not scheduled), which is no joint's failure.
            bool all_received = true;
            for (int j = 0; j < dof_ && all_received; ++j)
              all_received = pending_[static_cast<std::size_t>(j)].cycle.load() == k;
            if (all_received) continue;
            // Late past a third of the limit with a device that stopped beating (the heartbeat
            // confirms it: a dead process is seen as soon as it is silent, however far the cycle
            // it died in had got); or late past the stuck limit with every device beating.
            if (now - began < allowed) {
              if ((k != 1 && now - began < limit_ns / 3) || !who) continue;
              silent = who();
              if (silent.empty()) continue;
            }
          }
        }
        DriveFault f;
        f.who = silent;
        f.cycle = k;
        for (int j = 0; j < dof_; ++j)
          if (k == 0 || pending_[static_cast<std::size_t>(j)].cycle.load() != k)
            f.missing_joints.push_back(j);
        f.detected_ns = now;
        f.cycle_began_ns = k == 0 ? now : began;
        f.last_torque_ns = last_torque_.load();
        f.stuck = silent.empty();
        f.watchdog_late_ns = std::max<std::int64_t>(0, now - wake_at);
        {
          std::lock_guard lock(fault_mutex_);
          if (requested) f.requested = hold_reason_;
          fault_ = std::move(f);
        }
        faulted_.store(true, std::memory_order_release);
        next_hold = now;
      }
      if (now < next_hold) continue;
      next_hold = now + period_ns;
      // The safe hold, on SIM_CONTROL's thread (its only writer of the arm).
      if (resource_ && hold_) resource_->post([this] { hold_(); });
      std::lock_guard lock(fault_mutex_);
      if (fault_->who.empty() && who) fault_->who = who();
    }
  });
}

void DriveServer::hold_now(const std::string& why) {
  {
    std::lock_guard lock(fault_mutex_);
    if (hold_reason_.empty()) hold_reason_ = why.empty() ? "a hold asked for" : why;
  }
  {
    std::lock_guard lock(wake_mutex_);
    hold_requested_.store(true, std::memory_order_release);
  }
  wake_.notify_all();
}

std::optional<DriveFault> DriveServer::fault() const {
  std::lock_guard lock(fault_mutex_);
  return fault_;
}

bool DriveServer::connected() const {
  // Every joint device on both topics: a DDS writer that has matched some readers sends to those
  // only, and a joint device whose first state is lost would wait for it (its read times out).
  return state_->matched() >= devices_ && torque_->matched() >= devices_;
}

std::string DriveServer::attach(std::shared_ptr<SimulatedArm> arm, rt::Resource& resource,
                                std::function<void()> torque_written) {
  if (arm->dof() != dof_)
    return "drive '" + name_ + "' has " + std::to_string(arm->dof()) +
           " joints; the joint modules of the other devices drive " + std::to_string(dof_);
  all_run_.store(false, std::memory_order_release);  // an INIT starts the cycles again
  arm_ = std::move(arm);
  resource_ = &resource;
  torque_written_ = std::move(torque_written);
  cycle_.store(0);
  if (on_attach_) on_attach_(*arm_);
  return {};
}

void DriveServer::stop_watch() {
  {
    std::lock_guard lock(wake_mutex_);
    stop_.store(true);
  }
  wake_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
}

void DriveServer::detach() {
  stop_watch();  // the watchdog posts to the resource: it ends before the resource can
  cycle_.store(0);
  arm_.reset();
  resource_ = nullptr;
}

void DriveServer::end_cycles(bool all_run) {
  cycle_.store(0, std::memory_order_release);
  if (all_run) all_run_.store(true, std::memory_order_release);
  if (state_observer_ && arm_) state_observer_(arm_->q(), arm_->qd(), arm_->applied_torques());
}

void DriveServer::begin_cycle(std::uint64_t k) {
  const auto n = static_cast<std::size_t>(dof_);
  const auto q = arm_->q();
  const auto qd = arm_->qd();
  std::memcpy(buffer_.data(), q.data(), 8 * n);
  std::memcpy(buffer_.data() + 8 * n, qd.data(), 8 * n);
  torques_in_.store(0);
  const std::int64_t now = monotonic_ns();
  cycle_began_.store(now, std::memory_order_release);
  if (k == 1) first_cycle_ns_.store(now, std::memory_order_release);
  cycle_.store(k, std::memory_order_release);
  if (state_->send(buffer_, k)) counters_.states.fetch_add(1, std::memory_order_relaxed);
  // After the joints have theirs: what else watches does not delay the cycle.
  if (state_observer_ && (k - 1) % observe_every_ == 0)
    state_observer_(q, qd, arm_->applied_torques());
}

void DriveServer::receive(std::uint64_t cycle, std::span<const std::byte> bytes) {
  std::uint32_t joint = 0;
  double tau = 0.0, rate = 0.0, damping = 0.0;
  if (bytes.size() == kTorqueBytes) {
    std::memcpy(&joint, bytes.data(), 4);
    std::memcpy(&tau, bytes.data() + 4, 8);
    std::memcpy(&rate, bytes.data() + 12, 8);
    std::memcpy(&damping, bytes.data() + 20, 8);
  }
  const std::uint64_t now = cycle_.load(std::memory_order_acquire);
  if (bytes.size() != kTorqueBytes || joint >= static_cast<std::uint32_t>(dof_) ||
      !std::isfinite(tau) || now == 0 || cycle != now) {
    counters_.refused.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  Pending& p = pending_[joint];
  p.tau.store(tau, std::memory_order_relaxed);
  p.rate.store(rate, std::memory_order_relaxed);
  p.damping.store(damping, std::memory_order_relaxed);
  p.limited.store(bytes[28] != std::byte{0}, std::memory_order_relaxed);
  p.cycle.store(cycle, std::memory_order_release);
  // Two words: the closure fits std::function's own storage (no allocation).
  if (run_inline_)
    resource_->run_or_post([this, j = static_cast<std::size_t>(joint)] { apply(j); });
  else
    resource_->post([this, j = static_cast<std::size_t>(joint)] { apply(j); });
}

void DriveServer::apply(std::size_t joint) {
  if (!arm_) return;
  const Pending& p = pending_[joint];
  if (p.cycle.load(std::memory_order_acquire) != cycle_.load(std::memory_order_acquire)) {
    counters_.refused.fetch_add(1, std::memory_order_relaxed);  // overtaken by the next cycle
    return;
  }
  reported_rate_[joint] = p.rate.load(std::memory_order_relaxed);
  reported_damping_[joint] = p.damping.load(std::memory_order_relaxed);
  reported_limited_[joint] = p.limited.load(std::memory_order_relaxed) ? 1 : 0;
  arm_->write(static_cast<int>(joint), p.tau.load(std::memory_order_relaxed));
  counters_.torques.fetch_add(1, std::memory_order_relaxed);
  const std::int64_t now = monotonic_ns();
  // The cycle's time, states out to its last torque in: what the live view's histogram shows.
  if (torques_in_.fetch_add(1) + 1 == dof_)
    cycle_times_.record(now - cycle_began_.load(std::memory_order_acquire));
  last_torque_.store(now);
  torque_written_();
}

// ---- a joint's side ---------------------------------------------------------------------------

Result<std::shared_ptr<RemoteDrive>> RemoteDrive::create(rt::Transport& transport,
                                                         const std::string& name, int dof,
                                                         std::chrono::microseconds read_timeout) {
  if (dof < 1) return Error{"drive '" + name + "' has no joints"};
  auto d = std::shared_ptr<RemoteDrive>(new RemoteDrive());
  d->name_ = name;
  d->dof_ = dof;
  d->timeout_ = read_timeout;
  d->events_.resize(dof);
  d->reports_.resize(static_cast<std::size_t>(dof));
  d->unnumbered_.resize(static_cast<std::size_t>(dof));
  d->state_ = std::make_unique<State>();
  d->state_->q = std::vector<std::atomic<double>>(static_cast<std::size_t>(dof));
  d->state_->qd = std::vector<std::atomic<double>>(static_cast<std::size_t>(dof));
  auto w = transport.topic_writer(torque_topic(name), kTorqueBytes);
  if (!w) return w.error();
  d->torque_out_ = *w;
  RemoteDrive* self = d.get();
  auto r = transport.topic_reader(
      state_topic(name), 16 * static_cast<std::size_t>(dof),
      [self](std::uint64_t, std::uint64_t cycle, std::span<const std::byte> bytes) {
        self->receive(cycle, bytes);
      });
  if (!r) return r.error();
  d->state_in_ = *r;
  return d;
}

bool RemoteDrive::connected() const {
  return state_in_->connected() && torque_out_->connected();
}

void RemoteDrive::receive(std::uint64_t cycle, std::span<const std::byte> bytes) {
  const auto n = static_cast<std::size_t>(dof_);
  State& s = *state_;
  if (bytes.size() != 16 * n || cycle <= s.cycle.load(std::memory_order_relaxed)) {
    counters_.refused.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  // A reader that sees an odd version, or a version that changed, reads again.
  s.version.fetch_add(1, std::memory_order_acq_rel);
  for (std::size_t i = 0; i < n; ++i) {
    double q = 0.0, qd = 0.0;
    std::memcpy(&q, bytes.data() + 8 * i, 8);
    std::memcpy(&qd, bytes.data() + 8 * (n + i), 8);
    s.q[i].store(q, std::memory_order_relaxed);
    s.qd[i].store(qd, std::memory_order_relaxed);
  }
  s.cycle.store(cycle, std::memory_order_relaxed);
  s.version.fetch_add(1, std::memory_order_acq_rel);
  counters_.states.fetch_add(1, std::memory_order_relaxed);
}

void RemoteDrive::read(int joint, std::uint64_t cycle, double& q, double& qd) const {
  const State& s = *state_;
  const auto i = static_cast<std::size_t>(joint);
  const bool unnumbered = cycle == kUnnumberedCycle;
  if (unnumbered) cycle = unnumbered_[i].written + 1;  // the state after its last torque's
  const auto deadline = std::chrono::steady_clock::now() + timeout_;
  for (int spins = 0;; ++spins) {
    const std::uint64_t v0 = s.version.load(std::memory_order_acquire);
    const std::uint64_t c = s.cycle.load(std::memory_order_relaxed);
    const double rq = s.q[i].load(std::memory_order_relaxed);
    const double rqd = s.qd[i].load(std::memory_order_relaxed);
    const std::uint64_t v1 = s.version.load(std::memory_order_acquire);
    if (v0 == v1 && (v0 & 1) == 0 && c >= cycle) {
      q = rq;
      qd = rqd;
      if (unnumbered) unnumbered_[i].read = c;
      return;
    }
    // Not there yet: a short spin, then sleep in small steps until the deadline.
    if (spins > 200) {
      if (std::chrono::steady_clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::microseconds(20));
    }
  }
  counters_.late.fetch_add(1, std::memory_order_relaxed);
  q = qd = std::numeric_limits<double>::quiet_NaN();
}

void RemoteDrive::report(int joint, Report r) {
  if (joint >= 0 && joint < dof_) reports_[static_cast<std::size_t>(joint)] = r;
}

void RemoteDrive::write(int joint, std::uint64_t cycle, double tau) {
  if (cycle == kUnnumberedCycle) {
    // The cycle of the state it read (the simulator checks it). A read that came too late
    // (NaN, held) read nothing new: the cycle is still the one after its last torque.
    Unnumbered& u = unnumbered_[static_cast<std::size_t>(joint)];
    cycle = u.written = std::max(u.read, u.written + 1);
  }
  std::byte m[kTorqueBytes];
  const auto j = static_cast<std::uint32_t>(joint);
  std::memcpy(m, &j, 4);
  std::memcpy(m + 4, &tau, 8);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Report& r = reports_[static_cast<std::size_t>(joint)];
  const double rate = r.rate ? *r.rate : nan, damping = r.damping ? *r.damping : nan;
  std::memcpy(m + 12, &rate, 8);
  std::memcpy(m + 20, &damping, 8);
  m[28] = std::byte{static_cast<unsigned char>(r.limited && *r.limited ? 1 : 0)};
  if (torque_out_->send(m, cycle)) counters_.torques.fetch_add(1, std::memory_order_relaxed);
}

// ---- what a process needs -----------------------------------------------------------------

namespace {

std::string string_input(const rt::Block& b, const char* port) {
  const int i = b.interface().find_data_input(port);
  return i < 0 ? std::string() : *static_cast<const std::string*>(b.data_input_storage(i));
}

int joint_input(const rt::Block& b) {
  const int i = b.interface().find_data_input("JOINT");
  return i < 0 ? 0 : *static_cast<const std::uint16_t*>(b.data_input_storage(i));
}

struct DriveUse {
  bool sim_here = false, sim_elsewhere = false, joints_here = false, joints_elsewhere = false;
  int dof = 0;
  std::set<const rt::Device*> joint_devices;              ///< elsewhere
  std::string sim_device;                                 ///< elsewhere
  std::vector<std::pair<std::string, int>> setters_here;  ///< SET_TORQUE paths, 0-based joints
};

/// Where a SET_TORQUE of a JOINT_MODULE (path "<module>.SET") finds what its joint reports with
/// the torque: the module's desired rate and rate-limit flag (DYN.RL) and its damping (KIN.BW).
/// Outside a JOINT_MODULE: nothing (not recorded).
RemoteDrive::Report module_report(const rt::System& system, const std::string& setter) {
  RemoteDrive::Report r;
  const std::string suffix = ".SET";
  if (setter.size() <= suffix.size() || setter.compare(setter.size() - 4, 4, suffix) != 0) return r;
  const std::string module = setter.substr(0, setter.size() - suffix.size());
  auto output = [&](const std::string& block, const char* port) -> const void* {
    const rt::Block* b = system.find(module + block);
    if (!b) return nullptr;
    const int i = b->interface().find_data_output(port);
    return i < 0 ? nullptr : b->data_output_storage(i);
  };
  r.rate = static_cast<const double*>(output(".DYN.RL", "QD_CMD"));
  r.limited = static_cast<const bool*>(output(".DYN.RL", "LIMITED"));
  r.damping = static_cast<const double*>(output(".KIN.BW", "P"));
  return r;
}

}  // namespace

Result<std::unique_ptr<DriveLinks>> DriveLinks::open(const rt::System& system,
                                                     rt::Transport& transport,
                                                     std::chrono::microseconds read_timeout) {
  std::map<std::string, DriveUse> uses;
  for (const auto& [path, b] : system.blocks()) {
    const std::string& type = b->type_name();
    const bool here = system.runs_here(b);
    if (type == "SIM_CONTROL") {
      DriveUse& u = uses[string_input(*b, "DRIVE")];
      (here ? u.sim_here : u.sim_elsewhere) = true;
      if (!here && b->resource() && b->resource()->device())
        u.sim_device = b->resource()->device()->name();
    } else if (type == "GET_ANGLE" || type == "SET_TORQUE") {
      DriveUse& u = uses[string_input(*b, "DRIVE")];
      (here ? u.joints_here : u.joints_elsewhere) = true;
      u.dof = std::max(u.dof, joint_input(*b));
      if (!here && b->resource()) u.joint_devices.insert(b->resource()->device());
      if (here && type == "SET_TORQUE") u.setters_here.emplace_back(path, joint_input(*b) - 1);
    }
  }
  auto links = std::unique_ptr<DriveLinks>(new DriveLinks());
  links->services_ = system.shared_services();
  DriveRegistry& registry = drive_registry(*links->services_);
  for (const auto& [name, u] : uses) {
    if (u.sim_here && u.joints_elsewhere) {
      auto s =
          DriveServer::create(transport, name, u.dof, static_cast<int>(u.joint_devices.size()));
      if (!s) return s.error();
      registry.add_server(name, s->get());
      links->servers_.push_back(std::move(*s));
      links->server_names_.push_back(name);
      links->descriptions_.push_back("serves drive '" + name + "' (" + std::to_string(u.dof) +
                                     " joints) to the joint modules of other devices");
    } else if (u.joints_here && u.sim_elsewhere && !u.sim_here) {
      auto d = RemoteDrive::create(transport, name, u.dof, read_timeout);
      if (!d) return d.error();
      for (const auto& [setter, joint] : u.setters_here)
        (*d)->report(joint, module_report(system, setter));
      registry.add(name, *d);
      links->remotes_.push_back(*d);
      links->names_.push_back(name);
      if (!u.sim_device.empty()) links->server_devices_.push_back(u.sim_device);
      links->descriptions_.push_back("drives '" + name + "' of another device (" +
                                     std::to_string(u.dof) + " joints)");
    }
  }
  return links;
}

DriveLinks::~DriveLinks() {
  DriveRegistry& registry = drive_registry(*services_);
  for (const std::string& n : server_names_) registry.remove_server(n);
  for (const std::string& n : names_) registry.remove(n);
}

bool DriveLinks::connected() const {
  for (const auto& s : servers_)
    if (!s->connected()) return false;
  for (const auto& r : remotes_)
    if (!r->connected()) return false;
  return true;
}

std::vector<std::string> DriveLinks::describe() const {
  return descriptions_;
}

}  // namespace jb::blocks
