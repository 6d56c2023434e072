// A Transport in memory, for tests of the distribution without processes: every System of a
// test gets its own MemoryTransport on one shared MemoryNetwork. A message is handed to the
// receiving side on the sending thread, in order, with its channel's sequence number; a test can
// also inject messages of its own (a NaN, an old sequence) through `inject`.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "jointblocks/runtime/transport.hpp"

namespace jb::test {

class MemoryNetwork {
 public:
  using Key = std::pair<std::string, std::string>;  // from, to
  struct Route {
    rt::Transport::Receive receive;
    std::uint64_t sequence = 0;
    bool receiver = false;
    bool sender = false;
  };
  std::mutex mutex;
  std::map<Key, Route> routes;

  /// Delivers as if `from` had sent it (with the next sequence, or `sequence` if given).
  void inject(const std::string& from, const std::string& to, std::span<const std::byte> bytes,
              std::uint64_t cycle, std::uint64_t sequence = 0) {
    rt::Transport::Receive receive;
    std::uint64_t seq = 0;
    {
      std::lock_guard lock(mutex);
      Route& r = routes[{from, to}];
      seq = sequence != 0 ? sequence : ++r.sequence;
      receive = r.receive;
    }
    if (receive) receive(seq, cycle, bytes);
  }
};

class MemoryTransport final : public rt::Transport {
 public:
  explicit MemoryTransport(MemoryNetwork& net) : net_(net) {}

  class Out final : public Outbound {
   public:
    Out(MemoryNetwork& net, std::string from, std::string to)
        : net_(net), from_(std::move(from)), to_(std::move(to)) {}
    bool send(std::span<const std::byte> m, std::uint64_t cycle) override {
      net_.inject(from_, to_, m, cycle);
      return true;
    }
    int matched() const override {
      std::lock_guard lock(net_.mutex);
      auto it = net_.routes.find({from_, to_});
      return it != net_.routes.end() && it->second.receiver ? 1 : 0;
    }

   private:
    MemoryNetwork& net_;
    std::string from_, to_;
  };

  Result<Outbound*> outbound(const std::string& from, const std::string& to, std::size_t) override {
    {
      std::lock_guard lock(net_.mutex);
      net_.routes[{from, to}].sender = true;
    }
    outs_.push_back(std::make_unique<Out>(net_, from, to));
    return outs_.back().get();
  }
  class In final : public Inbound {
   public:
    In(MemoryNetwork& net, MemoryNetwork::Key key) : net_(net), key_(std::move(key)) {}
    int matched() const override {
      std::lock_guard lock(net_.mutex);
      auto it = net_.routes.find(key_);
      return it != net_.routes.end() && it->second.sender ? 1 : 0;
    }

   private:
    MemoryNetwork& net_;
    MemoryNetwork::Key key_;
  };

  Result<Inbound*> inbound(const std::string& from, const std::string& to, std::size_t,
                           Receive on_message) override {
    {
      std::lock_guard lock(net_.mutex);
      auto& r = net_.routes[{from, to}];
      r.receive = std::move(on_message);
      r.receiver = true;
    }
    ins_.push_back(std::make_unique<In>(net_, MemoryNetwork::Key{from, to}));
    return ins_.back().get();
  }

  // Named topics: the route ("topic:" + name, "") with any number of writers.
  Result<Outbound*> topic_writer(const std::string& name, std::size_t c) override {
    return outbound("topic:" + name, "", c);
  }
  Result<Inbound*> topic_reader(const std::string& name, std::size_t c,
                                Receive on_message) override {
    return inbound("topic:" + name, "", c, std::move(on_message));
  }

 private:
  MemoryNetwork& net_;
  std::vector<std::unique_ptr<Out>> outs_;
  std::vector<std::unique_ptr<In>> ins_;
};

}  // namespace jb::test
