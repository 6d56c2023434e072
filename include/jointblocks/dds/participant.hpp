// A Fast DDS participant (one per running device; a process may have several, each system its
// own), and the byte-message topics the runtime's transport rides on. QoS from what was measured on
// this machine (docs/distribution.md): best-effort, keep-last (a depth that covers a burst),
// volatile, data-sharing off (a dead peer must not take its neighbours down), UDPv4 on loopback
// only unless interfaces are named, a partition per deployment so that two on one host never see
// each other. No Fast DDS type leaks out of here.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/result.hpp"

namespace jb::dds {

struct DdsOptions {
  int domain = 0;                         ///< DDS domain id (ROS_DOMAIN_ID style), 0..232
  std::string partition = "jointblocks";  ///< a deployment's own partition
  /// Network interfaces (addresses) to use; empty: loopback only (127.0.0.1).
  std::vector<std::string> interfaces;
  /// With interfaces: addresses of hosts to discover by unicast (initial peers), for networks
  /// without multicast; empty: multicast discovery only.
  std::vector<std::string> peers;
  std::size_t history_depth = 64;  ///< keep-last depth of every reader and writer
  /// How long the other participants take this one for alive after its last announcement (it
  /// announces itself ten times per lease). A process killed is seen gone within it: Fast DDS
  /// 2.9's writer liveliness does not tell it sooner (docs/modules.md).
  std::chrono::milliseconds participant_lease{2000};
};

/// One message as it arrives: the writer's sequence number (1, 2, ...), the cycle it belongs to
/// (or 0 outside cycles), and its bytes (valid during the callback only).
struct MessageView {
  std::uint64_t sequence = 0;
  std::uint64_t cycle = 0;
  std::span<const std::byte> bytes;
  std::uint64_t writer = 0;  ///< which writer sent it (an id, the same in `LostHandler`)
};

/// Called on a DDS thread for every message a reader takes.
using MessageHandler = std::function<void(const MessageView&)>;
/// Called on a DDS thread when a writer of a leased topic lost its liveliness (MessageView's id).
using LostHandler = std::function<void(std::uint64_t writer)>;

/// Whether a topic's writers are watched by DDS liveliness (a lease). A leased reader renews the
/// lease of a writer with every sample it takes, which costs a timer update per sample (measured
/// here: a quarter of a distributed SCARA cycle when every channel was leased), so only the
/// presence topic is: it beats every 5 ms, whatever the control traffic.
enum class Liveliness { None, Leased };

class Writer {
 public:
  virtual ~Writer() = default;
  /// Sends `bytes` (at most the topic's capacity) with the next sequence number; false if DDS
  /// refused it. Allocates nothing once the writer exists.
  virtual bool write(std::span<const std::byte> bytes, std::uint64_t cycle) = 0;
  /// Readers of this topic currently matched.
  virtual int matched() const = 0;
  /// For a reliable writer: waits up to `timeout` until every matched reader has acknowledged
  /// what was written (a process about to leave lets its last sample arrive); true at once for
  /// a best-effort one.
  virtual bool acknowledged(std::chrono::milliseconds) { return true; }
  /// This writer as its readers see it (MessageView::writer): a watcher told the id elsewhere
  /// can tell its samples from another writer's. 0: not known (foreign_writer's know theirs).
  virtual std::uint64_t id() const { return 0; }
};

class Reader {
 public:
  virtual ~Reader() = default;
  /// Writers of this topic currently matched.
  virtual int matched() const = 0;
};

/// A record of a keyed topic as it arrives (valid during the callback only): the latest bytes
/// of its key from `writer`, or that this writer's record of the key is gone (it withdrew it,
/// left, or its lease lapsed). Two writers of one key are told apart by `writer`.
struct RecordView {
  std::string_view key;
  std::span<const std::byte> bytes;  ///< empty when gone
  bool alive = true;
  std::uint64_t writer = 0;
};
/// Called on a DDS thread for every record a reader takes, and for every key that goes.
using RecordHandler = std::function<void(const RecordView&)>;

/// The writer of a keyed topic: one record per key, the last one kept for late readers.
class RecordWriter {
 public:
  virtual ~RecordWriter() = default;
  /// Publishes `bytes` (at most the topic's capacity) as the record of `key` (at most
  /// kMaxRecordKey bytes); false if DDS refused it.
  virtual bool publish(std::string_view key, std::span<const std::byte> bytes) = 0;
  /// Withdraws the record of `key`: readers see it go.
  virtual bool withdraw(std::string_view key) = 0;
  virtual int matched() const = 0;
  /// Waits up to `timeout` until every matched reader acknowledged what was written.
  virtual bool acknowledged(std::chrono::milliseconds timeout) = 0;
};

inline constexpr std::size_t kMaxRecordKey = 64;

class Participant {
 public:
  virtual ~Participant() = default;
  /// A participant in `options.domain` (each of a process's systems may have its own).
  static Result<std::unique_ptr<Participant>> create(const DdsOptions& options);

  /// A topic of messages of at most `capacity` bytes, written from this process.
  virtual Result<Writer*> writer(const std::string& topic, std::size_t capacity,
                                 Liveliness liveliness = Liveliness::None) = 0;
  /// Reads `topic`; `on_message` runs on a DDS thread for each message. With a lease, `on_lost`
  /// (may be empty) runs when one of the topic's writers is no longer alive (liveliness lost).
  virtual Result<Reader*> reader(const std::string& topic, std::size_t capacity,
                                 MessageHandler on_message,
                                 Liveliness liveliness = Liveliness::None,
                                 LostHandler on_lost = {}) = 0;
  /// A topic whose type another program defines (ROS 2's, docs/distribution.md): `type_name`
  /// is that type's DDS name and write() takes a sample already in its serialised form (plain
  /// CDR, little-endian, without the encapsulation header; the cycle is not sent). Outside the
  /// deployment's partition (ROS 2 uses none); reliable, keep-last 10, volatile, as ROS 2's
  /// default profile is. Samples of at most `capacity` bytes; the topics of one type name may
  /// each have their own capacity (two arms of different joint counts in one process). One
  /// writer per topic in a participant: a second is refused (two would reach a reader mixed).
  virtual Result<Writer*> foreign_writer(const std::string& topic, const std::string& type_name,
                                         std::size_t capacity) = 0;
  /// Reads a topic of another program's type (as foreign_writer writes one): `on_message` gets
  /// each sample's serialised bytes (without the encapsulation header; sequence and cycle 0), on
  /// a DDS thread. Outside the partition; best-effort, keep-last 1: a reader that only shows the
  /// latest state never slows the writer down.
  virtual Result<Reader*> foreign_reader(const std::string& topic, const std::string& type_name,
                                         std::size_t capacity, MessageHandler on_message) = 0;
  /// A keyed topic of records (docs/modules.md): reliable, transient-local, keep-last 1 per key,
  /// so that a reader that joins late receives the last record of every key still there; the
  /// writers' liveliness is leased (`lease`), so a reader learns that a key's process is gone
  /// within it. Records of at most `capacity` bytes, in the deployment's partition.
  virtual Result<RecordWriter*> record_writer(const std::string& topic, std::size_t capacity,
                                              std::chrono::milliseconds lease) = 0;
  virtual Result<Reader*> record_reader(const std::string& topic, std::size_t capacity,
                                        std::chrono::milliseconds lease,
                                        RecordHandler on_record) = 0;
  /// Writers of readers' topics currently matched, over all readers.
  virtual int matched_writers() const = 0;
  const DdsOptions& options() const { return options_; }

 protected:
  explicit Participant(DdsOptions o) : options_(std::move(o)) {}
  DdsOptions options_;
};

/// The topic names this project uses: "jb/<system>/<what>" (ROS 2's own topics start "rt/").
std::string topic_name(const std::string& system, const std::string& what);
/// A partition no other run has: "jb-<name>-<pid>-<steady clock>" (a deployment's or a
/// distributed demo's own, so that two on one host never see each other).
std::string own_partition(const std::string& name);

}  // namespace jb::dds
