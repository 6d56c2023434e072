// Keyed record topics (Participant::record_writer, record_reader) on Fast DDS: the type, the
// writer, the listener and their QoS. Internal to jb_dds: participant.cpp creates the entities.
#pragma once

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "jointblocks/dds/participant.hpp"

namespace jb::dds::detail {

namespace fdds = eprosima::fastdds::dds;

/// A writer's id, as MessageView, RecordView and LostHandler give it: its handle (a GUID),
/// folded to 64 bits.
std::uint64_t writer_id(const fdds::InstanceHandle_t& h);

/// A record in memory: its key and up to `capacity` bytes, allocated once.
struct Record {
  std::uint32_t key_length = 0;
  char key[kMaxRecordKey] = {};
  std::uint32_t length = 0;
  std::unique_ptr<std::byte[]> data;
};

/// The type of a topic of records of at most `capacity` bytes.
fdds::TypeSupport record_type(std::size_t capacity);

/// Reliable, transient-local, keep-last 1 per key, liveliness leased for `lease`.
void record_qos(fdds::DataWriterQos& q, std::chrono::milliseconds lease);
void record_qos(fdds::DataReaderQos& q, std::chrono::milliseconds lease);

class DdsRecordWriter final : public RecordWriter {
 public:
  DdsRecordWriter(fdds::DataWriter* w, fdds::TypeSupport& type, std::size_t capacity);
  bool publish(std::string_view key, std::span<const std::byte> bytes) override;
  bool withdraw(std::string_view key) override;
  int matched() const override;
  bool acknowledged(std::chrono::milliseconds timeout) override;

 private:
  bool set_key(std::string_view key);
  fdds::DataWriter* writer_;
  std::size_t capacity_;
  std::unique_ptr<Record> sample_;
  std::mutex mutex_;  ///< publish and withdraw share the sample
};

/// Hands each record to the handler, and tells it when a key goes: disposed or unregistered
/// by its writer, or its writer lost (its lease lapsed or it left).
class RecordListener final : public fdds::DataReaderListener, public Reader {
 public:
  RecordListener(fdds::TypeSupport& type, RecordHandler on_record);
  void on_data_available(fdds::DataReader* reader) override;
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override;
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override;
  int matched() const override { return matched_.load(); }

 private:
  /// The records of every key that `writer` wrote go (Fast DDS marks such instances "no
  /// writers" but gives the reader no sample to take when it has taken them all).
  void writer_gone(const fdds::InstanceHandle_t& writer);
  struct Key {
    std::string key;
    std::vector<fdds::InstanceHandle_t> writers;  ///< that wrote it and have not gone
  };
  RecordHandler on_record_;
  std::unique_ptr<Record> sample_;
  std::mutex mutex_;  ///< DDS calls the listener from its receive and its event threads
  std::map<fdds::InstanceHandle_t, Key> keys_;  ///< the keys alive, by instance
  std::atomic<int> matched_{0};
};

}  // namespace jb::dds::detail
