// The live view (jointblocks/view/live_view.hpp): the page made once, with the arm at q = 0;
// then the feed's joint states and the devices' statuses taken on DDS's threads, and turned into
// events for the pages on the server's thread, at most 30 a second (a state) and 4 (the devices).
#include "jointblocks/view/live_view.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <thread>

#include "../page_parts.hpp"
#include "device_states.hpp"
#include "feed_choice.hpp"
#include "jointblocks/common/cycle_histogram.hpp"
#include "jointblocks/common/log.hpp"
#include "jointblocks/dds/joint_state.hpp"
#include "jointblocks/dds/participant.hpp"
#include "jointblocks/distributed/device_status.hpp"
#include "stream_server.hpp"

namespace jb::view {

namespace {
std::string event(const char* name, const Json& data) {
  return std::string("event: ") + name + "\ndata: " + data.dump() + "\n\n";
}
}  // namespace

struct LiveView::Impl {
  LiveViewOptions options;
  ArmScene arm;
  std::unique_ptr<StreamServer> server;
  std::unique_ptr<dds::Participant> participant;

  // Taken on DDS's threads; read under the mutex by the server's thread and by finish().
  mutable std::mutex mutex;
  dds::JointStateMessage latest;
  std::uint64_t version = 0;  ///< of `latest`
  std::size_t taken = 0;
  double first_stamp = std::numeric_limits<double>::quiet_NaN();
  FeedChoice feed;                 ///< whose joint states are shown
  int feed_generation = 0;         ///< counts the feeds shown: the page starts its trail again
  std::vector<std::string> notes;  ///< what the page is told once (a feed not shown, and why)
  std::map<std::string, HeardDevice> heard;
  std::vector<std::string> order;  ///< the options' devices, then others as heard
  std::uint64_t status_version = 0;
  std::optional<RunEnd> ended;  ///< set by finish()

  // The server thread's own (and finish()'s, once that thread has stopped ticking).
  std::uint64_t sent_version = 0, sent_status = 0;
  std::chrono::steady_clock::time_point status_sent{};
  std::vector<Pose> poses;
  std::vector<float> pose_values;

  void note_once(const std::string& text) {
    // A few notes say what is wrong; a feed that is wrong in ever new ways says no more.
    if (notes.size() >= 4 || std::find(notes.begin(), notes.end(), text) != notes.end()) return;
    notes.push_back(text);
    log::warn("jb view: " + text);
    ++status_version;
  }

  void take_state(const dds::JointStateMessage& m, std::uint64_t writer) {
    std::lock_guard lock(mutex);
    if (m.names != arm.chain.joint_names || m.position.size() != m.names.size()) {
      note_once("the joint states on the feed are not of this arm (" +
                std::to_string(m.names.size()) + " joints" +
                (m.names.empty() ? std::string() : ", the first '" + m.names.front() + "'") +
                "): not shown");
      return;
    }
    // Two feeds of this arm on the topic: two deployments on one domain in one ROS 2
    // namespace. Only this deployment's is shown, not a mix of both (feed_choice.hpp).
    if (!feed.shows(writer)) {
      note_once(feed.known()
                    ? "another deployment's feed of this arm is on the joint-state topic (the "
                      "same domain and ROS 2 namespace): not shown"
                    : "a second feed of this arm is on the joint-state topic (another deployment "
                      "in the same domain and ROS 2 namespace): the first is shown until the "
                      "simulator's status names its own");
      return;
    }
    for (double q : m.position)
      if (!std::isfinite(q)) return;  // never drawn: the page keeps the last good one
    latest = m;
    if (std::isnan(first_stamp)) first_stamp = m.sec + m.nanosec * 1e-9;
    ++version;
    ++taken;
  }

  void bad_state(const std::string& why) {
    std::lock_guard lock(mutex);
    note_once("a joint state that does not read: " + why);
  }

  void take_status(const distributed::DeviceStatus& s) {
    std::lock_guard lock(mutex);
    if (std::find(order.begin(), order.end(), s.device) == order.end()) order.push_back(s.device);
    heard[s.device] = HeardDevice{s, false};
    if (s.feed_writer) {
      const bool was = feed.switched();
      feed.own(*s.feed_writer);
      if (feed.switched() && !was) {
        // The states shown were another deployment's: start again from this one's.
        first_stamp = std::numeric_limits<double>::quiet_NaN();
        taken = 0;  // and the other's last state is not sent again (tick, opened, finish)
        ++feed_generation;
        note_once(
            "the states first shown were another deployment's feed (the same domain and "
            "ROS 2 namespace); this deployment's are shown since its status named it");
      }
    }
    ++status_version;
  }

  void gone(const std::string& device) {
    std::lock_guard lock(mutex);
    if (auto it = heard.find(device); it != heard.end()) it->second.gone = true;
    ++status_version;
  }

  /// The state event of `latest` (under the mutex).
  std::string state_event() {
    const std::size_t n = latest.position.size();
    poses.resize(n);
    pose_values.resize((n + 1) * 7);
    body_poses(arm.chain, latest.position, poses, pose_values.data());
    Json p = Json::array();
    for (float v : pose_values) p.push_back(v);
    auto numbers = [](const std::vector<double>& v) {
      Json a = Json::array();
      for (double x : v) a.push_back(std::isfinite(x) ? Json(x) : Json());
      return a;
    };
    return event("state", {{"t", latest.sec + latest.nanosec * 1e-9 - first_stamp},
                           {"poses", p},
                           {"q", numbers(latest.position)},
                           {"qd", numbers(latest.velocity)},
                           {"tau", numbers(latest.effort)},
                           {"count", taken},
                           {"feed", feed_generation}});
  }

  /// Each device's state as a watcher can tell it (under the mutex).
  std::string status_event() {
    Json devices = Json::array();
    for (const DeviceView& d : device_views(order, heard, ended)) {
      Json j = {{"name", d.name}, {"state", d.state}, {"why", d.why}};
      const auto* s = d.status;
      j["cycles"] = s && s->cycles ? Json(*s->cycles) : Json();
      j["last_cycle_us"] = s && s->last_cycle_us ? Json(*s->last_cycle_us) : Json();
      j["histogram"] = s && s->histogram ? Json(*s->histogram) : Json();
      devices.push_back(std::move(j));
    }
    std::string note;
    for (const auto& n : notes) note += (note.empty() ? "" : "; ") + n;
    return event("status", {{"devices", devices}, {"note", note}});
  }

  std::string tick() {
    std::lock_guard lock(mutex);
    std::string out;
    if (version != sent_version) {
      if (taken > 0) out += state_event();
      sent_version = version;
    }
    const auto now = std::chrono::steady_clock::now();
    if (status_version != sent_status || now - status_sent >= std::chrono::milliseconds(250)) {
      out += status_event();
      sent_status = status_version;
      status_sent = now;
    }
    return out;
  }

  std::string opened() {
    std::lock_guard lock(mutex);
    return (taken > 0 ? state_event() : std::string()) + status_event();
  }
};

Result<std::unique_ptr<LiveView>> LiveView::start(const LiveViewOptions& o) {
  auto v = std::unique_ptr<LiveView>(new LiveView());
  v->impl_ = std::make_unique<Impl>();
  Impl& m = *v->impl_;
  m.options = o;
  m.order = o.devices;
  auto bundle = read_bundle();
  if (!bundle) return bundle.error();
  auto arm = load_arm_scene(o.model, o.base_link, o.tip_link);
  if (!arm) return arm.error();
  m.arm = std::move(*arm);
  auto server = StreamServer::listen(o.port);
  if (!server) return server.error();
  m.server = std::move(*server);

  // The page: the arm at q = 0 as its one frame (the first state replaces it), no values yet.
  const auto n = static_cast<std::size_t>(m.arm.chain.size());
  Json columns = Json::array({"t"});
  for (const char* what : {"q", "qd", "tau"})
    for (std::size_t j = 1; j <= n; ++j) columns.push_back(what + std::to_string(j));
  std::vector<float> frame((n + 1) * 7 + columns.size(), std::numeric_limits<float>::quiet_NaN());
  std::vector<double> zero(n, 0.0);
  std::vector<Pose> poses(n);
  body_poses(m.arm.chain, zero, poses, frame.data());
  Json edges = Json::array();
  for (std::size_t i = 0; i <= CycleHistogram::kBins; ++i)
    edges.push_back(CycleHistogram::edge_us(i));
  Json meta = {{"format", 1}};
  meta.update(arm_meta(m.arm));
  meta.update(Json{{"live", true},
                   {"title", o.title.empty() ? m.arm.chain.name : o.title},
                   {"system", o.system},
                   {"columns", columns},
                   {"frames", 1},
                   {"stride", 1},
                   {"trace_rows", Json()},
                   {"events", Json::array()},
                   {"summary", {{"max_path_deviation_mm", Json()}, {"final_error_mm", Json()}}},
                   {"notes", m.arm.notes},
                   {"histogram_edges_us", edges}});
  StreamServer::Handlers h;
  h.page = page_html("jb view: " + (o.title.empty() ? m.arm.chain.name : o.title) + " (live)", meta,
                     base64(frame.data(), frame.size() * sizeof(float)), *bundle);

  dds::DdsOptions d;
  d.domain = o.domain;
  d.partition = o.partition;
  d.interfaces = o.interfaces;  // where the deployment's devices are (default: loopback)
  d.peers = o.peers;
  auto p = dds::Participant::create(d);
  if (!p) return p.error();
  m.participant = std::move(*p);
  auto status = distributed::read_status(
      *m.participant, o.system, [&m](const distributed::DeviceStatus& s) { m.take_status(s); },
      [&m](const std::string& device) { m.gone(device); });
  if (!status) return status.error();
  auto states = dds::read_joint_states(
      *m.participant, o.ros_namespace,
      [&m](const dds::JointStateMessage& s, std::uint64_t writer) { m.take_state(s, writer); },
      [&m](const std::string& why) { m.bad_state(why); });
  if (!states) return states.error();
  h.opened = [&m] { return m.opened(); };
  h.tick = [&m] { return m.tick(); };
  m.server->serve(std::move(h));
  return v;
}

LiveView::~LiveView() {
  if (!impl_) return;
  impl_->server.reset();       // no more ticks
  impl_->participant.reset();  // no more callbacks
}

int LiveView::port() const {
  return impl_->server->port();
}

std::string LiveView::url() const {
  return "http://127.0.0.1:" + std::to_string(port()) + "/";
}

std::size_t LiveView::pages() const {
  return impl_->server->streams();
}

std::size_t LiveView::states() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->taken;
}

void LiveView::finish(const std::string& outcome, std::chrono::milliseconds linger, RunEnd end) {
  // What the devices said last is on its way: their last statuses are acknowledged before
  // they leave, the feed's last state is sent before; a moment lets both be taken.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  std::string last;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->ended = end;
    if (impl_->taken > 0) last += impl_->state_event();
    last += impl_->status_event();
  }
  last += event("end", {{"outcome", outcome}});
  impl_->server->finish(std::move(last), linger);
}

}  // namespace jb::view
