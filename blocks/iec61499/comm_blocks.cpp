// PUBLISH_n / SUBSCRIBE_n and CLIENT_m_n / SERVER_m_n (4diac's net library). Blocks with the same
// ID meet on the process's CommBus: in one process the in-process bus, with devices in other
// processes a bus that carries the same messages over DDS (comm_bus.hpp). Each delivery is posted
// to the receiving block's resource as bytes, into a mailbox the block closes when it leaves, so
// no block reads another's memory and nothing reaches a block that has gone. A SUBSCRIBE over
// FORTE's IP layer has its socket's thread run a message there and then when the resource is
// idle (CLIENT and SERVER post theirs: a connection's INIT may run in their replies' burst).
#include <memory>
#include <optional>
#include <vector>

#include "fbdk_ip.hpp"
#include "fbdk_messages.hpp"
#include "jointblocks/common/log.hpp"
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/comm_bus.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

const DataType& wstring() {
  return *find_builtin_type("WSTRING");
}
const DataType& any() {
  return *find_builtin_type("ANY");
}

/// Common shape: QI/ID in, QO/STATUS out, INIT/INITO, and n generic data ports each way.
class CommBlock : public BasicBlock {
 public:
  In<bool> QI{*this, "QI"};
  In<std::string> ID{*this, "ID", wstring(), ""};
  Out<bool> QO{*this, "QO"};
  Out<std::string> STATUS{*this, "STATUS", wstring(), ""};

  /// An fbdk[].ip[...] or raw[].ip[...] ID names a port, not a device.
  bool talks_to_unnamed_devices() const override { return fbdk::is_ip_id(*ID); }

 protected:
  /// Its system's bus (INIT and later: the block is on a resource by then).
  CommBus& bus() const { return resource()->services().comm_bus(); }
  /// Empty if `m` fits the bus, else why not (the block's STATUS).
  /// Why SD_1..SD_n make no message: an input of no type, else a value too large to send.
  std::string unsendable() const {
    for (std::size_t i = 0; i < sd_.size(); ++i)
      if (!sd_[i]->value().type())
        return "SD_" + std::to_string(i + 1) + " has no type (connect it or give it a value)";
    return "a value too large to send";
  }
  std::string too_large(std::size_t size) const {
    if (size <= bus().max_message()) return {};
    return "a message of " + std::to_string(size) + " bytes, over the bus's " +
           std::to_string(bus().max_message());
  }
  void make_inputs(int n) {
    for (int i = 1; i <= n; ++i)
      sd_.push_back(std::make_unique<AnyIn>(*this, "SD_" + std::to_string(i), any()));
  }
  void make_outputs(int n) {
    for (int i = 1; i <= n; ++i)
      rd_.push_back(std::make_unique<AnyOut>(*this, "RD_" + std::to_string(i), any()));
  }
  std::vector<const InPort*> with_qi_and_sd() const {
    std::vector<const InPort*> w = {&QI};
    for (const auto& p : sd_) w.push_back(p.get());
    return w;
  }
  std::vector<const OutPort*> with_qo_status_rd() const {
    std::vector<const OutPort*> w = {&QO, &STATUS};
    for (const auto& p : rd_) w.push_back(p.get());
    return w;
  }
  /// SD_1..SD_n as a bus message.
  std::vector<std::byte> message() const {
    std::vector<Value> v;
    for (const auto& p : sd_) v.push_back(p->value());
    return encode_values(v);
  }
  /// Takes a message into RD_i; false (STATUS says why) if it does not fit.
  bool take(std::span<const std::byte> message) {
    std::vector<Value*> out;
    for (auto& p : rd_) out.push_back(&p->value());
    auto r = decode_values(message, out);
    if (!r) STATUS = r.error().message;
    return static_cast<bool>(r);
  }
  /// A mailbox on this block's resource; `receive` runs on its thread.
  std::shared_ptr<Mailbox> mailbox(Mailbox::Receive receive) {
    return std::make_shared<Mailbox>(*resource(), std::move(receive));
  }

  // ---- FORTE's IP layer: an ID fbdk[].ip[ADDR:PORT] or raw[].ip[ADDR:PORT] --------------------
  /// The ID names FORTE's IP layer: the block talks over sockets, not its system's bus.
  bool ip_id() const { return fbdk::is_ip_id(*ID); }
  /// At INIT: reads the ID and sizes the message buffer once. The STATUS if the ID or the ports
  /// (`sd`, `rd`: the sides that travel) cannot be used, else empty.
  std::string prepare_ip(bool sd, bool rd) {
    auto id = fbdk::parse_ip_id(*ID);
    if (!id) return id.error().message;
    ip_ = *id;
    std::vector<const DataType*> sd_types, rd_types;
    sd_values_.clear();
    rd_values_.clear();
    for (const auto& p : sd_) {
      sd_types.push_back(p->value().type());
      sd_values_.push_back(&p->value());
    }
    for (auto& p : rd_) {
      rd_types.push_back(p->value().type());
      rd_values_.push_back(&p->value());
    }
    if (sd) {
      if (auto e = fbdk::check_ports(sd_types, ip_->raw, "SD"); !e.empty()) return e;
    }
    if (rd) {
      if (auto e = fbdk::check_ports(rd_types, ip_->raw, "RD"); !e.empty()) return e;
      framer_ = fbdk::framer_for(rd_types, ip_->raw);
    }
    out_.assign(sd ? fbdk::message_capacity(sd_types, ip_->raw) : 0, std::byte{0});
    return {};
  }
  /// SD_1..SD_n into the buffer: the message, empty if a value does not fit.
  std::span<const std::byte> ip_message() {
    return std::span<const std::byte>(out_.data(),
                                      fbdk::encode_message(sd_values_, ip_->raw, out_));
  }
  /// A message of FORTE's IP layer into RD_i; false (STATUS says why) if it does not fit.
  bool take_ip(std::span<const std::byte> m) {
    auto r = fbdk::decode_message(m, rd_values_, ip_->raw);
    if (!r) STATUS = r.error().message;
    return static_cast<bool>(r);
  }
  const fbdk::FbdkNetwork& network() const {
    return resource()->services().get<fbdk::FbdkNetwork>();
  }
  /// INIT refused: QO FALSE, STATUS `why`, logged, INITO.
  void init_failed(EventOut& inito, const std::string& why) {
    QO = false;
    STATUS = why;
    log::warn(name() + ": " + why);
    inito();
  }
  std::optional<fbdk::IpId> ip_;
  fbdk::Framer framer_;
  std::vector<std::byte> out_;
  std::vector<const Value*> sd_values_;
  std::vector<Value*> rd_values_;

  /// INIT with an ID of a protocol this runtime does not speak (opc_ua[...], mqtt[...]...): QO
  /// FALSE and a STATUS that names it, so that nothing seems to communicate that does not.
  bool refuse_foreign_protocol(EventOut& inito) {
    if (!*QI || ip_id()) return false;
    const std::string p = unsupported_protocol(*ID);
    if (p.empty()) return false;
    QO = false;
    STATUS =
        "protocol '" + p + "' (ID " + *ID +
        ") is not supported by this runtime: an ID with no protocol or loc[...] runs on its "
        "own bus, fbdk[].ip[...] and raw[].ip[...] on FORTE's IP layer (docs/compatibility.md)";
    log::warn(name() + ": " + *STATUS);
    inito();
    return true;
  }

  std::vector<std::unique_ptr<AnyIn>> sd_;
  std::vector<std::unique_ptr<AnyOut>> rd_;
};

class Subscriber final : public CommBlock {
 public:
  // Events are made after the generic ports, so that their WITH lists can name them.
  explicit Subscriber(int n) {
    make_outputs(n);
    INIT = std::make_unique<EventIn>(*this, "INIT", std::vector<const InPort*>{&QI, &ID});
    RSP = std::make_unique<EventIn>(*this, "RSP", std::vector<const InPort*>{&QI});
    INITO = std::make_unique<EventOut>(*this, "INITO", std::vector<const OutPort*>{&QO, &STATUS});
    IND = std::make_unique<EventOut>(*this, "IND", with_qo_status_rd());
  }
  std::unique_ptr<EventIn> INIT, RSP;
  std::unique_ptr<EventOut> INITO, IND;
  ~Subscriber() override { leave(); }

 private:
  void on(const EventIn& e) override {
    if (&e != INIT.get()) return;  // RSP: nothing to acknowledge
    leave();
    if (refuse_foreign_protocol(*INITO)) return;
    if (*QI && ip_id()) {
      if (const std::string why = prepare_ip(false, true); !why.empty())
        return init_failed(*INITO, why);
      box_ = mailbox([this](std::span<const std::byte> m, std::uint64_t) {
        QO = take_ip(m);
        if (*QO) STATUS = "OK";
        (*IND)();
      });
      auto l = fbdk::UdpListener::open(*ip_, network(),
                                       [box = box_](std::span<const std::byte> m, std::uint64_t) {
                                         box->deliver_here_or_post(m);
                                       });
      if (!l) {
        leave();
        return init_failed(*INITO, l.error().message);
      }
      listener_ = std::move(*l);
    } else if (*QI) {
      box_ = mailbox([this](std::span<const std::byte> m, std::uint64_t) {
        QO = take(m);
        if (*QO) STATUS = "OK";
        (*IND)();
      });
      id_ = *ID;
      bus().subscribe(id_, box_);
    }
    QO = *QI;
    STATUS = *QI ? "OK" : "terminated";
    (*INITO)();
  }
  void on_stop() override { leave(); }
  void leave() {
    if (!box_) return;
    box_->close();
    if (listener_) {
      fbdk::UdpListener::retire(std::move(listener_));  // its thread joined, or left to end
    } else {
      bus().unsubscribe(id_, box_.get());
    }
    box_.reset();
  }
  std::shared_ptr<Mailbox> box_;
  std::string id_;
  std::unique_ptr<fbdk::UdpListener> listener_;
};

class Publisher final : public CommBlock {
 public:
  explicit Publisher(int n) {
    make_inputs(n);
    INIT = std::make_unique<EventIn>(*this, "INIT", std::vector<const InPort*>{&QI, &ID});
    REQ = std::make_unique<EventIn>(*this, "REQ", with_qi_and_sd());
    INITO = std::make_unique<EventOut>(*this, "INITO", std::vector<const OutPort*>{&QO, &STATUS});
    CNF = std::make_unique<EventOut>(*this, "CNF", std::vector<const OutPort*>{&QO, &STATUS});
  }
  std::unique_ptr<EventIn> INIT, REQ;
  std::unique_ptr<EventOut> INITO, CNF;

 private:
  void on(const EventIn& e) override {
    if (&e == INIT.get()) {
      sender_.reset();
      if (refuse_foreign_protocol(*INITO)) {
        ready_ = false;
        return;
      }
      if (*QI && ip_id()) {
        ready_ = false;
        if (const std::string why = prepare_ip(true, false); !why.empty())
          return init_failed(*INITO, why);
        auto s = fbdk::UdpSender::open(*ip_, network());
        if (!s) return init_failed(*INITO, s.error().message);
        sender_ = std::move(*s);
      }
      ready_ = *QI;
      publication_.reset();
      if (ready_ && !sender_) {
        prepare_bus();
        if (!publication_) {
          ready_ = false;
          return init_failed(*INITO, "the bus cannot publish ID " + *ID);
        }
      }
      QO = *QI;
      STATUS = *QI ? "OK" : "terminated";
      (*INITO)();
      return;
    }
    if (!ready_ || !*QI) {
      QO = false;
      STATUS = ready_ ? "QI is FALSE" : "not initialised";
      (*CNF)();
      return;
    }
    if (sender_) {
      // FORTE's IP layer: the buffer sized at INIT, one datagram; nothing allocated.
      const auto m = ip_message();
      QO = !m.empty() && sender_->send(m);
      STATUS = m.empty() ? "a value too large to send" : *QO ? "OK" : "the datagram was not sent";
      (*CNF)();
      return;
    }
    if (!publication_) {  // not reachable while ready_; a REQ must never find it null
      QO = false;
      STATUS = "not initialised";
      (*CNF)();
      return;
    }
    // The runtime's bus: the buffer and the way out found at INIT; nothing allocated here
    // unless an input of type ANY took another type since (the buffer is sized again).
    std::size_t n = encode_values_into(sd_values_, bus_out_);
    if (n == 0 && sd_types_changed()) {
      size_bus_buffer();
      n = encode_values_into(sd_values_, bus_out_);
    }
    if (n == 0 || n > bus().max_message()) {
      QO = false;
      STATUS = n == 0 ? unsendable() : too_large(n);
      (*CNF)();
      return;
    }
    publication_->send(std::span<const std::byte>(bus_out_.data(), n));
    QO = true;
    STATUS = "OK";
    (*CNF)();
  }
  /// At INIT, for the runtime's bus: SD_1..SD_n's values, a buffer for their largest message
  /// and the bus's way out for this ID.
  void prepare_bus() {
    sd_values_.clear();
    for (const auto& p : sd_) sd_values_.push_back(&p->value());
    size_bus_buffer();
    publication_ = bus().publication(*ID);
  }
  void size_bus_buffer() {
    sd_types_.clear();
    for (const Value* v : sd_values_) sd_types_.push_back(v->type());
    bus_out_.assign(values_capacity(sd_values_), std::byte{0});
  }
  bool sd_types_changed() const {
    if (sd_types_.size() != sd_values_.size()) return true;
    for (std::size_t i = 0; i < sd_values_.size(); ++i)
      if (sd_values_[i]->type() != sd_types_[i]) return true;
    return false;
  }
  void on_stop() override {
    // Events may still come after the stop (E_RESTART's STOP): a REQ then answers "not
    // initialised", as before INIT.
    ready_ = false;
    sender_.reset();
    publication_.reset();
  }
  bool ready_ = false;
  std::unique_ptr<fbdk::UdpSender> sender_;
  std::unique_ptr<Publication> publication_;
  std::vector<std::byte> bus_out_;
  std::vector<const DataType*> sd_types_;  ///< SD_i's types when bus_out_ was sized
};

/// SERVER_m_n (4diac's naming, as CLIENT_m_n): m SD inputs (the response), n RD outputs (what
/// a client sent); SERVER_n has n of each.
class Server final : public CommBlock {
 public:
  Server(int m, int n) {
    make_inputs(m);
    make_outputs(n);
    INIT = std::make_unique<EventIn>(*this, "INIT", std::vector<const InPort*>{&QI, &ID});
    RSP = std::make_unique<EventIn>(*this, "RSP", with_qi_and_sd());
    INITO = std::make_unique<EventOut>(*this, "INITO", std::vector<const OutPort*>{&QO, &STATUS});
    IND = std::make_unique<EventOut>(*this, "IND", with_qo_status_rd());
  }
  std::unique_ptr<EventIn> INIT, RSP;
  std::unique_ptr<EventOut> INITO, IND;
  ~Server() override { leave(); }

 private:
  void on(const EventIn& e) override {
    if (&e == INIT.get()) {
      leave();
      if (refuse_foreign_protocol(*INITO)) return;
      if (*QI && ip_id()) {
        if (const std::string why = prepare_ip(true, true); !why.empty())
          return init_failed(*INITO, why);
        auto box = mailbox([this](std::span<const std::byte> m, std::uint64_t connection) {
          pending_.push_back(connection);
          QO = take_ip(m);
          if (*QO) STATUS = "OK";
          (*IND)();
        });
        auto srv = fbdk::TcpServer::open(
            *ip_, framer_,
            [box](std::span<const std::byte> m, std::uint64_t c) { box->deliver(m, c); });
        if (!srv) {
          box->close();
          return init_failed(*INITO, srv.error().message);
        }
        box_ = std::move(box);
        tcp_ = std::move(*srv);
        QO = true;
        STATUS = "OK";
        (*INITO)();
        return;
      }
      bool joined = false;
      if (*QI) {
        auto box = mailbox([this](std::span<const std::byte> m, std::uint64_t token) {
          pending_.push_back(token);
          QO = take(m);
          if (*QO) STATUS = "OK";
          (*IND)();
        });
        joined = bus().serve(*ID, box);
        if (joined) {
          box_ = std::move(box);
          id_ = *ID;
        }
      }
      QO = *QI && joined;
      STATUS = !*QI ? "terminated" : joined ? "OK" : "another server has ID " + *ID;
      (*INITO)();
      return;
    }
    if (pending_.empty() || !*QI || !box_) return;  // a response with nobody waiting
    const std::uint64_t token = pending_.front();
    pending_.erase(pending_.begin());
    if (tcp_) {
      const auto m = ip_message();
      if (m.empty() || !tcp_->respond(token, m)) {
        QO = false;
        STATUS = m.empty() ? "a value too large to send" : "the client has gone";
      }
      return;
    }
    const std::vector<std::byte> m = message();
    if (const std::string over = m.empty() ? unsendable() : too_large(m.size()); !over.empty()) {
      // Not sent, and said so in QO and STATUS (RSP has no event of its own to answer with);
      // the client hears nothing, as of a server that does not answer.
      QO = false;
      STATUS = over;
      return;
    }
    bus().respond(id_, token, m);
  }
  void on_stop() override { leave(); }
  void leave() {
    if (!box_) return;
    box_->close();
    if (tcp_) {
      tcp_.reset();  // its thread is joined, its connections closed
    } else {
      bus().unserve(id_, box_.get());
    }
    box_.reset();
    pending_.clear();
  }
  std::shared_ptr<Mailbox> box_;
  std::string id_;
  std::vector<std::uint64_t> pending_;
  std::unique_ptr<fbdk::TcpServer> tcp_;
};

/// CLIENT_m_n: m SD inputs (the request), n RD outputs (the response); CLIENT_n has n of each.
class Client final : public CommBlock {
 public:
  Client(int m, int n) {
    make_inputs(m);
    make_outputs(n);
    INIT = std::make_unique<EventIn>(*this, "INIT", std::vector<const InPort*>{&QI, &ID});
    REQ = std::make_unique<EventIn>(*this, "REQ", with_qi_and_sd());
    INITO = std::make_unique<EventOut>(*this, "INITO", std::vector<const OutPort*>{&QO, &STATUS});
    CNF = std::make_unique<EventOut>(*this, "CNF", with_qo_status_rd());
  }
  std::unique_ptr<EventIn> INIT, REQ;
  std::unique_ptr<EventOut> INITO, CNF;
  ~Client() override { leave(); }

 private:
  void on(const EventIn& e) override {
    if (&e == INIT.get()) {
      leave();
      ready_ = false;
      if (refuse_foreign_protocol(*INITO)) return;
      if (*QI && ip_id()) {
        // FORTE's client connects at INIT: a server that is not there is QO FALSE now.
        if (const std::string why = prepare_ip(true, true); !why.empty())
          return init_failed(*INITO, why);
        box_ = mailbox([this](std::span<const std::byte> m, std::uint64_t) {
          QO = take_ip(m);
          if (*QO) STATUS = "OK";
          (*CNF)();
        });
        auto c = fbdk::TcpClient::open(
            *ip_, framer_,
            [box = box_](std::span<const std::byte> m, std::uint64_t) { box->deliver(m); });
        if (!c) {
          leave();
          return init_failed(*INITO, c.error().message);
        }
        tcp_ = std::move(*c);
        ready_ = true;
        QO = true;
        STATUS = "OK";
        (*INITO)();
        return;
      }
      ready_ = *QI;
      if (ready_) {
        bus().advertise_requests(*ID);
        box_ = mailbox([this](std::span<const std::byte> m, std::uint64_t) {
          QO = take(m);
          if (*QO) STATUS = "OK";
          (*CNF)();
        });
      }
      QO = *QI;
      STATUS = *QI ? "OK" : "terminated";
      (*INITO)();
      return;
    }
    if (tcp_ && *QI) {
      const auto m = ip_message();
      if (m.empty() || !tcp_->send(m)) {
        QO = false;
        STATUS = m.empty() ? "a value too large to send" : "the connection to the server is closed";
        (*CNF)();
      }
      return;
    }
    const std::vector<std::byte> m = ready_ && *QI ? message() : std::vector<std::byte>{};
    const std::string over =
        ready_ && *QI ? (m.empty() ? unsendable() : too_large(m.size())) : std::string();
    if (!ready_ || !*QI || !over.empty() || !bus().request(*ID, m, box_)) {
      QO = false;
      STATUS = !ready_ ? "not initialised" : !over.empty() ? over : "no server for ID " + *ID;
      (*CNF)();
    }
  }
  void on_stop() override { leave(); }
  void leave() {
    if (box_) box_->close();
    tcp_.reset();  // its thread is joined
    box_.reset();
    ready_ = false;
  }
  bool ready_ = false;
  std::shared_ptr<Mailbox> box_;
  std::unique_ptr<fbdk::TcpClient> tcp_;
};

template <class T>
std::unique_ptr<Block> make(T* b) {
  return std::unique_ptr<Block>(b);
}

}  // namespace

void register_local_comm_blocks(TypeRegistry& r) {
  r.add_generic(
      "PUBLISH", 1, [](std::span<const int> n) { return make(new Publisher(n[0])); },
      "publishes SD_1..SD_n to every SUBSCRIBE_n with the same ID");
  r.add_generic(
      "SUBSCRIBE", 1, [](std::span<const int> n) { return make(new Subscriber(n[0])); },
      "receives what PUBLISH_n with the same ID publishes");
  // CLIENT_n / SERVER_n are CLIENT_n_n / SERVER_n_n, as in the 4diac IDE's library.
  r.add_generic(
      "CLIENT", 1, [](std::span<const int> n) { return make(new Client(n[0], n[0])); },
      "CLIENT_n: sends n values to the SERVER with its ID, receives n");
  r.add_generic(
      "CLIENT", 2, [](std::span<const int> n) { return make(new Client(n[0], n[1])); },
      "CLIENT_m_n: sends m values to the SERVER with its ID, receives n");
  r.add_generic(
      "SERVER", 1, [](std::span<const int> n) { return make(new Server(n[0], n[0])); },
      "SERVER_n: receives n values from a CLIENT, responds with n");
  r.add_generic(
      "SERVER", 2, [](std::span<const int> n) { return make(new Server(n[0], n[1])); },
      "SERVER_m_n: responds with m values to a CLIENT that sent n");
}

}  // namespace jb::rt
