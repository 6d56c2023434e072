#include "jointblocks/dds/presence.hpp"

#include <algorithm>
#include <cstring>

namespace jb::dds {

Result<std::unique_ptr<Presence>> Presence::create(Participant& participant,
                                                   const std::string& system,
                                                   const std::string& device) {
  auto p = std::unique_ptr<Presence>(new Presence());
  p->device_ = device;
  // The state, the identity, the device's name and the name of a failed device it stops for.
  constexpr std::size_t kCapacity = 2 * 256 + 2 + ProcessIdentity::kBytes;
  if (device.size() > 256) return Error{"device name too long: " + device};
  // The one leased topic (participant.hpp): DDS liveliness is the second line behind the beats.
  auto w = participant.writer(topic_name(system, "presence"), kCapacity, Liveliness::Leased);
  if (!w) return w.error();
  p->writer_ = *w;
  Presence* self = p.get();
  // The reader belongs to the participant and may still call after this Presence has gone:
  // it shares only what it writes.
  auto r = participant.reader(
      topic_name(system, "presence"), kCapacity,
      [seen = p->seen_](const MessageView& m) {
        // State, the process's identity, the device's name.
        constexpr std::size_t kHead = 1 + ProcessIdentity::kBytes;
        if (m.bytes.size() < kHead + 1) return;
        const auto state = static_cast<State>(m.bytes[0]);
        const auto who = ProcessIdentity::read(m.bytes.subspan<1, ProcessIdentity::kBytes>());
        const std::string text(reinterpret_cast<const char*>(m.bytes.data() + kHead),
                               m.bytes.size() - kHead);
        const std::size_t nul = text.find('\0');
        const std::string name = text.substr(0, nul);
        std::lock_guard lock(seen->mutex);
        seen->devices[name] = {state, std::chrono::steady_clock::now()};
        // What a device last said it stopped for (a restarted one says nothing of the old).
        if (nul != std::string::npos && state == State::Stopping)
          seen->stopped_for[name] = text.substr(nul + 1);
        else
          seen->stopped_for.erase(name);
        seen->processes[name] = who;
        if (auto [it, added] = seen->writers.try_emplace(m.writer, name); added) {
          // A device that comes back (a restarted process) has a new writer: alive again.
          seen->lost.erase(name);
        }
      },
      Liveliness::Leased,
      [seen = p->seen_](std::uint64_t writer) {
        std::lock_guard lock(seen->mutex);
        if (auto it = seen->writers.find(writer); it != seen->writers.end())
          seen->lost.insert(it->second);
      });
  if (!r) return r.error();
  p->thread_ = std::thread([self] { self->beat(); });
  return p;
}

void Presence::wake() {
  {
    std::lock_guard lock(wake_mutex_);
    changed_ = true;
  }
  wake_.notify_one();
}

void Presence::set_state(State s) {
  if (state_.exchange(s) != s) wake();
}

Presence::~Presence() {
  // Leaving on purpose: said a few times (best-effort), so that no peer takes it for a failure.
  state_.store(State::Stopping);
  stop_.store(true);
  wake();
  if (thread_.joinable()) thread_.join();
  std::vector<std::byte> m = message();
  m[0] = static_cast<std::byte>(State::Stopping);
  for (int i = 0; i < 3; ++i) {
    writer_->write(m, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::vector<std::byte> Presence::message() const {
  const bool failed = failed_.load();
  const std::size_t tail = failed ? 1 + std::min<std::size_t>(failure_.size(), 256) : 0;
  std::vector<std::byte> m(1 + ProcessIdentity::kBytes + device_.size() + tail);
  ProcessIdentity::self().write(
      std::span<std::byte, ProcessIdentity::kBytes>(m.data() + 1, ProcessIdentity::kBytes));
  std::byte* at = m.data() + 1 + ProcessIdentity::kBytes;
  std::memcpy(at, device_.data(), device_.size());
  if (failed) {
    at[device_.size()] = std::byte{0};
    std::memcpy(at + device_.size() + 1, failure_.data(), tail - 1);
  }
  return m;
}

void Presence::stop_for_failure(const std::string& failed) {
  if (failed_.load()) return;
  failure_ = failed;
  failed_.store(true);
  state_.store(State::Stopping);
  wake();
}

std::string Presence::stopped_for(const std::string& device) const {
  std::lock_guard lock(seen_->mutex);
  auto it = seen_->stopped_for.find(device);
  return it == seen_->stopped_for.end() ? std::string() : it->second;
}

void Presence::beat() {
  std::vector<std::byte> m = message();
  bool with_failure = false;
  while (!stop_.load()) {
    // The state first: stop_for_failure sets failed_ before state_, so a Stopping read here
    // always goes out with the failed device's name.
    const State state = state_.load();
    if (!with_failure && failed_.load()) {
      m = message();  // once: the stop names the failed device from now on
      with_failure = true;
    }
    m[0] = static_cast<std::byte>(state);
    writer_->write(m, 0);
    std::unique_lock lock(wake_mutex_);
    wake_.wait_for(lock, kBeat, [this] { return changed_; });
    changed_ = false;
  }
}

std::vector<std::string> Presence::behind(const std::vector<std::string>& peers, State s) const {
  std::vector<std::string> out;
  std::lock_guard lock(seen_->mutex);
  for (const auto& p : peers) {
    auto it = seen_->devices.find(p);
    if (it == seen_->devices.end() || static_cast<int>(it->second.first) < static_cast<int>(s))
      out.push_back(p);
  }
  return out;
}

std::vector<std::string> Presence::known() const {
  std::vector<std::string> out;
  std::lock_guard lock(seen_->mutex);
  for (const auto& [name, seen] : seen_->devices)
    if (name != device_) out.push_back(name);
  return out;
}

bool Presence::left(const std::string& device) const {
  std::lock_guard lock(seen_->mutex);
  auto it = seen_->devices.find(device);
  return it != seen_->devices.end() && it->second.first == State::Stopping;
}

std::vector<std::string> Presence::lost() const {
  std::lock_guard lock(seen_->mutex);
  return {seen_->lost.begin(), seen_->lost.end()};
}

std::chrono::milliseconds Presence::silent_for(const std::string& device) const {
  std::lock_guard lock(seen_->mutex);
  auto it = seen_->devices.find(device);
  if (it == seen_->devices.end()) return std::chrono::hours(24);
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() -
                                                               it->second.second);
}

}  // namespace jb::dds

namespace jb::dds {

ProcessIdentity::Liveness Presence::liveness(const std::string& device) const {
  ProcessIdentity who;
  {
    std::lock_guard lock(seen_->mutex);
    auto it = seen_->processes.find(device);
    if (it == seen_->processes.end()) return ProcessIdentity::Liveness::Unknown;
    who = it->second;
  }
  return who.liveness();
}

}  // namespace jb::dds
