// Blocks configured by the rest of their type name, as FORTE's generic blocks are (its
// GEN_STRUCT_MUX, GEN_STRUCT_DEMUX, GEN_ARRAY2VALUES, GEN_VALUES2ARRAY, GEN_ARRAY2ARRAY, read in
// eclipse-4diac/4diac-forte src/modules/convert and src/modules/utils):
// - STRUCT_MUX_1<S>: one input per member of structure S, named and typed as the member, REQ
//   WITH all of them; OUT (S) := the inputs, CNF WITH OUT. STRUCT_DEMUX_1<S> the other way. The
//   IDE writes the structure in the attribute StructuredType and deploys the type so named.
// - ARRAY2VALUES_<n>_<T>: IN, ARRAY [0..n-1] OF T, to OUT_1 ... OUT_n (n >= 2);
//   VALUES2ARRAY_<n>_<T> the other way (IN_1 ... IN_n to OUT); ARRAY2ARRAY_<n>_<T> copies IN to
//   OUT (n >= 1). The library's ARRAY2VALUES_2_LREAL is the first of these.
#include <charconv>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

/// A block whose ports are made from its configuration: each is a concrete type at once.
class ConfiguredBlock : public BasicBlock {
 protected:
  const DataType* array_ = nullptr;  ///< ARRAY [0..n-1] OF T, for the array forms
  AnyIn& input(const std::string& name, const DataType& type) {
    ins_.push_back(std::make_unique<AnyIn>(*this, name, type));
    resolve_generic_input(ins_.back()->index(), type);
    return *ins_.back();
  }
  AnyOut& output(const std::string& name, const DataType& type) {
    outs_.push_back(std::make_unique<AnyOut>(*this, name, type));
    resolve_generic_output(outs_.back()->index(), type);
    return *outs_.back();
  }
  std::vector<const InPort*> all_inputs() const {
    std::vector<const InPort*> v;
    for (const auto& p : ins_) v.push_back(p.get());
    return v;
  }
  std::vector<const OutPort*> all_outputs() const {
    std::vector<const OutPort*> v;
    for (const auto& p : outs_) v.push_back(p.get());
    return v;
  }
  std::vector<std::unique_ptr<AnyIn>> ins_;
  std::vector<std::unique_ptr<AnyOut>> outs_;
  std::unique_ptr<EventIn> req_;
  std::unique_ptr<EventOut> cnf_;
  void events() {
    req_ = std::make_unique<EventIn>(*this, "REQ", all_inputs());
    cnf_ = std::make_unique<EventOut>(*this, "CNF", all_outputs());
  }
};

/// STRUCT_MUX_1<S>: OUT := (member := input, ...).
class StructMux final : public ConfiguredBlock {
 public:
  explicit StructMux(const DataType& s) {
    for (const auto& f : s.fields()) input(f.name, *f.type);
    out_ = &output("OUT", s);
    events();
  }
  void on(const EventIn&) override {
    const auto& fields = out_->value().type()->fields();
    auto* base = static_cast<char*>(out_->value().data());
    for (std::size_t i = 0; i < fields.size(); ++i)
      fields[i].type->copy(base + fields[i].offset, ins_[i]->value().data());
    (*cnf_)();
  }

 private:
  AnyOut* out_;
};

/// STRUCT_DEMUX_1<S>: each output := its member of IN.
class StructDemux final : public ConfiguredBlock {
 public:
  explicit StructDemux(const DataType& s) {
    in_ = &input("IN", s);
    for (const auto& f : s.fields()) output(f.name, *f.type);
    events();
  }
  void on(const EventIn&) override {
    const auto& fields = in_->value().type()->fields();
    const auto* base = static_cast<const char*>(in_->value().data());
    for (std::size_t i = 0; i < fields.size(); ++i)
      fields[i].type->copy(outs_[i]->value().data(), base + fields[i].offset);
    (*cnf_)();
  }

 private:
  AnyIn* in_;
};

enum class ArrayForm { ToValues, FromValues, Copy };

/// ARRAY [0..n-1] OF `element` (a built-in type), made once for the process, as the built-in
/// types are: a connection's value, a mirror on another thread, may outlive the block whose
/// type it is.
const DataType& array_of(const DataType& element, int n) {
  static std::mutex mutex;
  static auto* made = new std::map<std::pair<const DataType*, int>, std::unique_ptr<DataType>>();
  std::lock_guard lock(mutex);
  auto& t = (*made)[{&element, n}];
  if (!t)
    t = DataType::make_array("ARRAY [0.." + std::to_string(n - 1) + "] OF " + element.name(),
                             &element, 0, n);
  return *t;
}

class ArrayBlock final : public ConfiguredBlock {
 public:
  ArrayBlock(ArrayForm form, const DataType& element, int n) : form_(form) {
    array_ = &array_of(element, n);
    if (form == ArrayForm::FromValues) {
      for (int k = 1; k <= n; ++k) input("IN_" + std::to_string(k), element);
    } else {
      input("IN", *array_);
    }
    if (form == ArrayForm::ToValues) {
      for (int k = 1; k <= n; ++k) output("OUT_" + std::to_string(k), element);
    } else {
      output("OUT", *array_);
    }
    events();
  }
  void on(const EventIn&) override {
    const std::size_t size = array_->element()->size();
    const DataType& e = *array_->element();
    switch (form_) {
      case ArrayForm::ToValues: {
        const auto* a = static_cast<const char*>(ins_[0]->value().data());
        for (std::size_t k = 0; k < outs_.size(); ++k)
          e.copy(outs_[k]->value().data(), a + k * size);
        break;
      }
      case ArrayForm::FromValues: {
        auto* a = static_cast<char*>(outs_[0]->value().data());
        for (std::size_t k = 0; k < ins_.size(); ++k) e.copy(a + k * size, ins_[k]->value().data());
        break;
      }
      case ArrayForm::Copy:
        array_->copy(outs_[0]->value().data(), ins_[0]->value().data());
        break;
    }
    (*cnf_)();
  }

 private:
  ArrayForm form_;
};

/// "1Point" -> the structure Point (FORTE skips the "_1" between the type and its structure).
Result<std::unique_ptr<Block>> struct_block(bool mux, std::string_view config,
                                            const DataTypeByName& types) {
  if (config.size() < 2 || config[0] != '1')
    return Error{"expected _1 and the name of a structure after the type"};
  const std::string name(config.substr(1));
  const DataType* s = types(name);
  if (!s) return Error{"unknown data type '" + name + "'"};
  if (s->kind() != TypeKind::Struct || s->fields().empty())
    return Error{"'" + name + "' is no structure with members"};
  if (s->fields().size() > static_cast<std::size_t>(kMaxGenericPorts))
    return Error{"'" + name + "' has more than " + std::to_string(kMaxGenericPorts) +
                 " members, the most ports a generic block may have in this runtime"};
  if (mux) return std::unique_ptr<Block>(std::make_unique<StructMux>(*s));
  return std::unique_ptr<Block>(std::make_unique<StructDemux>(*s));
}

/// "3_INT" -> 3 elements of INT.
Result<std::unique_ptr<Block>> array_block(ArrayForm form, std::string_view config,
                                           const DataTypeByName& types) {
  const auto us = config.find('_');
  int n = 0;
  const auto [end, ec] = std::from_chars(config.data(), config.data() + us, n);
  if (us == std::string_view::npos || ec != std::errc() || end != config.data() + us)
    return Error{"expected the number of elements, '_' and their type after the type"};
  const int least = form == ArrayForm::Copy ? 1 : 2;
  if (n < least || n > kMaxGenericPorts)
    return Error{"the number of elements must be from " + std::to_string(least) + " to " +
                 std::to_string(kMaxGenericPorts)};
  const std::string name(config.substr(us + 1));
  const DataType* t = types(name);
  if (!t) return Error{"unknown data type '" + name + "'"};
  if (t->is_any()) return Error{"'" + name + "' is a generic type, not an element type"};
  if (find_builtin_type(name) != t)
    return Error{"'" + name +
                 "' is not an elementary built-in type; the elements of these arrays are of one "
                 "here (a structure or a library's named array, as VEC3, is not)"};
  return std::unique_ptr<Block>(std::make_unique<ArrayBlock>(form, *t, n));
}

}  // namespace

void register_configured_blocks(TypeRegistry& r) {
  r.add_configured(
      "STRUCT_MUX", "STRUCT_MUX_1STRUCT",
      [](std::string_view c, const DataTypeByName& t) { return struct_block(true, c, t); },
      "OUT := a structure made of the inputs, one per member");
  r.add_configured(
      "STRUCT_DEMUX", "STRUCT_DEMUX_1STRUCT",
      [](std::string_view c, const DataTypeByName& t) { return struct_block(false, c, t); },
      "one output per member of the structure IN");
  r.add_configured(
      "ARRAY2VALUES", "ARRAY2VALUES_n_TYPE",
      [](std::string_view c, const DataTypeByName& t) {
        return array_block(ArrayForm::ToValues, c, t);
      },
      "OUT_k := IN[k - 1] for the n elements of IN");
  r.add_configured(
      "VALUES2ARRAY", "VALUES2ARRAY_n_TYPE",
      [](std::string_view c, const DataTypeByName& t) {
        return array_block(ArrayForm::FromValues, c, t);
      },
      "OUT[k - 1] := IN_k for the n elements of OUT");
  r.add_configured(
      "ARRAY2ARRAY", "ARRAY2ARRAY_n_TYPE",
      [](std::string_view c, const DataTypeByName& t) {
        return array_block(ArrayForm::Copy, c, t);
      },
      "OUT := IN, an array of n elements");
}

}  // namespace jb::rt
