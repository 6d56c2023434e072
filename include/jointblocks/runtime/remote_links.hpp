// The connections between this process's device and devices in other processes, and what
// carries them. When a system runs one device per process, every process builds the whole
// network (the other devices' blocks too, in resources that never run: their types and ports
// fix the shape of every message), and each connection with one end here and the other in
// another device becomes part of a link:
//
//   a link = one event output of one block, towards one device. Each time the block emits that
//   event, one message goes to the device with the values of the outputs it publishes that the
//   device reads (the event's WITH'd outputs, in output order), and the device enqueues every
//   event input the output is connected to there, after writing those values where its blocks
//   read them. A data connection without an event towards that device rides the same way.
//
// Both ends number the links of a pair of devices the same way (by block path, then output), so
// a message is its link's number and its values: 4 bytes + the values' fixed wire format. Every
// message carries the sending resource's cycle number; a receiver refuses, and counts, a message
// that is old (sequence or cycle behind), that skips a cycle, that holds a NaN, or that it
// cannot read.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "jointblocks/runtime/block.hpp"
#include "jointblocks/runtime/transport.hpp"

namespace jb::rt {

class Resource;

/// What the receiving side counted (all devices sending to this one together).
struct LinkCounters {
  std::atomic<std::uint64_t> sent{0};           ///< transport messages (each a batch)
  std::atomic<std::uint64_t> link_messages{0};  ///< links' messages in them
  std::atomic<std::uint64_t> received{0};       ///< applied
  std::atomic<std::uint64_t> not_a_number{0};   ///< refused: a NaN or infinite real
  std::atomic<std::uint64_t> stale{0};          ///< refused: sequence behind (a duplicate)
  /// Refused: of a cycle already over. In a lockstep run the joints' TORQUE_SET events that
  /// arrive after their torques stepped the simulator are these (expected, and harmless).
  std::atomic<std::uint64_t> old_cycle{0};
  std::atomic<std::uint64_t> skipped_cycle{0};  ///< refused: a cycle ahead of the next one
  std::atomic<std::uint64_t> lost{0};           ///< messages missing from a channel's sequence
  std::atomic<std::uint64_t> malformed{0};      ///< refused: no such link, truncated, bad bytes
  std::atomic<std::uint64_t> overflow{0};       ///< refused: the receiver had no free slot
  std::atomic<std::uint64_t> send_failed{0};
  std::uint64_t rejected() const {
    return not_a_number.load() + stale.load() + skipped_cycle.load() + malformed.load() +
           overflow.load();
  }
};

class RemoteLinks {
 public:
  explicit RemoteLinks(std::string local_device);
  ~RemoteLinks();
  RemoteLinks(const RemoteLinks&) = delete;
  RemoteLinks& operator=(const RemoteLinks&) = delete;

  // ---- what the network builder reports, while it wires ------------------------------------
  /// Output `output` of `src` (here) is read on `device`.
  void remote_reader(Block* src, int output, const std::string& device);
  /// Event output `event` of `src` (here) goes to an event input on `device`.
  void remote_event(Block* src, int event, const std::string& device);
  /// Output `output` of `src` (on `device`) is read here through `mirror`, owned by `r`.
  void local_reader(Block* src, int output, const std::string& device, Resource* r,
                    DataChannel* mirror);
  /// Event output `event` of `src` (on `device`) reaches `target` here, in `r`.
  void local_event(Block* src, int event, const std::string& device, Resource* r,
                   const EventTarget& target);

  /// Forms the links (same numbering as every other process), opens one outbound and one
  /// inbound channel per device pair on `transport`, and gives each sending block its sinks.
  /// Call once the network is built, before anything runs.
  Result<bool> open(Transport& transport);

  /// A device this one depends on with no link of its own: one reached by an address the system
  /// does not map (Block::talks_to_unnamed_devices). It is waited for and watched as a peer.
  void add_unlinked_peer(const std::string& device) { unlinked_peers_.insert(device); }

  /// The devices this one sends to and receives from, and its unlinked peers (for waiting on
  /// them before the first cycle, watching them, and ending once they have).
  std::vector<std::string> peers() const;
  /// The devices one of whose channels has no other end yet (empty: all there).
  std::vector<std::string> unconnected() const;
  bool all_connected() const { return unconnected().empty(); }
  const LinkCounters& counters() const { return counters_; }
  /// One line per carried connection group, for `jb check`: "A.B.CNF -> D (2 values, 1 event)".
  std::vector<std::string> describe() const;

 private:
  struct Outgoing;
  struct Batch;
  struct Incoming;
  struct Channel;
  using Key = std::tuple<std::string, int, std::string>;  // source path, event output, device
  struct Pending {
    Block* src = nullptr;
    std::string src_device;
    std::vector<int> outputs;  ///< read on the far side (sorted, unique)
    bool event = false;        ///< an event goes there
    // receiving side
    std::vector<std::tuple<int, Resource*, DataChannel*>> readers;  ///< output, resource, mirror
    std::vector<std::pair<Resource*, EventTarget>> targets;
  };
  /// The outputs `src` publishes with event output `event` (its WITH list and the outputs WITH'd
  /// to no event), as Block::finish_wiring does.
  static std::vector<int> published_with(const Block& src, int event);

  /// Per device: the largest message a channel to or from it carries (a batch of one burst).
  static std::map<std::string, std::size_t> batch_capacities(const std::map<Key, Pending>& links);
  // open()'s steps: the outgoing links and their batches, the incoming links, then one channel
  // each way per device pair on the transport.
  void form_outgoing();
  void form_incoming(bool run_inline);
  Result<bool> open_channels(Transport& transport);

  std::string local_;
  std::map<Key, Pending> pending_out_, pending_in_;
  std::map<std::string, std::unique_ptr<Channel>> out_channels_, in_channels_;  ///< by device
  std::set<std::string> unlinked_peers_;
  std::vector<std::unique_ptr<Outgoing>> outgoing_;
  std::vector<std::unique_ptr<Batch>> batches_;
  std::vector<std::unique_ptr<Incoming>> incoming_;
  LinkCounters counters_;
};

}  // namespace jb::rt
