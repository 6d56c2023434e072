#include "jointblocks/dds/dds_transport.hpp"

namespace jb::dds {

class DdsTransport::Out final : public Outbound {
 public:
  explicit Out(Writer* w) : writer_(w) {}
  bool send(std::span<const std::byte> message, std::uint64_t cycle) override {
    return writer_->write(message, cycle);
  }
  int matched() const override { return writer_->matched(); }

 private:
  Writer* writer_;
};

class DdsTransport::In final : public Inbound {
 public:
  explicit In(Reader* r) : reader_(r) {}
  int matched() const override { return reader_->matched(); }

 private:
  Reader* reader_;
};

DdsTransport::DdsTransport(Participant& participant, std::string system)
    : participant_(participant), system_(std::move(system)) {}
DdsTransport::~DdsTransport() = default;

bool DdsTransport::receives_on_own_thread() const {
  return participant_.options().interfaces.empty();
}

Result<rt::Transport::Outbound*> DdsTransport::outbound(const std::string& from,
                                                        const std::string& to,
                                                        std::size_t capacity) {
  return topic_writer(from + "/" + to, capacity);
}

Result<rt::Transport::Inbound*> DdsTransport::inbound(const std::string& from,
                                                      const std::string& to, std::size_t capacity,
                                                      Receive on_message) {
  return topic_reader(from + "/" + to, capacity, std::move(on_message));
}

Result<rt::Transport::Outbound*> DdsTransport::topic_writer(const std::string& name,
                                                            std::size_t capacity) {
  auto w = participant_.writer(topic_name(system_, name), capacity);
  if (!w) return w.error();
  outs_.push_back(std::make_unique<Out>(*w));
  return outs_.back().get();
}

Result<rt::Transport::Inbound*> DdsTransport::topic_reader(const std::string& name,
                                                           std::size_t capacity,
                                                           Receive on_message) {
  // No lease on channels (participant.hpp): a dead peer is the presence topic's to see.
  auto r = participant_.reader(
      topic_name(system_, name), capacity,
      [fn = std::move(on_message)](const MessageView& m) { fn(m.sequence, m.cycle, m.bytes); });
  if (!r) return r.error();
  ins_.push_back(std::make_unique<In>(*r));
  return ins_.back().get();
}

}  // namespace jb::dds
