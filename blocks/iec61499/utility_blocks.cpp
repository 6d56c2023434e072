// 4diac's utils library blocks that FORTE implements in C++ (src/modules/utils/), with its
// semantics: GET_AT_INDEX and SET_AT_INDEX (an array's element, counted from 0 whatever the
// array's lower bound, QO FALSE out of range or for another element type), GET_STRUCT_VALUE and
// SET_STRUCT_VALUE (a member by name, "a.b" into nested structs), F_SEL_E_n (the event REQk
// selects INk) and F_MUX_m_n (m groups of n inputs, one event each: QO and STATUS "OK", or FALSE
// and "Datatype ERROR"). Their data ports are generic: they take the types of their connections.
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

const DataType& any() {
  return *find_builtin_type("ANY");
}

/// Element `i` (from 0) of an array value; null if `a` is no array or `i` is past its end.
const void* element_of(const Value& a, std::size_t i) {
  const DataType* t = a.type();
  if (!t || t->kind() != TypeKind::Array || i >= static_cast<std::size_t>(t->length()))
    return nullptr;
  return static_cast<const char*>(a.data()) + i * t->element()->size();
}
void* element_of(Value& a, std::size_t i) {
  return const_cast<void*>(element_of(static_cast<const Value&>(a), i));
}

class GET_AT_INDEX final : public Basic<GET_AT_INDEX> {
 public:
  AnyIn IN_ARRAY{*this, "IN_ARRAY", any()};
  In<std::uint16_t> INDEX{*this, "INDEX"};
  EventIn REQ{*this, "REQ", {&IN_ARRAY, &INDEX}};
  Out<bool> QO{*this, "QO"};
  AnyOut OUT{*this, "OUT", any()};
  EventOut CNF{*this, "CNF", {&QO, &OUT}};
  void on(const EventIn&) override {
    const Value& a = IN_ARRAY.value();
    Value& out = OUT.value();
    const void* e = element_of(a, *INDEX);
    const bool ok = e && !out.empty() && a.type()->element() == out.type();
    if (ok) out.type()->copy(out.data(), e);
    QO = ok;
    CNF();
  }
};

class SET_AT_INDEX final : public Basic<SET_AT_INDEX> {
 public:
  AnyIn IN_ARRAY{*this, "IN_ARRAY", any()};
  In<std::uint16_t> INDEX{*this, "INDEX"};
  AnyIn VALUE{*this, "VALUE", any()};
  EventIn REQ{*this, "REQ", {&IN_ARRAY, &INDEX, &VALUE}};
  Out<bool> QO{*this, "QO"};
  AnyOut OUT_ARRAY{*this, "OUT_ARRAY", any()};
  EventOut CNF{*this, "CNF", {&QO, &OUT_ARRAY}};
  SET_AT_INDEX() { same_type({&IN_ARRAY}, {&OUT_ARRAY}); }
  void on(const EventIn&) override {
    Value& out = OUT_ARRAY.value();
    const Value& v = VALUE.value();
    bool ok = false;
    if (!out.empty() && out.type() == IN_ARRAY.value().type()) {
      out = IN_ARRAY.value();
      void* e = element_of(out, *INDEX);
      ok = e && !v.empty() && out.type()->element() == v.type();
      if (ok) v.type()->copy(e, v.data());
    }
    QO = ok;
    CNF();
  }
};

/// The member `path` ("a" or "a.b") of a struct value, and its type; null if there is none.
void* member_of(const DataType& t, void* p, std::string_view path, const DataType** type) {
  // (Written once for both: the const caller casts its own pointer back.)
  const auto dot = path.find('.');
  const std::string_view head = path.substr(0, dot);
  if (t.kind() != TypeKind::Struct) return nullptr;
  for (const auto& f : t.fields()) {
    if (f.name != head) continue;
    void* at = static_cast<char*>(p) + f.offset;
    if (dot == std::string_view::npos) {
      *type = f.type;
      return at;
    }
    return member_of(*f.type, at, path.substr(dot + 1), type);
  }
  return nullptr;
}

class GET_STRUCT_VALUE final : public Basic<GET_STRUCT_VALUE> {
 public:
  AnyIn in_struct{*this, "in_struct", any()};
  In<std::string> member{*this, "member"};
  EventIn REQ{*this, "REQ", {&member, &in_struct}};
  Out<bool> QO{*this, "QO"};
  AnyOut output{*this, "output", any()};
  EventOut CNF{*this, "CNF", {&QO, &output}};
  void on(const EventIn&) override {
    const Value& s = in_struct.value();
    Value& out = output.value();
    const DataType* mt = nullptr;
    const void* m =
        s.empty() ? nullptr : member_of(*s.type(), const_cast<void*>(s.data()), *member, &mt);
    const bool ok = m && !out.empty() && mt == out.type();
    if (ok) out.type()->copy(out.data(), m);
    QO = ok;
    CNF();
  }
};

class SET_STRUCT_VALUE final : public Basic<SET_STRUCT_VALUE> {
 public:
  AnyIn in_struct{*this, "in_struct", any()};
  In<std::string> member{*this, "member"};
  AnyIn element_value{*this, "element_value", any()};
  EventIn REQ{*this, "REQ", {&member, &in_struct, &element_value}};
  AnyOut out_struct{*this, "out_struct", any()};
  EventOut CNF{*this, "CNF", {&out_struct}};
  SET_STRUCT_VALUE() { same_type({&in_struct}, {&out_struct}); }
  void on(const EventIn&) override {
    Value& out = out_struct.value();
    if (!out.empty() && out.type() == in_struct.value().type()) {
      out = in_struct.value();
      const DataType* mt = nullptr;
      void* m = member_of(*out.type(), out.data(), *member, &mt);
      const Value& v = element_value.value();
      if (m && !v.empty() && mt == v.type()) v.type()->copy(m, v.data());
    }
    CNF();
  }
};

/// F_SEL_E_n: the event REQk sends INk as OUT.
class F_SEL_E final : public BasicBlock {
 public:
  explicit F_SEL_E(int n) {
    for (int k = 0; k < n; ++k)
      in_.push_back(std::make_unique<AnyIn>(*this, "IN" + std::to_string(k), any()));
    for (int k = 0; k < n; ++k)
      req_.push_back(std::make_unique<EventIn>(*this, "REQ" + std::to_string(k),
                                               std::vector<const InPort*>{in_[k].get()}));
    out_ = std::make_unique<AnyOut>(*this, "OUT", any());
    cnf_ = std::make_unique<EventOut>(*this, "CNF", std::vector<const OutPort*>{out_.get()});
    std::vector<const InPort*> all;
    for (const auto& p : in_) all.push_back(p.get());
    const OutPort* out = out_.get();
    same_type(all, std::span<const OutPort* const>(&out, 1));
  }
  void on(const EventIn& e) override {
    for (std::size_t k = 0; k < req_.size(); ++k)
      if (&e == req_[k].get() && !out_->value().empty()) out_->value() = in_[k]->value();
    (*cnf_)();
  }

 private:
  std::vector<std::unique_ptr<AnyIn>> in_;
  std::vector<std::unique_ptr<EventIn>> req_;
  std::unique_ptr<AnyOut> out_;
  std::unique_ptr<EventOut> cnf_;
};

/// F_MUX_m_n: m groups of n inputs IN_i_j, EIi copies group i to OUT_1 ... OUT_n.
class F_MUX_M_N final : public BasicBlock {
 public:
  F_MUX_M_N(int m, int n) : n_(n) {
    for (int i = 1; i <= m; ++i)
      for (int j = 1; j <= n; ++j)
        in_.push_back(std::make_unique<AnyIn>(
            *this, "IN_" + std::to_string(i) + "_" + std::to_string(j), any()));
    for (int i = 0; i < m; ++i) {
      std::vector<const InPort*> with;
      for (int j = 0; j < n; ++j) with.push_back(in_[static_cast<std::size_t>(i * n + j)].get());
      ei_.push_back(std::make_unique<EventIn>(*this, "EI" + std::to_string(i + 1), with));
    }
    std::vector<const OutPort*> outs = {&QO, &STATUS};
    for (int j = 1; j <= n; ++j) {
      out_.push_back(std::make_unique<AnyOut>(*this, "OUT_" + std::to_string(j), any()));
      outs.push_back(out_.back().get());
    }
    eo_ = std::make_unique<EventOut>(*this, "EO", outs);
    for (int j = 0; j < n; ++j) {  // column j: every group's IN_i_j and OUT_j, one type
      std::vector<const InPort*> column;
      for (int i = 0; i < m; ++i) column.push_back(in_[static_cast<std::size_t>(i * n + j)].get());
      const OutPort* o = out_[static_cast<std::size_t>(j)].get();
      same_type(column, std::span<const OutPort* const>(&o, 1));
    }
  }
  Out<bool> QO{*this, "QO"};
  Out<std::string> STATUS{*this, "STATUS", *find_builtin_type("WSTRING"), ""};
  void on(const EventIn& e) override {
    for (std::size_t i = 0; i < ei_.size(); ++i) {
      if (&e != ei_[i].get()) continue;
      bool ok = true;
      for (std::size_t j = 0; j < out_.size(); ++j) {
        const Value& v = in_[i * static_cast<std::size_t>(n_) + j]->value();
        Value& o = out_[j]->value();
        if (!v.empty() && !o.empty() && v.type() == o.type())
          o = v;
        else
          ok = false;
      }
      QO = ok;
      STATUS = ok ? "OK" : "Datatype ERROR";
      (*eo_)();
    }
  }

 private:
  int n_;
  std::vector<std::unique_ptr<AnyIn>> in_;
  std::vector<std::unique_ptr<EventIn>> ei_;
  std::vector<std::unique_ptr<AnyOut>> out_;
  std::unique_ptr<EventOut> eo_;
};

}  // namespace

void register_utility_blocks(TypeRegistry& r) {
  r.add<GET_AT_INDEX>("GET_AT_INDEX", "OUT := IN_ARRAY[INDEX], INDEX from 0 (QO: it exists)");
  r.add<SET_AT_INDEX>("SET_AT_INDEX", "OUT_ARRAY := IN_ARRAY with [INDEX] := VALUE");
  r.add<GET_STRUCT_VALUE>("GET_STRUCT_VALUE", "output := in_struct.member (QO: it exists)");
  r.add<SET_STRUCT_VALUE>("SET_STRUCT_VALUE", "out_struct := in_struct with member := value");
  r.add_generic(
      "F_SEL_E", 1,
      [](std::span<const int> n) -> std::unique_ptr<Block> {
        return std::make_unique<F_SEL_E>(n[0]);
      },
      "REQk sends INk as OUT");
  r.add_generic(
      "F_MUX", 2,
      [](std::span<const int> n) -> std::unique_ptr<Block> {
        return std::make_unique<F_MUX_M_N>(n[0], n[1]);
      },
      "EIi copies the group IN_i_* to OUT_*");
}

}  // namespace jb::rt
