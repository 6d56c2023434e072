// FORTE's PUBL_n and SUBL_n (4diac's net library): publish and subscribe within one process, with
// no QI, QO or STATUS, as FORTE's local communication layer has them. They meet on the
// in-process bus by ID (its system's local bus: never Fast DDS, even where PUBLISH_n would), each
// delivery posted to the subscriber's resource as bytes, as PUBLISH_n's are.
#include <memory>
#include <span>
#include <vector>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/comm_bus.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/system_services.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

const DataType& any() {
  return *find_builtin_type("ANY");
}

class LocalPublisher final : public BasicBlock {
 public:
  explicit LocalPublisher(int n) {
    std::vector<const InPort*> with;
    for (int i = 1; i <= n; ++i) {
      sd_.push_back(std::make_unique<AnyIn>(*this, "SD_" + std::to_string(i), any()));
      with.push_back(sd_.back().get());
    }
    INIT = std::make_unique<EventIn>(*this, "INIT", std::vector<const InPort*>{&ID});
    REQ = std::make_unique<EventIn>(*this, "REQ", with);
    INITO = std::make_unique<EventOut>(*this, "INITO");
    CNF = std::make_unique<EventOut>(*this, "CNF");
  }
  In<std::string> ID{*this, "ID", *find_builtin_type("WSTRING"), ""};
  std::unique_ptr<EventIn> INIT, REQ;
  std::unique_ptr<EventOut> INITO, CNF;

 private:
  void on(const EventIn& e) override {
    if (&e == INIT.get()) {
      id_ = *ID;
      (*INITO)();
      return;
    }
    std::vector<Value> v;
    for (const auto& p : sd_) v.push_back(p->value());
    if (!id_.empty()) resource()->services().local_comm_bus().publish(id_, encode_values(v));
    (*CNF)();
  }
  std::vector<std::unique_ptr<AnyIn>> sd_;
  std::string id_;
};

class LocalSubscriber final : public BasicBlock {
 public:
  explicit LocalSubscriber(int n) {
    std::vector<const OutPort*> with;
    for (int i = 1; i <= n; ++i) {
      rd_.push_back(std::make_unique<AnyOut>(*this, "RD_" + std::to_string(i), any()));
      with.push_back(rd_.back().get());
    }
    INIT = std::make_unique<EventIn>(*this, "INIT", std::vector<const InPort*>{&ID});
    INITO = std::make_unique<EventOut>(*this, "INITO");
    IND = std::make_unique<EventOut>(*this, "IND", with);
  }
  ~LocalSubscriber() override { leave(); }
  In<std::string> ID{*this, "ID", *find_builtin_type("WSTRING"), ""};
  std::unique_ptr<EventIn> INIT;
  std::unique_ptr<EventOut> INITO, IND;

 private:
  void on(const EventIn&) override {
    leave();
    id_ = *ID;
    box_ =
        std::make_shared<Mailbox>(*resource(), [this](std::span<const std::byte> m, std::uint64_t) {
          std::vector<Value*> out;
          for (auto& p : rd_) out.push_back(&p->value());
          if (decode_values(m, out)) (*IND)();  // one that does not fit its outputs is not shown
        });
    resource()->services().local_comm_bus().subscribe(id_, box_);
    (*INITO)();
  }
  void on_stop() override { leave(); }
  void leave() {
    if (!box_) return;
    box_->close();
    resource()->services().local_comm_bus().unsubscribe(id_, box_.get());
    box_.reset();
  }
  std::vector<std::unique_ptr<AnyOut>> rd_;
  std::shared_ptr<Mailbox> box_;
  std::string id_;
};

}  // namespace

void register_local_publish_subscribe(TypeRegistry& r) {
  r.add_generic(
      "PUBL", 1,
      [](std::span<const int> n) -> std::unique_ptr<Block> {
        return std::make_unique<LocalPublisher>(n[0]);
      },
      "publishes SD_1..SD_n to the SUBL_n of its ID in this process");
  r.add_generic(
      "SUBL", 1,
      [](std::span<const int> n) -> std::unique_ptr<Block> {
        return std::make_unique<LocalSubscriber>(n[0]);
      },
      "receives the PUBL_n of its ID in this process as RD_1..RD_n");
}

}  // namespace jb::rt
