#include "jointblocks/dds/dds_comm_bus.hpp"

#include <array>
#include <cstring>
#include <random>
#include <vector>

#include "jointblocks/common/log.hpp"

namespace jb::dds {

namespace {
/// Tokens for requests from other processes: apart from the in-process bus's own.
constexpr std::uint64_t kRemoteToken = std::uint64_t{1} << 63;
constexpr std::size_t kHeader = 16;  // origin, token

std::uint64_t read64(const std::byte* p) {
  std::uint64_t v = 0;
  std::memcpy(&v, p, 8);
  return v;
}
}  // namespace

DdsCommBus::DdsCommBus(Participant& participant, std::string system)
    : participant_(participant), system_(std::move(system)) {
  std::random_device rd;
  me_ = (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^ 0x9e3779b97f4a7c15ULL;
}

Writer* DdsCommBus::writer(const std::string& what) {
  std::lock_guard lock(mutex_);
  if (auto it = writers_.find(what); it != writers_.end()) return it->second;
  auto w = participant_.writer(topic_name(system_, what), kHeader + kCapacity);
  if (!w) {
    log::error(w.error().message);
    return nullptr;
  }
  return writers_[what] = *w;
}

void DdsCommBus::reader(const std::string& what, MessageHandler handler) {
  {
    std::lock_guard lock(mutex_);
    if (readers_.count(what)) return;
    readers_[what] = true;
  }
  if (auto r =
          participant_.reader(topic_name(system_, what), kHeader + kCapacity, std::move(handler));
      !r)
    log::error(r.error().message);
}

void DdsCommBus::send(Writer* w, std::uint64_t origin, std::uint64_t token,
                      std::span<const std::byte> m) {
  // The blocks refuse a message over max_message() before it gets here (STATUS); the header
  // and the message go out of a buffer on the stack: no allocation per message.
  if (!w || m.size() > kCapacity) return;
  std::array<std::byte, kHeader + kCapacity> buf;
  std::memcpy(buf.data(), &origin, 8);
  std::memcpy(buf.data() + 8, &token, 8);
  std::memcpy(buf.data() + kHeader, m.data(), m.size());
  w->write(std::span<const std::byte>(buf.data(), kHeader + m.size()), 0);
}

/// A PUBLISH of one ID: its subscribers in this process, then its DDS writer, found at INIT.
class DdsCommBus::DdsPublication final : public rt::Publication {
 public:
  DdsPublication(DdsCommBus& bus, std::string id, Writer* writer)
      : bus_(bus), id_(std::move(id)), writer_(writer) {}
  void send(std::span<const std::byte> message) override {
    bus_.deliver_published(id_, message);
    bus_.send(writer_, bus_.me_, 0, message);
  }

 private:
  DdsCommBus& bus_;
  const std::string id_;
  Writer* const writer_;
};

std::unique_ptr<rt::Publication> DdsCommBus::publication(const std::string& id) {
  Writer* w = writer("pub/" + id);
  if (!w) return nullptr;  // the reason is logged; the PUBLISH's INIT fails
  return std::make_unique<DdsPublication>(*this, id, w);
}

void DdsCommBus::subscribe(const std::string& id, std::shared_ptr<rt::Mailbox> box) {
  LocalCommBus::subscribe(id, std::move(box));
  reader("pub/" + id, [this, id](const MessageView& m) {
    if (m.bytes.size() < kHeader || read64(m.bytes.data()) == me_) return;  // our own, back
    deliver_published(id, m.bytes.subspan(kHeader));
  });
}

void DdsCommBus::publish(const std::string& id, std::span<const std::byte> message) {
  LocalCommBus::publish(id, message);
  send(writer("pub/" + id), me_, 0, message);
}

bool DdsCommBus::serve(const std::string& id, std::shared_ptr<rt::Mailbox> requests) {
  if (!LocalCommBus::serve(id, std::move(requests))) return false;
  writer("rsp/" + id);
  reader("req/" + id, [this, id](const MessageView& m) {
    if (m.bytes.size() < kHeader) return;
    std::uint64_t token = 0;
    {
      std::lock_guard lock(mutex_);
      token = kRemoteToken | ++next_remote_;
      remote_requests_[token] = {read64(m.bytes.data()), read64(m.bytes.data() + 8)};
    }
    deliver_request(id, m.bytes.subspan(kHeader), token);
  });
  return true;
}

void DdsCommBus::advertise_requests(const std::string& id) {
  writer("req/" + id);
  reader("rsp/" + id, [this, id](const MessageView& m) {
    if (m.bytes.size() < kHeader || read64(m.bytes.data()) != me_) return;  // another's answer
    LocalCommBus::respond(id, read64(m.bytes.data() + 8), m.bytes.subspan(kHeader));
  });
}

bool DdsCommBus::request(const std::string& id, std::span<const std::byte> message,
                         std::shared_ptr<rt::Mailbox> replies) {
  if (serves(id)) return LocalCommBus::request(id, message, std::move(replies));
  advertise_requests(id);
  Writer* w = writer("req/" + id);
  if (!w || w->matched() == 0) return false;  // no server anywhere (yet)
  send(w, me_, await_reply(std::move(replies)), message);
  return true;
}

void DdsCommBus::respond(const std::string& id, std::uint64_t token,
                         std::span<const std::byte> message) {
  if ((token & kRemoteToken) == 0) {
    LocalCommBus::respond(id, token, message);
    return;
  }
  std::pair<std::uint64_t, std::uint64_t> to;
  {
    std::lock_guard lock(mutex_);
    auto it = remote_requests_.find(token);
    if (it == remote_requests_.end()) return;
    to = it->second;
    remote_requests_.erase(it);
  }
  send(writer("rsp/" + id), to.first, to.second, message);
}

}  // namespace jb::dds
