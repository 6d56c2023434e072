// PUBLISH_n / SUBSCRIBE_n and CLIENT_m_n / SERVER_m_n (4diac's net library), carried inside this
// process: blocks with the same ID meet on an in-process bus, whatever device or resource they
// are in. (Between processes the same blocks will ride the DDS transport.) Each delivery is
// posted to the receiving block's resource as values: no block reads another's memory.
#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "jointblocks/runtime/basic_block.hpp"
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

 protected:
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
  std::vector<Value> snapshot() const {
    std::vector<Value> v;
    for (const auto& p : sd_) v.push_back(p->value());
    return v;
  }
  /// Takes received values into RD_i; false (STATUS says why) if they do not fit.
  bool take(const std::vector<Value>& values) {
    if (values.size() != rd_.size()) {
      STATUS = "received " + std::to_string(values.size()) + " values for " +
               std::to_string(rd_.size()) + " outputs";
      return false;
    }
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (rd_[i]->value().empty() || rd_[i]->value().type() != values[i].type()) {
        STATUS = "RD_" + std::to_string(i + 1) + " is " +
                 (rd_[i]->value().empty() ? "untyped" : rd_[i]->value().type()->name()) +
                 ", received " + (values[i].empty() ? "nothing" : values[i].type()->name());
        return false;
      }
      rd_[i]->value() = values[i];
    }
    return true;
  }

  std::vector<std::unique_ptr<AnyIn>> sd_;
  std::vector<std::unique_ptr<AnyOut>> rd_;
};

class Subscriber;
class Server;

/// Where the blocks of one process find each other, by ID.
struct LocalBus {
  std::mutex mutex;
  std::multimap<std::string, Subscriber*> subscribers;
  std::map<std::string, Server*> servers;
  static LocalBus& get() {
    static LocalBus b;
    return b;
  }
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

  /// On this block's resource thread.
  void receive(const std::vector<Value>& values) {
    if (!joined_) return;
    QO = take(values);
    if (*QO) STATUS = "OK";
    (*IND)();
  }

 private:
  void on(const EventIn& e) override {
    if (&e == INIT.get()) {
      leave();
      if (*QI) {
        std::lock_guard lock(LocalBus::get().mutex);
        LocalBus::get().subscribers.emplace(*ID, this);
        joined_id_ = *ID;
        joined_ = true;
      }
      QO = *QI;
      STATUS = *QI ? "OK" : "terminated";
      (*INITO)();
    }
  }
  void on_stop() override { leave(); }
  void leave() {
    if (!joined_) return;
    std::lock_guard lock(LocalBus::get().mutex);
    auto range = LocalBus::get().subscribers.equal_range(joined_id_);
    for (auto it = range.first; it != range.second; ++it) {
      if (it->second == this) {
        LocalBus::get().subscribers.erase(it);
        break;
      }
    }
    joined_ = false;
  }
  bool joined_ = false;
  std::string joined_id_;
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
      ready_ = *QI;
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
    const std::vector<Value> values = snapshot();
    {
      std::lock_guard lock(LocalBus::get().mutex);
      auto range = LocalBus::get().subscribers.equal_range(*ID);
      for (auto it = range.first; it != range.second; ++it) {
        Subscriber* s = it->second;
        s->resource()->post([s, values] { s->receive(values); });
      }
    }
    QO = true;
    STATUS = "OK";
    (*CNF)();
  }
  bool ready_ = false;
};

class Client;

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

  void request(Client* from, const std::vector<Value>& values) {
    pending_.push_back(from);
    QO = take(values);
    if (*QO) STATUS = "OK";
    (*IND)();
  }

 private:
  void on(const EventIn& e) override;
  void on_stop() override { leave(); }
  void leave() {
    if (!joined_) return;
    std::lock_guard lock(LocalBus::get().mutex);
    auto it = LocalBus::get().servers.find(joined_id_);
    if (it != LocalBus::get().servers.end() && it->second == this)
      LocalBus::get().servers.erase(it);
    joined_ = false;
  }
  bool joined_ = false;
  std::string joined_id_;
  std::vector<Client*> pending_;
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

  void response(const std::vector<Value>& values) {
    QO = take(values);
    if (*QO) STATUS = "OK";
    (*CNF)();
  }

 private:
  void on(const EventIn& e) override {
    if (&e == INIT.get()) {
      ready_ = *QI;
      QO = *QI;
      STATUS = *QI ? "OK" : "terminated";
      (*INITO)();
      return;
    }
    Server* server = nullptr;
    if (ready_ && *QI) {
      std::lock_guard lock(LocalBus::get().mutex);
      auto it = LocalBus::get().servers.find(*ID);
      if (it != LocalBus::get().servers.end()) server = it->second;
    }
    if (!server) {
      QO = false;
      STATUS = ready_ ? "no server for ID " + *ID : "not initialised";
      (*CNF)();
      return;
    }
    const std::vector<Value> values = snapshot();
    server->resource()->post([server, self = this, values] { server->request(self, values); });
  }
  bool ready_ = false;
};

void Server::on(const EventIn& e) {
  if (&e == INIT.get()) {
    leave();
    if (*QI) {
      std::lock_guard lock(LocalBus::get().mutex);
      auto [it, fresh] = LocalBus::get().servers.emplace(*ID, this);
      joined_ = fresh;
      if (fresh) joined_id_ = *ID;
    }
    QO = *QI && joined_;
    STATUS = !*QI ? "terminated" : joined_ ? "OK" : "another server has ID " + *ID;
    (*INITO)();
    return;
  }
  if (pending_.empty() || !*QI) return;  // a response with nobody waiting
  Client* c = pending_.front();
  pending_.erase(pending_.begin());
  const std::vector<Value> values = snapshot();
  c->resource()->post([c, values] { c->response(values); });
}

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
