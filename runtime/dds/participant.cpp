// The Fast DDS side of jb_dds: one DomainParticipant, a byte-message type, writers and readers
// with the QoS the header describes.
#include "jointblocks/dds/participant.hpp"

#include "record_topic.hpp"

#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <set>

namespace jb::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::SerializedPayload_t;

std::string topic_name(const std::string& system, const std::string& what) {
  return "jb/" + system + "/" + what;
}

std::string own_partition(const std::string& name) {
  return "jb-" + name + "-" + std::to_string(::getpid()) + "-" +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
}

namespace {

/// A message in memory: sequence, cycle and up to `capacity` bytes. The buffer is allocated once
/// (createData), so taking and writing samples allocates nothing.
struct Bytes {
  std::uint64_t sequence = 0;
  std::uint64_t cycle = 0;
  std::uint32_t length = 0;
  std::unique_ptr<std::byte[]> data;
};

/// IDL: struct Bytes { unsigned long long sequence; unsigned long long cycle;
///                     sequence<octet, N> data; };  in little-endian CDR.
class BytesType final : public fdds::TopicDataType {
 public:
  explicit BytesType(std::size_t capacity) : capacity_(capacity) {
    setName(("jointblocks::msg::Bytes_" + std::to_string(capacity)).c_str());
    m_typeSize = static_cast<std::uint32_t>(4 + 8 + 8 + 4 + capacity);
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto* m = static_cast<const Bytes*>(data);
    const std::size_t n = 4 + 8 + 8 + 4 + m->length;
    if (m->length > capacity_ || payload->max_size < n) return false;
    auto* out = payload->data;
    out[0] = 0x00;  // encapsulation: CDR, little-endian
    out[1] = 0x01;
    out[2] = out[3] = 0x00;
    std::memcpy(out + 4, &m->sequence, 8);
    std::memcpy(out + 12, &m->cycle, 8);
    std::memcpy(out + 20, &m->length, 4);
    std::memcpy(out + 24, m->data.get(), m->length);
    payload->length = static_cast<std::uint32_t>(n);
    payload->encapsulation = 1;  // CDR_LE
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    auto* m = static_cast<Bytes*>(data);
    const auto* in = payload->data;
    if (payload->length < 24 || in[1] != 0x01) return false;
    std::memcpy(&m->sequence, in + 4, 8);
    std::memcpy(&m->cycle, in + 12, 8);
    std::memcpy(&m->length, in + 20, 4);
    if (m->length > capacity_ || payload->length < 24 + m->length) return false;
    std::memcpy(m->data.get(), in + 24, m->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto* m = static_cast<const Bytes*>(data);
    return [m] { return static_cast<std::uint32_t>(4 + 8 + 8 + 4 + m->length); };
  }
  void* createData() override {
    auto* m = new Bytes();
    m->data = std::make_unique<std::byte[]>(std::max<std::size_t>(capacity_, 1));
    return m;
  }
  void deleteData(void* data) override { delete static_cast<Bytes*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }
  bool is_bounded() const override { return true; }

 private:
  std::size_t capacity_;
};

const eprosima::fastrtps::Duration_t kLiveliness{0, 200000000};  // 200 ms
const eprosima::fastrtps::Duration_t kLivelinessAssert{0, 50000000};

template <class Qos>
void common_qos(Qos& q, std::size_t depth, Liveliness liveliness) {
  q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
  q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = static_cast<std::int32_t>(depth);
  q.data_sharing().off();  // a SIGKILLed peer must not take a survivor with it
  q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration =
      liveliness == Liveliness::Leased ? kLiveliness : eprosima::fastrtps::c_TimeInfinite;
}

using detail::writer_id;

/// A type another program defines: the sample is its serialised bytes (ForeignWriter writes
/// them), behind the CDR little-endian encapsulation header. Each endpoint's sample carries its
/// own capacity, so one registration of a type name serves endpoints of every size: Fast DDS
/// refuses a type name registered again with another size (two arms of different joint counts,
/// each with its own /joint_states, in one participant).
struct Serialised {
  explicit Serialised(std::size_t bytes)
      : capacity(bytes), data(std::make_unique<std::byte[]>(std::max<std::size_t>(bytes, 1))) {}
  std::size_t capacity;
  std::uint32_t length = 0;
  std::unique_ptr<std::byte[]> data;
};

/// The type is unbounded to Fast DDS (is_bounded() is false): a sample's size comes from
/// getSerializedSizeProvider, and the payload pools, sized first from the first endpoint's
/// capacity, grow (PREALLOCATED_WITH_REALLOC, the DDS layer's default).
class ForeignType final : public fdds::TopicDataType {
 public:
  ForeignType(const std::string& name, std::size_t capacity) : capacity_(capacity) {
    setName(name.c_str());
    m_typeSize = static_cast<std::uint32_t>(4 + capacity + 3);  // header, sample, padding
    m_isGetKeyDefined = false;
  }
  // RTPS submessages are 4-byte aligned, and Fast DDS hands its reader a payload's length
  // padded to whole words (a 54-byte payload was read as 56). So a sample of another length is
  // padded here, and the encapsulation's options say by how much (their last two bits, as
  // DDS-XTypes 1.3 has it): a reader gets back exactly the bytes written.
  static std::uint32_t padding(std::uint32_t length) { return (4 - length % 4) % 4; }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto* m = static_cast<const Serialised*>(data);
    const std::uint32_t pad = padding(m->length);
    if (m->length > m->capacity || payload->max_size < 4 + m->length + pad) return false;
    auto* out = payload->data;
    out[0] = 0x00;  // encapsulation: CDR, little-endian
    out[1] = 0x01;
    out[2] = 0x00;
    out[3] = static_cast<std::uint8_t>(pad);
    std::memcpy(out + 4, m->data.get(), m->length);
    std::memset(out + 4 + m->length, 0, pad);
    payload->length = 4 + m->length + pad;
    payload->encapsulation = 1;
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    auto* m = static_cast<Serialised*>(data);
    // Plain CDR little-endian only (what ROS 2's default and foreign_writer send).
    if (payload->length < 4 || payload->data[1] != 0x01) return false;
    const std::uint32_t pad = payload->data[3] & 0x03u;
    if (payload->length - 4 < pad || payload->length - 4 - pad > m->capacity) return false;
    m->length = payload->length - 4 - pad;
    std::memcpy(m->data.get(), payload->data + 4, m->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto* m = static_cast<const Serialised*>(data);
    return [m] { return 4 + m->length + padding(m->length); };
  }
  void* createData() override { return new Serialised(capacity_); }
  void deleteData(void* data) override { delete static_cast<Serialised*>(data); }
  bool getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) override { return false; }

 private:
  std::size_t capacity_;  ///< of the endpoint that registered the type: createData's default
};

class ForeignWriter final : public Writer {
 public:
  ForeignWriter(fdds::DataWriter* w, std::size_t capacity)
      : writer_(w),
        sample_(std::make_unique<Serialised>(capacity)),
        id_(writer_id(w->get_instance_handle())) {}
  bool write(std::span<const std::byte> bytes, std::uint64_t) override {
    if (bytes.size() > sample_->capacity) return false;
    sample_->length = static_cast<std::uint32_t>(bytes.size());
    std::memcpy(sample_->data.get(), bytes.data(), bytes.size());
    return writer_->write(sample_.get());
  }
  int matched() const override {
    fdds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  bool acknowledged(std::chrono::milliseconds timeout) override {
    const auto ms = timeout.count();
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<std::int32_t>(ms / 1000),
               static_cast<std::uint32_t>((ms % 1000) * 1'000'000))) == ReturnCode_t::RETCODE_OK;
  }
  std::uint64_t id() const override { return id_; }

 private:
  fdds::DataWriter* writer_;
  std::unique_ptr<Serialised> sample_;  ///< of this writer's capacity
  std::uint64_t id_;                    ///< of its GUID, as readers see it (publication_handle)
};

/// Hands each sample of a foreign type to the handler, as its serialised bytes.
class ForeignListener final : public fdds::DataReaderListener, public Reader {
 public:
  ForeignListener(std::size_t capacity, MessageHandler on_message)
      : on_message_(std::move(on_message)), sample_(std::make_unique<Serialised>(capacity)) {}
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample_.get(), &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      on_message_(MessageView{0, 0,
                              std::span<const std::byte>(sample_->data.get(), sample_->length),
                              writer_id(info.publication_handle)});
    }
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched_.store(status.current_count);
  }
  int matched() const override { return matched_.load(); }

 private:
  MessageHandler on_message_;
  std::unique_ptr<Serialised> sample_;  ///< of this reader's capacity: a larger sample is dropped
  std::atomic<int> matched_{0};
};

class DdsWriter final : public Writer {
 public:
  DdsWriter(fdds::DataWriter* w, fdds::TypeSupport& type) : writer_(w) {
    sample_.reset(static_cast<Bytes*>(type.create_data()));
  }
  bool write(std::span<const std::byte> bytes, std::uint64_t cycle) override {
    if (bytes.size() > capacity()) return false;
    sample_->sequence = ++sequence_;
    sample_->cycle = cycle;
    sample_->length = static_cast<std::uint32_t>(bytes.size());
    std::memcpy(sample_->data.get(), bytes.data(), bytes.size());
    return writer_->write(sample_.get());
  }
  int matched() const override {
    fdds::PublicationMatchedStatus s;
    writer_->get_publication_matched_status(s);
    return s.current_count;
  }
  std::size_t capacity() const { return writer_->get_type().get()->m_typeSize - 24; }

 private:
  fdds::DataWriter* writer_;
  std::unique_ptr<Bytes> sample_;
  std::uint64_t sequence_ = 0;
};

class Listener final : public fdds::DataReaderListener, public Reader {
 public:
  Listener(fdds::TypeSupport& type, MessageHandler on_message, LostHandler on_lost)
      : on_message_(std::move(on_message)), on_lost_(std::move(on_lost)) {
    sample_.reset(static_cast<Bytes*>(type.create_data()));
  }
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample_.get(), &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      on_message_(MessageView{sample_->sequence, sample_->cycle,
                              std::span<const std::byte>(sample_->data.get(), sample_->length),
                              writer_id(info.publication_handle)});
    }
  }
  void on_liveliness_changed(fdds::DataReader*,
                             const fdds::LivelinessChangedStatus& status) override {
    if (status.not_alive_count_change > 0 && on_lost_)
      on_lost_(writer_id(status.last_publication_handle));
  }
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& status) override {
    matched_.store(status.current_count);
  }
  int matched() const override { return matched_.load(); }

 private:
  MessageHandler on_message_;
  LostHandler on_lost_;
  std::unique_ptr<Bytes> sample_;
  std::atomic<int> matched_{0};
};

class DdsParticipant final : public Participant {
 public:
  explicit DdsParticipant(DdsOptions o) : Participant(std::move(o)) {}
  ~DdsParticipant() override {
    if (participant_) {
      participant_->delete_contained_entities();
      fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }
  }

  Result<bool> start() {
    // Every message goes through the transport, between the participants of one process too.
    // Fast DDS 2.9's in-process shortcut lets one participant's threads call into another's
    // readers, and two participants of one process (two devices of `jb assemble`) deadlock when
    // one is created or deleted while the other delivers to it. Set before the first participant.
    static std::once_flag no_intraprocess;
    std::call_once(no_intraprocess, [] {
      eprosima::fastrtps::LibrarySettingsAttributes library;
      library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
      eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
    });
    // No profile file from the working directory (it would change QoS behind the user's back)
    // unless the user names one.
    if (std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE") == nullptr)
      setenv("SKIP_DEFAULT_XML_FILE", "1", 0);
    fdds::DomainParticipantQos q = fdds::PARTICIPANT_QOS_DEFAULT;
    q.name("jointblocks");
    auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
    if (options_.interfaces.empty()) {
      udp->interfaceWhiteList.emplace_back("127.0.0.1");
      // Unicast discovery reaches participants 0..N-1 of the domain on this host: enough for a
      // process per device of a large arm (the default, 4, leaves the fifth and sixth process of a
      // SCARA deployment unable to find each other).
      udp->maxInitialPeersRange = 64;
      // Discovery by unicast to the loopback ports of the first participants of the domain (one
      // per process here), so that it does not depend on multicast over lo.
      eprosima::fastrtps::rtps::Locator_t peer;
      eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, "127.0.0.1");
      q.wire_protocol().builtin.initialPeersList.push_back(peer);
      // No "same host" filter: the 127.0.0.1 locators already keep every datagram on this host,
      // and Fast DDS's host check reads bytes of the GUID prefix that carry the vendor id, so it
      // would ignore every participant of another vendor (a ROS 2 node on Cyclone DDS, Connext).
    } else {
      for (const auto& i : options_.interfaces) udp->interfaceWhiteList.push_back(i);
      udp->maxInitialPeersRange = 64;
      for (const auto& address : options_.peers) {
        eprosima::fastrtps::rtps::Locator_t peer;
        if (!eprosima::fastrtps::rtps::IPLocator::setIPv4(peer, address) ||
            !eprosima::fastrtps::rtps::IPLocator::isIPv4(address))
          return Error{"peer '" + address + "' is not an IPv4 address"};
        q.wire_protocol().builtin.initialPeersList.push_back(peer);
      }
    }
    q.transport().user_transports.push_back(udp);
    q.transport().use_builtin_transports = false;
    const auto lease_ns = std::chrono::nanoseconds(options_.participant_lease).count();
    const auto period_ns = lease_ns / 10;
    q.wire_protocol().builtin.discovery_config.leaseDuration_announcementperiod = {
        static_cast<std::int32_t>(period_ns / 1'000'000'000),
        static_cast<std::uint32_t>(period_ns % 1'000'000'000)};
    q.wire_protocol().builtin.discovery_config.leaseDuration = {
        static_cast<std::int32_t>(lease_ns / 1'000'000'000),
        static_cast<std::uint32_t>(lease_ns % 1'000'000'000)};
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        static_cast<fdds::DomainId_t>(options_.domain), q);
    if (!participant_)
      return Error{"cannot create a DDS participant in domain " + std::to_string(options_.domain)};
    fdds::PublisherQos pq = fdds::PUBLISHER_QOS_DEFAULT;
    pq.partition().push_back(options_.partition.c_str());
    publisher_ = participant_->create_publisher(pq);
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    sq.partition().push_back(options_.partition.c_str());
    subscriber_ = participant_->create_subscriber(sq);
    if (!publisher_ || !subscriber_) return Error{"cannot create the DDS publisher/subscriber"};
    return true;
  }

  Result<Writer*> writer(const std::string& topic, std::size_t capacity,
                         Liveliness liveliness) override {
    std::lock_guard lock(mutex_);
    auto t = make_topic(topic, capacity);
    if (!t) return t.error();
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    common_qos(q, options_.history_depth, liveliness);
    if (liveliness == Liveliness::Leased) q.liveliness().announcement_period = kLivelinessAssert;
    fdds::DataWriter* w = publisher_->create_datawriter(*t, q);
    if (!w) return Error{"cannot create a DDS writer for " + topic};
    writers_.push_back(std::make_unique<DdsWriter>(w, types_.at(capacity)));
    return writers_.back().get();
  }

  Result<Reader*> reader(const std::string& topic, std::size_t capacity, MessageHandler on_message,
                         Liveliness liveliness, LostHandler on_lost) override {
    std::lock_guard lock(mutex_);
    auto t = make_topic(topic, capacity);
    if (!t) return t.error();
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    common_qos(q, options_.history_depth, liveliness);
    listeners_.push_back(
        std::make_unique<Listener>(types_.at(capacity), std::move(on_message), std::move(on_lost)));
    fdds::DataReader* r =
        subscriber_->create_datareader(*t, q, listeners_.back().get(), fdds::StatusMask::all());
    if (!r) return Error{"cannot create a DDS reader for " + topic};
    return static_cast<Reader*>(listeners_.back().get());
  }

  Result<Writer*> foreign_writer(const std::string& topic, const std::string& type_name,
                                 std::size_t capacity) override {
    std::lock_guard lock(mutex_);
    if (!plain_publisher_) {
      plain_publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
      if (!plain_publisher_) return Error{"cannot create a DDS publisher without partition"};
    }
    if (foreign_written_.count(topic))
      return Error{
          "the DDS topic " + topic +
          " has a writer in this DDS participant already (two would reach a reader mixed)"};
    auto t = make_foreign_topic(topic, type_name, capacity);
    if (!t) return t.error();
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    // Keep the last 10, as a ROS 2 publisher does by default: a reader that falls behind for a
    // moment (a loaded host) still gets every sample; one further behind loses the oldest.
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 10;
    q.data_sharing().off();
    fdds::DataWriter* w = plain_publisher_->create_datawriter(*t, q);
    if (!w) return Error{"cannot create a DDS writer for " + topic};
    foreign_writers_.push_back(std::make_unique<ForeignWriter>(w, capacity));
    foreign_written_.insert(topic);
    return foreign_writers_.back().get();
  }

  Result<Reader*> foreign_reader(const std::string& topic, const std::string& type_name,
                                 std::size_t capacity, MessageHandler on_message) override {
    std::lock_guard lock(mutex_);
    if (!plain_subscriber_) {
      plain_subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
      if (!plain_subscriber_) return Error{"cannot create a DDS subscriber without partition"};
    }
    auto t = make_foreign_topic(topic, type_name, capacity);
    if (!t) return t.error();
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    q.reliability().kind = fdds::BEST_EFFORT_RELIABILITY_QOS;
    q.durability().kind = fdds::VOLATILE_DURABILITY_QOS;
    q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    q.history().depth = 1;
    q.data_sharing().off();
    foreign_listeners_.push_back(
        std::make_unique<ForeignListener>(capacity, std::move(on_message)));
    fdds::DataReader* r = plain_subscriber_->create_datareader(
        *t, q, foreign_listeners_.back().get(), fdds::StatusMask::all());
    if (!r) return Error{"cannot create a DDS reader for " + topic};
    return static_cast<Reader*>(foreign_listeners_.back().get());
  }

  Result<RecordWriter*> record_writer(const std::string& topic, std::size_t capacity,
                                      std::chrono::milliseconds lease) override {
    std::lock_guard lock(mutex_);
    auto t = make_record_topic(topic, capacity);
    if (!t) return t.error();
    fdds::DataWriterQos q = fdds::DATAWRITER_QOS_DEFAULT;
    detail::record_qos(q, lease);
    fdds::DataWriter* w = publisher_->create_datawriter(*t, q);
    if (!w) return Error{"cannot create a DDS writer for " + topic};
    record_writers_.push_back(
        std::make_unique<detail::DdsRecordWriter>(w, record_types_.at(capacity), capacity));
    return record_writers_.back().get();
  }

  Result<Reader*> record_reader(const std::string& topic, std::size_t capacity,
                                std::chrono::milliseconds lease, RecordHandler on_record) override {
    std::lock_guard lock(mutex_);
    auto t = make_record_topic(topic, capacity);
    if (!t) return t.error();
    fdds::DataReaderQos q = fdds::DATAREADER_QOS_DEFAULT;
    detail::record_qos(q, lease);
    record_listeners_.push_back(
        std::make_unique<detail::RecordListener>(record_types_.at(capacity), std::move(on_record)));
    fdds::DataReader* r = subscriber_->create_datareader(*t, q, record_listeners_.back().get(),
                                                         fdds::StatusMask::all());
    if (!r) return Error{"cannot create a DDS reader for " + topic};
    return static_cast<Reader*>(record_listeners_.back().get());
  }

  int matched_writers() const override {
    int n = 0;
    for (const auto& l : listeners_) n += l->matched();
    return n;
  }

 private:
  Result<fdds::Topic*> make_topic(const std::string& name, std::size_t capacity) {
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    auto type = types_.find(capacity);
    if (type == types_.end()) {
      type = types_.emplace(capacity, fdds::TypeSupport(new BytesType(capacity))).first;
      if (type->second.register_type(participant_) != ReturnCode_t::RETCODE_OK)
        return Error{"cannot register the DDS message type"};
    }
    fdds::Topic* t =
        participant_->create_topic(name, type->second.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!t) return Error{"cannot create the DDS topic " + name};
    topics_[name] = t;
    return t;
  }

  /// A topic of another program's type (foreign_writer, foreign_reader), made once for all its
  /// endpoints; its type registered under `type_name` once for every endpoint of that name
  /// (ForeignType says why). Under mutex_.
  Result<fdds::Topic*> make_foreign_topic(const std::string& topic, const std::string& type_name,
                                          std::size_t capacity) {
    if (auto it = topics_.find(topic); it != topics_.end()) {
      // A reader of a topic this participant writes, or reads already: the same topic.
      if (it->second->get_type_name() == type_name) return it->second;
      return Error{"the DDS topic " + topic + " exists already, of the type " +
                   it->second->get_type_name() + ", not " + type_name};
    }
    if (!foreign_types_.count(type_name)) {
      fdds::TypeSupport type(new ForeignType(type_name, capacity));
      if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
        return Error{"cannot register the DDS type " + type_name};
      foreign_types_.emplace(type_name, std::move(type));
    }
    fdds::Topic* t = participant_->create_topic(topic, type_name, fdds::TOPIC_QOS_DEFAULT);
    if (!t) return Error{"cannot create the DDS topic " + topic};
    topics_[topic] = t;
    return t;
  }

  Result<fdds::Topic*> make_record_topic(const std::string& name, std::size_t capacity) {
    if (auto it = topics_.find(name); it != topics_.end()) return it->second;
    auto type = record_types_.find(capacity);
    if (type == record_types_.end()) {
      type = record_types_.emplace(capacity, detail::record_type(capacity)).first;
      if (type->second.register_type(participant_) != ReturnCode_t::RETCODE_OK)
        return Error{"cannot register the DDS record type"};
    }
    fdds::Topic* t =
        participant_->create_topic(name, type->second.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (!t) return Error{"cannot create the DDS topic " + name};
    topics_[name] = t;
    return t;
  }

  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Publisher* publisher_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
  std::map<std::size_t, fdds::TypeSupport> types_;
  std::map<std::string, fdds::Topic*> topics_;
  std::vector<std::unique_ptr<DdsWriter>> writers_;
  fdds::Publisher* plain_publisher_ = nullptr;  ///< no partition: topics of other programs
  std::map<std::string, fdds::TypeSupport> foreign_types_;  ///< by type name
  std::vector<std::unique_ptr<ForeignWriter>> foreign_writers_;
  std::set<std::string> foreign_written_;  ///< the foreign topics written: one writer each
  fdds::Subscriber* plain_subscriber_ = nullptr;
  std::vector<std::unique_ptr<ForeignListener>> foreign_listeners_;
  std::vector<std::unique_ptr<Listener>> listeners_;
  std::map<std::size_t, fdds::TypeSupport> record_types_;
  std::vector<std::unique_ptr<detail::DdsRecordWriter>> record_writers_;
  std::vector<std::unique_ptr<detail::RecordListener>> record_listeners_;
  std::mutex mutex_;
};

}  // namespace

Result<std::unique_ptr<Participant>> Participant::create(const DdsOptions& options) {
  if (options.domain < 0 || options.domain > 232)
    return Error{"DDS domain " + std::to_string(options.domain) + " is not in 0..232"};
  if (options.partition.empty()) return Error{"the DDS partition may not be empty"};
  if (options.participant_lease < std::chrono::milliseconds(50))
    return Error{"a DDS participant's lease must be at least 50 ms"};
  auto p = std::make_unique<DdsParticipant>(options);
  if (auto r = p->start(); !r) return r.error();
  return std::unique_ptr<Participant>(std::move(p));
}

}  // namespace jb::dds
