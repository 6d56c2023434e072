#include "jointblocks/distributed/device_status.hpp"

#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "jointblocks/common/log.hpp"

namespace jb::distributed {

namespace {
constexpr const char* kStateNames[] = {"starting", "running", "held", "stopped", "failed"};
}  // namespace

const char* device_state_name(DeviceState s) {
  return kStateNames[static_cast<int>(s)];
}

std::optional<DeviceState> device_state_from(const std::string& name) {
  for (int i = 0; i < 5; ++i)
    if (name == kStateNames[i]) return static_cast<DeviceState>(i);
  return std::nullopt;
}

std::string encode_status(const DeviceStatus& s) {
  nlohmann::ordered_json j = {
      {"device", s.device}, {"state", device_state_name(s.state)}, {"blames", s.blames}};
  j["cycles"] = s.cycles ? nlohmann::ordered_json(*s.cycles) : nlohmann::ordered_json();
  j["last_cycle_us"] =
      s.last_cycle_us ? nlohmann::ordered_json(*s.last_cycle_us) : nlohmann::ordered_json();
  j["histogram"] = s.histogram ? nlohmann::ordered_json(*s.histogram) : nlohmann::ordered_json();
  if (s.feed_writer) {
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(*s.feed_writer));
    j["feed_writer"] = hex;
  } else {
    j["feed_writer"] = nullptr;
  }
  return j.dump();
}

Result<DeviceStatus> decode_status(std::string_view text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    return Error{std::string("a device status that is not JSON (") + e.what() + ")"};
  }
  if (!j.is_object() || !j.contains("device") || !j["device"].is_string() || !j.contains("state") ||
      !j["state"].is_string())
    return Error{"a device status without its device and state"};
  DeviceStatus s;
  s.device = j["device"].get<std::string>();
  auto state = device_state_from(j["state"].get<std::string>());
  if (!state)
    return Error{"device " + s.device + ": a status of state '" + j["state"].get<std::string>() +
                 "', which this jb does not know"};
  s.state = *state;
  if (j.contains("blames") && j["blames"].is_string()) s.blames = j["blames"].get<std::string>();
  if (j.contains("cycles") && j["cycles"].is_number_unsigned())
    s.cycles = j["cycles"].get<std::uint64_t>();
  if (j.contains("last_cycle_us") && j["last_cycle_us"].is_number())
    s.last_cycle_us = j["last_cycle_us"].get<double>();
  if (j.contains("histogram") && j["histogram"].is_array()) {
    if (j["histogram"].size() != CycleHistogram::kBins)
      return Error{"device " + s.device + ": a histogram of " +
                   std::to_string(j["histogram"].size()) + " bins, not " +
                   std::to_string(CycleHistogram::kBins)};
    std::array<std::uint64_t, CycleHistogram::kBins> h{};
    for (std::size_t i = 0; i < h.size(); ++i) {
      if (!j["histogram"][i].is_number_unsigned())
        return Error{"device " + s.device + ": a histogram count that is not a count"};
      h[i] = j["histogram"][i].get<std::uint64_t>();
    }
    s.histogram = h;
  }
  if (j.contains("feed_writer") && !j["feed_writer"].is_null()) {
    const auto& w = j["feed_writer"];
    const std::string hex = w.is_string() ? w.get<std::string>() : "";
    if (hex.size() != 16 || hex.find_first_not_of("0123456789abcdef") != std::string::npos)
      return Error{"device " + s.device + ": a feed writer that is not 16 hex digits"};
    s.feed_writer = std::stoull(hex, nullptr, 16);
  }
  return s;
}

struct StatusBeacon::Impl {
  dds::RecordWriter* writer = nullptr;
  std::function<DeviceStatus()> sample;
  std::mutex mutex;
  std::condition_variable wake;
  bool changed = false, stop = false;
  std::thread thread;

  bool refused = false;  ///< said once: a record DDS refused (too long a device name)

  void publish() {
    const DeviceStatus s = sample();
    const std::string text = encode_status(s);
    if (!writer->publish(s.device, std::as_bytes(std::span(text.data(), text.size()))) &&
        !refused) {
      refused = true;
      log::warn("device " + s.device + ": its status (" + std::to_string(text.size()) +
                " bytes) was not published: watchers do not see it");
    }
  }
  void run() {
    std::unique_lock lock(mutex);
    while (!stop) {
      wake.wait_for(lock, kStatusPeriod, [this] { return stop || changed; });
      if (stop) break;
      changed = false;
      lock.unlock();
      publish();
      lock.lock();
    }
  }
};

Result<std::unique_ptr<StatusBeacon>> StatusBeacon::create(dds::Participant& participant,
                                                           const std::string& system,
                                                           std::function<DeviceStatus()> sample) {
  auto w = participant.record_writer(dds::topic_name(system, "status"), kDeviceStatusBytes,
                                     kStatusLease);
  if (!w) return w.error();
  auto b = std::unique_ptr<StatusBeacon>(new StatusBeacon());
  b->impl_ = std::make_unique<Impl>();
  b->impl_->writer = *w;
  b->impl_->sample = std::move(sample);
  Impl* impl = b->impl_.get();
  impl->publish();
  impl->thread = std::thread([impl] { impl->run(); });
  return b;
}

StatusBeacon::~StatusBeacon() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->stop = true;
  }
  impl_->wake.notify_all();
  impl_->thread.join();
  // The last word (stopped, failed, held) is what a watcher most wants: let it arrive.
  impl_->publish();
  if (!impl_->writer->acknowledged(std::chrono::milliseconds(500)))
    log::debug("device status: a watcher did not acknowledge the last record within 500 ms");
}

void StatusBeacon::changed() {
  {
    std::lock_guard lock(impl_->mutex);
    impl_->changed = true;
  }
  impl_->wake.notify_all();
}

Result<dds::Reader*> read_status(dds::Participant& participant, const std::string& system,
                                 std::function<void(const DeviceStatus&)> on_status,
                                 std::function<void(const std::string& device)> on_gone) {
  return participant.record_reader(
      dds::topic_name(system, "status"), kDeviceStatusBytes, kStatusLease,
      [on_status = std::move(on_status), on_gone = std::move(on_gone)](const dds::RecordView& r) {
        if (!r.alive) {
          on_gone(std::string(r.key));
          return;
        }
        const std::string_view text(reinterpret_cast<const char*>(r.bytes.data()), r.bytes.size());
        if (auto s = decode_status(text))
          on_status(*s);
        else
          log::warn("status topic: " + s.error().message);
      });
}

}  // namespace jb::distributed
