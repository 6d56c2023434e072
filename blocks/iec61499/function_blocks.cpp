// IEC 61131-3 functions as 4diac's function blocks (REQ -> CNF): F_EQ, F_NOT, F_AND, F_OR, F_XOR,
// F_MUX_2. Their ports are generic: they take the type of their connections (or of a typed
// literal).
#include <limits>
#include <optional>
#include <type_traits>

#include "jointblocks/runtime/basic_block.hpp"
#include "jointblocks/runtime/type_registry.hpp"

namespace jb::rt {
namespace {

const DataType& generic(const char* name) {
  return *find_builtin_type(name);
}

std::optional<long long> as_integer(const Value& v) {
  if (v.empty()) return std::nullopt;
  switch (v.type()->kind()) {
    case TypeKind::Sint:
      return v.as<std::int8_t>();
    case TypeKind::Int:
      return v.as<std::int16_t>();
    case TypeKind::Dint:
      return v.as<std::int32_t>();
    case TypeKind::Lint:
      return v.as<std::int64_t>();
    case TypeKind::Usint:
      return v.as<std::uint8_t>();
    case TypeKind::Uint:
      return v.as<std::uint16_t>();
    case TypeKind::Udint:
      return v.as<std::uint32_t>();
    case TypeKind::Ulint:
      return static_cast<long long>(v.as<std::uint64_t>());
    default:
      return std::nullopt;
  }
}

class F_EQ final : public Basic<F_EQ> {
 public:
  AnyIn IN1{*this, "IN1", generic("ANY_ELEMENTARY")};
  AnyIn IN2{*this, "IN2", generic("ANY_ELEMENTARY")};
  EventIn REQ{*this, "REQ", {&IN1, &IN2}};
  Out<bool> OUT{*this, "OUT"};
  EventOut CNF{*this, "CNF", {&OUT}};
  F_EQ() { same_type({&IN1, &IN2}); }
  void on(const EventIn&) override {
    OUT = IN1.value() == IN2.value();
    CNF();
  }
};

/// The bits of an ANY_BIT value (a Value or a const one): BOOL itself, or the integer inside
/// BYTE ... LWORD.
template <class T, class V>
decltype(auto) bits_of(V& v) {
  if constexpr (std::is_same_v<T, bool>) {
    return v.template as<bool>();
  } else {
    return (v.template as<T>().bits);
  }
}

/// Calls f(std::type_identity<T>) with the C++ type of an ANY_BIT kind; false for other kinds.
template <class F>
bool visit_bit_string(TypeKind kind, F&& f) {
  switch (kind) {
    case TypeKind::Bool:
      f(std::type_identity<bool>{});
      return true;
    case TypeKind::Byte:
      f(std::type_identity<Byte>{});
      return true;
    case TypeKind::Word:
      f(std::type_identity<Word>{});
      return true;
    case TypeKind::Dword:
      f(std::type_identity<Dword>{});
      return true;
    case TypeKind::Lword:
      f(std::type_identity<Lword>{});
      return true;
    default:
      return false;
  }
}

/// OUT := NOT IN, bitwise (for BOOL: logical).
class F_NOT final : public Basic<F_NOT> {
 public:
  AnyIn IN{*this, "IN", generic("ANY_BIT")};
  EventIn REQ{*this, "REQ", {&IN}};
  AnyOut OUT{*this, "OUT", generic("ANY_BIT")};
  EventOut CNF{*this, "CNF", {&OUT}};
  F_NOT() { same_type({&IN}, {&OUT}); }
  void on(const EventIn&) override {
    const Value& in = IN.value();
    Value& out = OUT.value();
    if (!in.empty() && !out.empty()) {
      visit_bit_string(in.type()->kind(), [&](auto t) {
        using T = typename decltype(t)::type;
        using B = std::remove_cvref_t<decltype(bits_of<T>(out))>;
        // XOR with all ones (numeric_limits<bool>::max() is TRUE): NOT for BOOL and the strings.
        bits_of<T>(out) = static_cast<B>(bits_of<T>(in) ^ std::numeric_limits<B>::max());
      });
    }
    CNF();
  }
};

/// The bitwise functions of two inputs (4diac's F_AND, F_OR, F_XOR: IN1, IN2, OUT of one ANY_BIT
/// type). `Op` is the operation on the bits.
template <class Self, class Op>
class BitwiseOf2 : public Basic<Self> {
 public:
  AnyIn IN1{*this, "IN1", generic("ANY_BIT")};
  AnyIn IN2{*this, "IN2", generic("ANY_BIT")};
  EventIn REQ{*this, "REQ", {&IN1, &IN2}};
  AnyOut OUT{*this, "OUT", generic("ANY_BIT")};
  EventOut CNF{*this, "CNF", {&OUT}};
  BitwiseOf2() { this->same_type({&IN1, &IN2}, {&OUT}); }
  void on(const EventIn&) override {
    const Value& a = IN1.value();
    const Value& b = IN2.value();
    Value& out = OUT.value();
    if (!a.empty() && !b.empty() && !out.empty()) {
      visit_bit_string(a.type()->kind(), [&](auto t) {
        using T = typename decltype(t)::type;
        using B = std::remove_cvref_t<decltype(bits_of<T>(out))>;
        bits_of<T>(out) = static_cast<B>(Op{}(bits_of<T>(a), bits_of<T>(b)));
      });
    }
    CNF();
  }
};

struct BitAnd {
  template <class T>
  constexpr auto operator()(T a, T b) const {
    return a & b;
  }
};
struct BitOr {
  template <class T>
  constexpr auto operator()(T a, T b) const {
    return a | b;
  }
};
struct BitXor {
  template <class T>
  constexpr auto operator()(T a, T b) const {
    return a ^ b;
  }
};

class F_AND final : public BitwiseOf2<F_AND, BitAnd> {};
class F_OR final : public BitwiseOf2<F_OR, BitOr> {};
class F_XOR final : public BitwiseOf2<F_XOR, BitXor> {};

/// OUT := IN1 when K = 0, IN2 when K = 1 (FORTE's numbering); other K leave OUT unchanged.
class F_MUX_2 final : public Basic<F_MUX_2> {
 public:
  AnyIn K{*this, "K", generic("ANY_INT")};
  AnyIn IN1{*this, "IN1", generic("ANY")};
  AnyIn IN2{*this, "IN2", generic("ANY")};
  EventIn REQ{*this, "REQ", {&IN1, &IN2, &K}};
  AnyOut OUT{*this, "OUT", generic("ANY")};
  EventOut CNF{*this, "CNF", {&OUT}};
  F_MUX_2() { same_type({&IN1, &IN2}, {&OUT}); }
  void on(const EventIn&) override {
    const auto k = as_integer(K.value());
    if (k && (*k == 0 || *k == 1) && !OUT.value().empty()) {
      const Value& pick = *k == 0 ? IN1.value() : IN2.value();
      if (pick.type() == OUT.value().type()) OUT.value() = pick;
    }
    CNF();
  }
};

}  // namespace

void register_function_blocks(TypeRegistry& r) {
  r.add<F_EQ>("F_EQ", "OUT := IN1 = IN2");
  r.add<F_NOT>("F_NOT", "OUT := NOT IN");
  r.add<F_AND>("F_AND", "OUT := IN1 AND IN2");
  r.add<F_OR>("F_OR", "OUT := IN1 OR IN2");
  r.add<F_XOR>("F_XOR", "OUT := IN1 XOR IN2");
  r.add<F_MUX_2>("F_MUX_2", "OUT := IN1 (K = 0) or IN2 (K = 1)");
}

}  // namespace jb::rt
