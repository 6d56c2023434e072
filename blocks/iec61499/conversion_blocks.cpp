// The X2X conversion blocks of 4diac's library (SystemTests/convert): OUT := IN on REQ, for each
// elementary type. One template, one registration per type.
#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

template <class T>
class Identity final : public Basic<Identity<T>> {
 public:
  using B = Basic<Identity<T>>;
  In<T> IN{*this, "IN"};
  EventIn REQ{*this, "REQ", {&IN}};
  Out<T> OUT{*this, "OUT"};
  EventOut CNF{*this, "CNF", {&OUT}};
  void on(const EventIn&) override {
    OUT = *IN;
    CNF();
  }
};

/// WSTRING is held in a std::string (UTF-8) like STRING, so its ports name their IEC type.
class WstringIdentity final : public Basic<WstringIdentity> {
 public:
  In<std::string> IN{*this, "IN", *find_builtin_type("WSTRING"), ""};
  EventIn REQ{*this, "REQ", {&IN}};
  Out<std::string> OUT{*this, "OUT", *find_builtin_type("WSTRING"), ""};
  EventOut CNF{*this, "CNF", {&OUT}};
  void on(const EventIn&) override {
    OUT = *IN;
    CNF();
  }
};

template <class T>
void add(TypeRegistry& r, const char* iec) {
  r.add<Identity<T>>(std::string(iec) + "2" + iec, std::string("OUT := IN (") + iec + ")");
}

}  // namespace

void register_conversion_blocks(TypeRegistry& r) {
  add<bool>(r, "BOOL");
  add<std::int8_t>(r, "SINT");
  add<std::int16_t>(r, "INT");
  add<std::int32_t>(r, "DINT");
  add<std::int64_t>(r, "LINT");
  add<std::uint8_t>(r, "USINT");
  add<std::uint16_t>(r, "UINT");
  add<std::uint32_t>(r, "UDINT");
  add<std::uint64_t>(r, "ULINT");
  add<Byte>(r, "BYTE");
  add<Word>(r, "WORD");
  add<Dword>(r, "DWORD");
  add<Lword>(r, "LWORD");
  add<float>(r, "REAL");
  add<double>(r, "LREAL");
  add<Time>(r, "TIME");
  add<std::string>(r, "STRING");
  r.add<WstringIdentity>("WSTRING2WSTRING", "OUT := IN (WSTRING)");
}

}  // namespace jb::rt
