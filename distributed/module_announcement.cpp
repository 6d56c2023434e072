#include "jointblocks/distributed/module_announcement.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace jb::distributed {

namespace {

constexpr const char* kAnnouncementHeader = "jb-module-announcement 1";
constexpr const char* kPlacementHeader = "jb-placement 1";
/// The placement topic has one key: the arm.
constexpr const char* kArmKey = "arm";

std::span<const std::byte> as_bytes(const std::string& s) {
  return {reinterpret_cast<const std::byte*>(s.data()), s.size()};
}

std::string as_text(std::span<const std::byte> b) {
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}

std::string this_source() {
  char host[256] = {};
  if (::gethostname(host, sizeof host - 1) != 0) std::snprintf(host, sizeof host, "?");
  return "pid " + std::to_string(::getpid()) + " on " + host;
}

/// The next line of `text` from `at` (without its newline); false at the end.
bool next_line(const std::string& text, std::size_t& at, std::string& line) {
  if (at >= text.size()) return false;
  const std::size_t end = text.find('\n', at);
  line = text.substr(at, end == std::string::npos ? std::string::npos : end - at);
  at = end == std::string::npos ? text.size() : end + 1;
  return true;
}

/// "KEY VALUE" with KEY `key`: VALUE, else nullopt.
std::optional<std::string> field(const std::string& line, const std::string& key) {
  if (line.compare(0, key.size() + 1, key + " ") != 0) return std::nullopt;
  return line.substr(key.size() + 1);
}

std::optional<ModuleState> state_of(const std::string& name) {
  for (auto s :
       {ModuleState::Waiting, ModuleState::Placed, ModuleState::Running, ModuleState::Ended}) {
    if (name == state_name(s)) return s;
  }
  return std::nullopt;
}

}  // namespace

std::string robot_partition(const std::string& robot) {
  return "jb-robot-" + robot;
}

Result<std::unique_ptr<dds::Participant>> robot_participant(
    const std::string& robot, int domain, const std::vector<std::string>& interfaces,
    const std::vector<std::string>& peers) {
  dds::DdsOptions o;
  const char* env = std::getenv("JB_DDS_DOMAIN");
  o.domain = domain >= 0 ? domain : (env ? std::atoi(env) : 0);
  o.partition = robot_partition(robot);
  o.interfaces = interfaces;
  o.peers = peers;
  // The module's lease is the participant's: Fast DDS 2.9 renews every AUTOMATIC writer's
  // liveliness while any writer of that kind is alive, whatever its participant (eProsima's
  // issue 4373, fixed after 2.9), so a killed module's writer lease alone never lapses.
  o.participant_lease = kModuleLease;
  return dds::Participant::create(o);
}

const char* state_name(ModuleState s) {
  switch (s) {
    case ModuleState::Waiting:
      return "waiting";
    case ModuleState::Placed:
      return "placed";
    case ModuleState::Running:
      return "running";
    case ModuleState::Ended:
      return "ended";
  }
  return "?";
}

std::string text_digest(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

// --- the announcer ---

Result<std::unique_ptr<ModuleAnnouncer>> ModuleAnnouncer::create(
    dds::Participant& participant, const std::string& robot, const modules::ModuleDescription& m) {
  if (auto ok = modules::validate_module(m, "module '" + m.id + "'"); !ok) return ok.error();
  std::unique_ptr<ModuleAnnouncer> a(new ModuleAnnouncer());
  auto w = participant.record_writer(dds::topic_name(robot, "modules"), kAnnouncementBytes,
                                     kModuleLease);
  if (!w) return w.error();
  a->writer_ = *w;
  a->id_ = m.id;
  a->text_ = modules::module_xml(m);
  a->source_ = this_source();
  if (!a->publish()) return Error{"module '" + m.id + "': its announcement was not sent"};
  return a;
}

ModuleAnnouncer::~ModuleAnnouncer() {
  if (!writer_) return;
  writer_->withdraw(id_);
  writer_->acknowledged(std::chrono::milliseconds(200));  // let the assembler hear it go
}

bool ModuleAnnouncer::publish() {
  const std::string payload = std::string(kAnnouncementHeader) + "\nstate " + state_name(state_) +
                              "\nsource " + source_ + "\n" + text_;
  return writer_->publish(id_, as_bytes(payload));
}

bool ModuleAnnouncer::set_state(ModuleState s) {
  state_ = s;
  return publish();
}

Result<bool> ModuleAnnouncer::describe(const modules::ModuleDescription& m) {
  if (auto ok = modules::validate_module(m, "module '" + m.id + "'"); !ok) return ok.error();
  if (m.id != id_)
    return Error{"module '" + id_ + "': its file now describes module '" + m.id +
                 "'; another module is another process"};
  const std::string before = text_;
  text_ = modules::module_xml(m);
  if (!publish()) {
    text_ = before;
    return Error{"module '" + id_ + "': its new description was not sent"};
  }
  return true;
}

// --- the directory ---

Result<std::unique_ptr<ModuleDirectory>> ModuleDirectory::create(dds::Participant& participant,
                                                                 const std::string& robot) {
  std::unique_ptr<ModuleDirectory> d(new ModuleDirectory());
  // The participant's thread may call after the directory is gone: it holds the shared part.
  auto shared = d->shared_;
  auto r =
      participant.record_reader(dds::topic_name(robot, "modules"), kAnnouncementBytes, kModuleLease,
                                [shared](const dds::RecordView& v) { on_record(*shared, v); });
  if (!r) return r.error();
  return d;
}

void ModuleDirectory::on_record(Shared& shared, const dds::RecordView& r) {
  const std::string id(r.key);
  std::lock_guard lock(shared.mutex);
  const auto key = std::make_pair(id, r.writer);
  if (!r.alive) {
    auto it = shared.modules.find(key);
    if (it == shared.modules.end()) return;
    shared.departed.push_back({id, it->second.source, std::chrono::steady_clock::now()});
    // The latest are what a refusal cites: a module plugged in and out all day is not a leak.
    if (shared.departed.size() > kDepartedKept) shared.departed.erase(shared.departed.begin());
    shared.modules.erase(it);
    ++shared.version;
    shared.changed_at = std::chrono::steady_clock::now();
    shared.changed.notify_all();
    return;
  }
  const std::string payload = as_text(r.bytes);
  AnnouncedModule m;
  m.id = id;
  m.writer = r.writer;
  std::size_t at = 0;
  std::string header, state, source;
  const bool framed = next_line(payload, at, header) && header == kAnnouncementHeader &&
                      next_line(payload, at, state) && next_line(payload, at, source);
  const auto state_field = framed ? field(state, "state") : std::nullopt;
  const auto s = state_field ? state_of(*state_field) : std::nullopt;
  const auto from = framed ? field(source, "source") : std::nullopt;
  if (!s || !from) {
    m.source = "an unknown process";
    m.refused = "module '" + id + "': its announcement is not one this jb reads";
  } else {
    m.state = *s;
    m.source = *from;
    m.text = payload.substr(at);
    auto d = modules::parse_module(m.text, "module '" + id + "' announced by " + m.source);
    if (!d) {
      m.refused = d.error().message;
    } else if (d->id != id) {
      m.refused =
          "module '" + id + "' announced by " + m.source + " describes module '" + d->id + "'";
    } else {
      m.description = std::move(d).value();
    }
  }
  // A new state of the same description is no change of the arm: its time is not the change's.
  const auto old = shared.modules.find(key);
  if (old == shared.modules.end() || old->second.text != m.text)
    shared.changed_at = std::chrono::steady_clock::now();
  shared.modules[key] = std::move(m);
  ++shared.version;
  shared.changed.notify_all();
}

std::vector<AnnouncedModule> ModuleDirectory::present() const {
  std::lock_guard lock(shared_->mutex);
  std::vector<AnnouncedModule> out;
  for (const auto& [key, m] : shared_->modules) out.push_back(m);
  return out;
}

std::vector<DepartedModule> ModuleDirectory::departed() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->departed;
}

std::chrono::steady_clock::time_point ModuleDirectory::changed_at() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->changed_at;
}

std::uint64_t ModuleDirectory::version() const {
  std::lock_guard lock(shared_->mutex);
  return shared_->version;
}

std::uint64_t ModuleDirectory::wait_change(std::uint64_t seen,
                                           std::chrono::milliseconds timeout) const {
  std::unique_lock lock(shared_->mutex);
  shared_->changed.wait_for(lock, timeout, [&] { return shared_->version > seen; });
  return shared_->version;
}

// --- the placement ---

const Placement::Slot* Placement::slot_of(const std::string& id) const {
  for (const auto& s : modules) {
    if (s.id == id) return &s;
  }
  return nullptr;
}

std::string encode_placement(const Placement& p) {
  std::ostringstream x;
  x << kPlacementHeader << "\ngeneration " << p.generation << "\npartition " << p.partition << "\n";
  for (const auto& s : p.modules)
    x << "module " << s.id << " " << s.device << " " << s.digest << "\n";
  x << "system\n" << p.system;
  return x.str();
}

Result<Placement> decode_placement(const std::string& text) {
  Placement p;
  std::size_t at = 0;
  std::string line;
  if (!next_line(text, at, line) || line != kPlacementHeader) {
    return Error{"a placement that is not one this jb reads"};
  }
  if (!next_line(text, at, line) || !field(line, "generation")) {
    return Error{"a placement without its generation"};
  }
  try {
    p.generation = std::stoull(*field(line, "generation"));
  } catch (const std::exception&) {
    return Error{"a placement whose generation is not a number"};
  }
  if (!next_line(text, at, line) || !field(line, "partition")) {
    return Error{"a placement without its partition"};
  }
  p.partition = *field(line, "partition");
  while (next_line(text, at, line) && line != "system") {
    auto m = field(line, "module");
    if (!m) return Error{"a placement with the line '" + line + "'"};
    std::istringstream in(*m);
    Placement::Slot s;
    if (!(in >> s.id >> s.device >> s.digest))
      return Error{"a placement with the line '" + line + "'"};
    p.modules.push_back(std::move(s));
  }
  if (line != "system") return Error{"a placement without its system"};
  p.system = text.substr(at);
  return p;
}

Result<std::unique_ptr<PlacementWriter>> PlacementWriter::create(dds::Participant& participant,
                                                                 const std::string& robot) {
  std::unique_ptr<PlacementWriter> w(new PlacementWriter());
  auto r =
      participant.record_writer(dds::topic_name(robot, "placement"), kPlacementBytes, kModuleLease);
  if (!r) return r.error();
  w->writer_ = *r;
  return w;
}

bool PlacementWriter::publish(const Placement& p) {
  const std::string text = encode_placement(p);
  return text.size() <= kPlacementBytes && writer_->publish(kArmKey, as_bytes(text));
}

bool PlacementWriter::withdraw() {
  return writer_->withdraw(kArmKey);
}

Result<std::unique_ptr<PlacementReader>> PlacementReader::create(dds::Participant& participant,
                                                                 const std::string& robot) {
  std::unique_ptr<PlacementReader> reader(new PlacementReader());
  auto shared = reader->shared_;
  auto r = participant.record_reader(dds::topic_name(robot, "placement"), kPlacementBytes,
                                     kModuleLease, [shared](const dds::RecordView& v) {
                                       std::lock_guard lock(shared->mutex);
                                       if (!v.alive) {
                                         shared->latest.reset();
                                       } else if (auto p = decode_placement(as_text(v.bytes))) {
                                         shared->latest = std::move(p).value();
                                       } else {
                                         shared->malformed = p.error().message;
                                       }
                                       shared->changed.notify_all();
                                     });
  if (!r) return r.error();
  return reader;
}

namespace {
bool same_placement(const Placement& a, const Placement& b) {
  return a.partition == b.partition && a.generation == b.generation;
}
}  // namespace

std::optional<Placement> PlacementReader::wait_other(const Placement* last,
                                                     std::chrono::milliseconds timeout) const {
  std::unique_lock lock(shared_->mutex);
  const bool got = shared_->changed.wait_for(lock, timeout, [&] {
    return shared_->latest && (!last || !same_placement(*shared_->latest, *last));
  });
  if (!got) return std::nullopt;
  return shared_->latest;
}

bool PlacementReader::current(const Placement& p) const {
  std::lock_guard lock(shared_->mutex);
  return shared_->latest && same_placement(*shared_->latest, p);
}

}  // namespace jb::distributed
