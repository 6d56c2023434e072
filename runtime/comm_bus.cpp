#include "jointblocks/runtime/comm_bus.hpp"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <map>
#include <mutex>

#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/wire_format.hpp"

namespace jb::rt {

Mailbox::Mailbox(Resource& owner, Receive receive) : owner_(owner), receive_(std::move(receive)) {}

void Mailbox::deliver(std::span<const std::byte> message, std::uint64_t token) {
  // The closure keeps the mailbox alive; the owner's thread checks it is still open.
  owner_.post([self = shared_from_this(),
               copy = std::vector<std::byte>(message.begin(), message.end()), token] {
    if (self->open_.load(std::memory_order_acquire)) self->receive_(copy, token);
  });
}

void Mailbox::deliver_here_or_post(std::span<const std::byte> message, std::uint64_t token) {
  if (!owner_.try_hold_here()) return deliver(message, token);
  owner_.run_held([&] {
    if (open_.load(std::memory_order_acquire)) receive_(message, token);
  });
  owner_.end_hold();
}

void LocalCommBus::subscribe(const std::string& id, std::shared_ptr<Mailbox> box) {
  std::lock_guard lock(mutex_);
  subscribers_.emplace(id, std::move(box));
  subscribed_.store(subscribers_.size(), std::memory_order_release);
}

void LocalCommBus::unsubscribe(const std::string& id, const Mailbox* box) {
  std::lock_guard lock(mutex_);
  auto range = subscribers_.equal_range(id);
  for (auto it = range.first; it != range.second; ++it) {
    if (it->second.get() == box) {
      subscribers_.erase(it);
      subscribed_.store(subscribers_.size(), std::memory_order_release);
      return;
    }
  }
}

void LocalCommBus::publish(const std::string& id, std::span<const std::byte> message) {
  deliver_published(id, message);
}

void LocalCommBus::deliver_published(const std::string& id, std::span<const std::byte> message) {
  if (subscribed_.load(std::memory_order_acquire) == 0) return;
  std::lock_guard lock(mutex_);
  auto range = subscribers_.equal_range(id);
  for (auto it = range.first; it != range.second; ++it) it->second->deliver(message);
}

bool LocalCommBus::serve(const std::string& id, std::shared_ptr<Mailbox> requests) {
  std::lock_guard lock(mutex_);
  return servers_.emplace(id, std::move(requests)).second;
}

void LocalCommBus::unserve(const std::string& id, const Mailbox* requests) {
  std::lock_guard lock(mutex_);
  auto it = servers_.find(id);
  if (it != servers_.end() && it->second.get() == requests) servers_.erase(it);
}

bool LocalCommBus::serves(const std::string& id) {
  std::lock_guard lock(mutex_);
  return servers_.count(id) > 0;
}

std::uint64_t LocalCommBus::await_reply(std::shared_ptr<Mailbox> replies) {
  std::lock_guard lock(mutex_);
  const std::uint64_t token = ++next_token_;
  pending_[token] = std::move(replies);
  return token;
}

bool LocalCommBus::deliver_request(const std::string& id, std::span<const std::byte> message,
                                   std::uint64_t token) {
  std::lock_guard lock(mutex_);
  auto it = servers_.find(id);
  if (it == servers_.end()) return false;
  it->second->deliver(message, token);
  return true;
}

bool LocalCommBus::request(const std::string& id, std::span<const std::byte> message,
                           std::shared_ptr<Mailbox> replies) {
  if (!serves(id)) return false;
  return deliver_request(id, message, await_reply(std::move(replies)));
}

void LocalCommBus::respond(const std::string&, std::uint64_t token,
                           std::span<const std::byte> message) {
  std::shared_ptr<Mailbox> to;
  {
    std::lock_guard lock(mutex_);
    auto it = pending_.find(token);
    if (it == pending_.end()) return;
    to = std::move(it->second);
    pending_.erase(it);
  }
  to->deliver(message);
}

namespace {
/// A bus with nothing prepared per ID: each message goes through publish(id, ...).
class PublishById final : public Publication {
 public:
  PublishById(CommBus& bus, std::string id) : bus_(bus), id_(std::move(id)) {}
  void send(std::span<const std::byte> message) override { bus_.publish(id_, message); }

 private:
  CommBus& bus_;
  const std::string id_;
};
}  // namespace

std::unique_ptr<Publication> CommBus::publication(const std::string& id) {
  return std::make_unique<PublishById>(*this, id);
}

std::size_t values_capacity(std::span<const Value* const> values) {
  std::size_t n = 0;
  for (const Value* v : values)
    if (v->type()) n += 1 + v->type()->name().size() + wire_capacity(*v->type());
  return std::max<std::size_t>(n, 1);
}

std::size_t encode_values_into(std::span<const Value* const> values, std::span<std::byte> out) {
  std::size_t at = 0;
  for (const Value* v : values) {
    if (!v->type()) return 0;  // an input of no type yet (ANY, not set)
    const std::string& name = v->type()->name();
    if (name.size() > 255 || at + 1 + name.size() > out.size()) return 0;
    out[at++] = static_cast<std::byte>(name.size());
    for (char c : name) out[at++] = static_cast<std::byte>(c);
    const std::size_t n = encode_value(*v->type(), v->data(), out.subspan(at));
    if (n == 0) return 0;
    at += n;
  }
  if (at == 0) {  // no values: a message all the same
    if (out.empty()) return 0;
    out[at++] = std::byte{0xff};
  }
  return at;
}

std::vector<std::byte> encode_values(std::span<const Value> values) {
  std::vector<const Value*> each;
  for (const Value& v : values) each.push_back(&v);
  std::vector<std::byte> out(values_capacity(each));
  out.resize(encode_values_into(each, out));
  return out;
}

Result<bool> decode_values(std::span<const std::byte> message, std::span<Value*> out) {
  if (out.empty()) return true;
  std::size_t at = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const std::string port = "RD_" + std::to_string(i + 1);
    if (at >= message.size())
      return Error{"received " + std::to_string(i) + " values for " + std::to_string(out.size()) +
                   " outputs"};
    const auto len = std::to_integer<std::size_t>(message[at]);
    if (at + 1 + len > message.size()) return Error{"a message that ends early"};
    const std::string name(reinterpret_cast<const char*>(message.data() + at + 1), len);
    at += 1 + len;
    Value& v = *out[i];
    if (v.empty()) return Error{port + " is untyped, received " + name};
    if (v.type()->name() != name)
      return Error{port + " is " + v.type()->name() + ", received " + name};
    const Decoded d = decode_value(*v.type(), message.subspan(at), v.data());
    if (d.error != DecodeError::None) return Error{port + ": a value it cannot read"};
    at += d.used;
  }
  if (at != message.size())
    return Error{"received more values than the " + std::to_string(out.size()) + " outputs"};
  return true;
}

std::string unsupported_protocol(std::string_view id) {
  // FORTE's IP layer is spoken (the standard blocks' fbdk_ip).
  if (id.starts_with("fbdk[].ip[") || id.starts_with("raw[].ip[")) return {};
  std::size_t k = 0;
  while (k < id.size() && (std::isalnum(static_cast<unsigned char>(id[k])) || id[k] == '_')) ++k;
  if (k == 0 || k >= id.size() || id[k] != '[') return {};
  std::string protocol(id.substr(0, k));
  for (char& c : protocol) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return protocol == "loc" ? std::string() : protocol;
}

}  // namespace jb::rt
