#include "record_topic.hpp"

#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include <algorithm>
#include <cstring>

namespace jb::dds::detail {

namespace {

using eprosima::fastrtps::rtps::InstanceHandle_t;
using eprosima::fastrtps::rtps::SerializedPayload_t;

std::size_t align4(std::size_t n) {
  return (n + 3) & ~std::size_t{3};
}

/// IDL: struct Record { @key string<64> key; sequence<octet, N> data; };  CDR little-endian
/// (the string's length counts its terminating NUL, as CDR has it).
class RecordType final : public fdds::TopicDataType {
 public:
  explicit RecordType(std::size_t capacity) : capacity_(capacity) {
    setName(("jointblocks::msg::Record_" + std::to_string(capacity)).c_str());
    m_typeSize = static_cast<std::uint32_t>(max_size(kMaxRecordKey, capacity));
    m_isGetKeyDefined = true;
  }
  static std::size_t max_size(std::size_t key, std::size_t length) {
    return 4 + 4 + align4(key + 1) + 4 + length;
  }
  bool serialize(void* data, SerializedPayload_t* payload) override {
    const auto* m = static_cast<const Record*>(data);
    const std::size_t n = max_size(m->key_length, m->length);
    if (m->length > capacity_ || m->key_length > kMaxRecordKey || payload->max_size < n) {
      return false;
    }
    auto* out = payload->data;
    std::memset(out, 0, n);
    out[1] = 0x01;  // encapsulation: CDR, little-endian
    const std::uint32_t with_nul = m->key_length + 1;
    std::memcpy(out + 4, &with_nul, 4);
    std::memcpy(out + 8, m->key, m->key_length);
    const std::size_t at = 8 + align4(with_nul);
    std::memcpy(out + at, &m->length, 4);
    std::memcpy(out + at + 4, m->data.get(), m->length);
    payload->length = static_cast<std::uint32_t>(at + 4 + m->length);
    payload->encapsulation = 1;  // CDR_LE
    return true;
  }
  bool deserialize(SerializedPayload_t* payload, void* data) override {
    auto* m = static_cast<Record*>(data);
    const auto* in = payload->data;
    if (payload->length < 12 || in[1] != 0x01) return false;
    std::uint32_t with_nul = 0;
    std::memcpy(&with_nul, in + 4, 4);
    if (with_nul == 0 || with_nul > kMaxRecordKey + 1) return false;
    const std::size_t at = 8 + align4(with_nul);
    if (payload->length < at + 4) return false;
    m->key_length = with_nul - 1;
    std::memcpy(m->key, in + 8, m->key_length);
    std::memcpy(&m->length, in + at, 4);
    if (m->length > capacity_ || payload->length < at + 4 + m->length) return false;
    std::memcpy(m->data.get(), in + at + 4, m->length);
    return true;
  }
  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    const auto* m = static_cast<const Record*>(data);
    return [m] { return static_cast<std::uint32_t>(max_size(m->key_length, m->length)); };
  }
  void* createData() override {
    auto* m = new Record();
    m->data = std::make_unique<std::byte[]>(std::max<std::size_t>(capacity_, 1));
    return m;
  }
  void deleteData(void* data) override { delete static_cast<Record*>(data); }
  /// The key's 16-byte hash: two FNV-1a over the key with different offsets (both sides of a
  /// topic are this type, so the instance of a key is the same everywhere).
  bool getKey(void* data, InstanceHandle_t* handle, bool) override {
    const auto* m = static_cast<const Record*>(data);
    std::uint64_t h[2] = {1469598103934665603ull, 7809847782465536322ull};
    for (auto& x : h) {
      for (std::uint32_t i = 0; i < m->key_length; ++i) {
        x = (x ^ static_cast<unsigned char>(m->key[i])) * 1099511628211ull;
      }
    }
    std::memcpy(handle->value, h, 16);
    return true;
  }
  bool is_bounded() const override { return true; }

 private:
  std::size_t capacity_;
};

eprosima::fastrtps::Duration_t duration(std::chrono::milliseconds ms) {
  return {static_cast<std::int32_t>(ms.count() / 1000),
          static_cast<std::uint32_t>((ms.count() % 1000) * 1'000'000)};
}

template <class Qos>
void common(Qos& q, std::chrono::milliseconds lease) {
  // Records are few and rare, and their capacity large (a placement holds a system file): one
  // sample preallocated, not Fast DDS's default 100 of the capacity each (100 MB for a 1 MB
  // topic). (Its dynamic memory policy was tried: a withdrawal then never reached the reader.)
  q.resource_limits().allocated_samples = 1;
  q.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  q.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  q.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
  q.history().depth = 1;
  q.data_sharing().off();
  q.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
  q.liveliness().lease_duration = duration(lease);
}

}  // namespace

fdds::TypeSupport record_type(std::size_t capacity) {
  return fdds::TypeSupport(new RecordType(capacity));
}

void record_qos(fdds::DataWriterQos& q, std::chrono::milliseconds lease) {
  common(q, lease);
  q.liveliness().announcement_period = duration(lease / 4);
  // A withdrawn key goes from the writer's history, so a late reader does not see it.
  q.writer_data_lifecycle().autodispose_unregistered_instances = true;
}

void record_qos(fdds::DataReaderQos& q, std::chrono::milliseconds lease) {
  common(q, lease);
}

DdsRecordWriter::DdsRecordWriter(fdds::DataWriter* w, fdds::TypeSupport& type, std::size_t capacity)
    : writer_(w), capacity_(capacity) {
  sample_.reset(static_cast<Record*>(type.create_data()));
}

bool DdsRecordWriter::set_key(std::string_view key) {
  if (key.empty() || key.size() > kMaxRecordKey) return false;
  sample_->key_length = static_cast<std::uint32_t>(key.size());
  std::memcpy(sample_->key, key.data(), key.size());
  return true;
}

bool DdsRecordWriter::publish(std::string_view key, std::span<const std::byte> bytes) {
  std::lock_guard lock(mutex_);
  if (bytes.size() > capacity_ || !set_key(key)) return false;
  sample_->length = static_cast<std::uint32_t>(bytes.size());
  std::memcpy(sample_->data.get(), bytes.data(), bytes.size());
  return writer_->write(sample_.get());
}

bool DdsRecordWriter::withdraw(std::string_view key) {
  std::lock_guard lock(mutex_);
  if (!set_key(key)) return false;
  sample_->length = 0;
  return writer_->unregister_instance(sample_.get(), fdds::HANDLE_NIL) == ReturnCode_t::RETCODE_OK;
}

int DdsRecordWriter::matched() const {
  fdds::PublicationMatchedStatus s;
  writer_->get_publication_matched_status(s);
  return s.current_count;
}

bool DdsRecordWriter::acknowledged(std::chrono::milliseconds timeout) {
  return writer_->wait_for_acknowledgments(duration(timeout)) == ReturnCode_t::RETCODE_OK;
}

RecordListener::RecordListener(fdds::TypeSupport& type, RecordHandler on_record)
    : on_record_(std::move(on_record)) {
  sample_.reset(static_cast<Record*>(type.create_data()));
}

std::uint64_t writer_id(const fdds::InstanceHandle_t& h) {
  std::uint64_t id = 1469598103934665603ull;  // FNV-1a over the 16 bytes (a GUID)
  for (std::size_t i = 0; i < 16; ++i) id = (id ^ h.value[i]) * 1099511628211ull;
  return id;
}

void RecordListener::on_data_available(fdds::DataReader* reader) {
  std::lock_guard lock(mutex_);
  fdds::SampleInfo info;
  while (reader->take_next_sample(sample_.get(), &info) == ReturnCode_t::RETCODE_OK) {
    const std::uint64_t writer = writer_id(info.publication_handle);
    if (info.valid_data) {
      Key& k = keys_[info.instance_handle];
      k.key.assign(sample_->key, sample_->key_length);
      if (std::find(k.writers.begin(), k.writers.end(), info.publication_handle) ==
          k.writers.end()) {
        k.writers.push_back(info.publication_handle);
      }
      on_record_(RecordView{k.key, std::span<const std::byte>(sample_->data.get(), sample_->length),
                            true, writer});
      continue;
    }
    // No data: the instance's state changed (disposed or unregistered by this writer).
    if (info.instance_state == fdds::ALIVE_INSTANCE_STATE) continue;
    auto it = keys_.find(info.instance_handle);
    if (it == keys_.end()) continue;  // a key this reader never had, or already gone
    auto& ws = it->second.writers;
    const auto w = std::find(ws.begin(), ws.end(), info.publication_handle);
    if (w == ws.end()) continue;
    ws.erase(w);
    const std::string key = it->second.key;
    if (ws.empty()) keys_.erase(it);
    on_record_(RecordView{key, {}, false, writer});
  }
}

void RecordListener::writer_gone(const fdds::InstanceHandle_t& writer) {
  std::lock_guard lock(mutex_);
  for (auto it = keys_.begin(); it != keys_.end();) {
    auto& ws = it->second.writers;
    const auto w = std::find(ws.begin(), ws.end(), writer);
    if (w == ws.end()) {
      ++it;
      continue;
    }
    ws.erase(w);
    const std::string key = it->second.key;
    it = ws.empty() ? keys_.erase(it) : std::next(it);
    on_record_(RecordView{key, {}, false, writer_id(writer)});
  }
}

void RecordListener::on_subscription_matched(fdds::DataReader*,
                                             const fdds::SubscriptionMatchedStatus& status) {
  matched_.store(status.current_count);
  if (status.current_count_change < 0) writer_gone(status.last_publication_handle);
}

void RecordListener::on_liveliness_changed(fdds::DataReader*,
                                           const fdds::LivelinessChangedStatus& status) {
  if (status.not_alive_count_change > 0) writer_gone(status.last_publication_handle);
}

}  // namespace jb::dds::detail
