#include "jointblocks/dds/joint_state.hpp"

#include <algorithm>
#include <cctype>

#include <time.h>

#include <cstring>

namespace jb::dds {

namespace {

// Plain CDR: every primitive aligned to its size, counted from the start of the data (after
// the encapsulation header); a string is its length with the NUL, the bytes and the NUL.
class CdrWriter {
 public:
  explicit CdrWriter(std::vector<std::byte>& out) : out_(out) {}
  void align(std::size_t n) {
    while (out_.size() % n != 0) out_.push_back(std::byte{0});
  }
  template <class T>
  void put(T v) {
    align(sizeof(T));
    const auto at = out_.size();
    out_.resize(at + sizeof(T));
    std::memcpy(out_.data() + at, &v, sizeof(T));
  }
  void put_string(const std::string& s) {
    put(static_cast<std::uint32_t>(s.size() + 1));
    for (char c : s) out_.push_back(static_cast<std::byte>(c));
    out_.push_back(std::byte{0});
  }
  /// A sequence of n doubles, zero for now: where the first one is.
  std::size_t put_doubles(std::size_t n) {
    put(static_cast<std::uint32_t>(n));
    if (n == 0) return out_.size();
    align(8);
    const auto at = out_.size();
    out_.resize(at + 8 * n);
    return at;
  }
  std::size_t size() const { return out_.size(); }

 private:
  std::vector<std::byte>& out_;
};

// The reader's side of the same rules; every read is bounds-checked.
class CdrReader {
 public:
  explicit CdrReader(std::span<const std::byte> in) : in_(in) {}
  bool align(std::size_t n) {
    at_ = (at_ + n - 1) / n * n;
    return at_ <= in_.size();
  }
  template <class T>
  bool get(T& v) {
    if (!align(sizeof(T)) || in_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&v, in_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool get_string(std::string& s) {
    std::uint32_t n = 0;
    if (!get(n) || n == 0 || in_.size() - at_ < n) return false;
    s.assign(reinterpret_cast<const char*>(in_.data() + at_), n - 1);  // without its NUL
    at_ += n;
    return true;
  }
  bool get_doubles(std::vector<double>& v) {
    std::uint32_t n = 0;
    if (!get(n) || n > (in_.size() - at_) / 8) return false;
    v.resize(n);
    for (double& x : v)
      if (!get(x)) return false;
    return true;
  }
  std::size_t at() const { return at_; }

 private:
  std::span<const std::byte> in_;
  std::size_t at_ = 0;
};

void patch(std::vector<std::byte>& bytes, std::size_t at, std::size_t n,
           std::span<const double> v) {
  for (std::size_t i = 0; i < n; ++i) {
    const double x = i < v.size() ? v[i] : 0.0;
    std::memcpy(bytes.data() + at + 8 * i, &x, 8);
  }
}

}  // namespace

JointStateSample::JointStateSample(const std::vector<std::string>& names,
                                   const std::string& frame_id)
    : n_(names.size()) {
  CdrWriter w(bytes_);
  w.put<std::int32_t>(0);   // header.stamp.sec
  w.put<std::uint32_t>(0);  // header.stamp.nanosec
  w.put_string(frame_id);   // header.frame_id
  w.put(static_cast<std::uint32_t>(names.size()));
  for (const auto& n : names) w.put_string(n);
  position_ = w.put_doubles(n_);
  velocity_ = w.put_doubles(n_);
  effort_ = w.put_doubles(n_);
}

void JointStateSample::set(std::int32_t sec, std::uint32_t nanosec,
                           std::span<const double> position, std::span<const double> velocity,
                           std::span<const double> effort) {
  std::memcpy(bytes_.data(), &sec, 4);
  std::memcpy(bytes_.data() + 4, &nanosec, 4);
  patch(bytes_, position_, n_, position);
  patch(bytes_, velocity_, n_, velocity);
  patch(bytes_, effort_, n_, effort);
}

Result<std::string> joint_state_topic(const std::string& ros_namespace) {
  std::string ns = ros_namespace;
  if (!ns.empty() && ns.front() == '/') ns.erase(0, 1);
  if (!ns.empty() && ns.back() == '/') ns.pop_back();
  if (ns.empty()) return std::string(kJointStateTopic);
  std::size_t start = 0;
  while (start <= ns.size()) {
    const std::size_t end = std::min(ns.find('/', start), ns.size());
    const std::string token = ns.substr(start, end - start);
    const auto bad = std::find_if_not(token.begin(), token.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (token.empty() || bad != token.end() || std::isdigit(static_cast<unsigned char>(token[0])))
      return Error{"ROS 2 namespace '" + ros_namespace + "': '" + token +
                   "' is not a name ROS 2 takes (letters, digits and underscores, not starting "
                   "with a digit)"};
    start = end + 1;
  }
  return "rt/" + ns + "/joint_states";
}

Result<std::unique_ptr<JointStatePublisher>> JointStatePublisher::create(
    Participant& participant, const std::vector<std::string>& names,
    const std::string& ros_namespace) {
  auto topic = joint_state_topic(ros_namespace);
  if (!topic) return topic.error();
  auto p = std::unique_ptr<JointStatePublisher>(new JointStatePublisher(names));
  auto w = participant.foreign_writer(*topic, kJointStateType, p->sample_.bytes().size());
  if (!w) return w.error();
  p->writer_ = *w;
  return p;
}

void JointStatePublisher::publish(std::span<const double> position,
                                  std::span<const double> velocity,
                                  std::span<const double> effort) {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  sample_.set(static_cast<std::int32_t>(now.tv_sec), static_cast<std::uint32_t>(now.tv_nsec),
              position, velocity, effort);
  if (writer_->write(sample_.bytes(), 0)) ++published_;
}

Result<JointStateMessage> decode_joint_state(std::span<const std::byte> bytes) {
  CdrReader r(bytes);
  JointStateMessage m;
  std::uint32_t names = 0;
  if (!r.get(m.sec) || !r.get(m.nanosec) || !r.get_string(m.frame_id))
    return Error{"a JointState that ends in its header"};
  if (!r.get(names) || names > bytes.size() / 5)  // a name is at least 5 bytes
    return Error{"a JointState whose name list is cut short"};
  m.names.resize(names);
  for (auto& n : m.names)
    if (!r.get_string(n)) return Error{"a JointState whose names end too soon"};
  if (!r.get_doubles(m.position) || !r.get_doubles(m.velocity) || !r.get_doubles(m.effort))
    return Error{"a JointState whose position, velocity or effort ends too soon (at byte " +
                 std::to_string(r.at()) + " of " + std::to_string(bytes.size()) + ")"};
  return m;
}

Result<Reader*> read_joint_states(
    Participant& participant, const std::string& ros_namespace,
    std::function<void(const JointStateMessage&, std::uint64_t writer)> on_state,
    std::function<void(const std::string& why)> on_bad) {
  auto topic = joint_state_topic(ros_namespace);
  if (!topic) return topic.error();
  return participant.foreign_reader(
      *topic, kJointStateType, kJointStateReadBytes,
      [on_state = std::move(on_state), on_bad = std::move(on_bad)](const MessageView& m) {
        if (auto s = decode_joint_state(m.bytes))
          on_state(*s, m.writer);
        else if (on_bad)
          on_bad(s.error().message);
      });
}

}  // namespace jb::dds
