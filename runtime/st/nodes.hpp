// The compiled form of Structured Text: a tree of typed operations. Every node knows its type
// at compile time; integers, bit strings and BOOL compute in 64 bits and are wrapped to their
// type's width where a value of that type is made, reals compute in double and are rounded to
// float for REAL. Variables are their storage's address. Nothing here allocates or throws.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "jointblocks/st/program.hpp"

namespace jb::st {

/// What one run carries: where a fault goes, and how many loop iterations are left.
struct Ctx {
  Fault* fault = nullptr;
  bool failed = false;
  std::uint64_t loops = kLoopBudget;
  void fail(const char* what, int line) {
    if (failed) return;
    failed = true;
    fault->message = what;
    fault->line = line;
  }
  /// The same with a message made for the fault (the cold path: the code stops).
  void fail(std::string what, int line) {
    if (failed) return;
    failed = true;
    fault->message = std::move(what);
    fault->line = line;
  }
};

/// The runtime's calendar types (DATE, TIME_OF_DAY, DATE_AND_TIME and their L- forms) are
/// ULINT nanoseconds in storage; the engine tells them apart with kinds of its own, past the
/// runtime's (they never leave it).
inline constexpr TypeKind kDate = static_cast<TypeKind>(200);
inline constexpr TypeKind kTimeOfDay = static_cast<TypeKind>(201);
inline constexpr TypeKind kDateAndTime = static_cast<TypeKind>(202);

inline bool is_calendar(TypeKind t) {
  return t == kDate || t == kTimeOfDay || t == kDateAndTime;
}
/// CHAR and WCHAR are a USINT and a UINT in storage; kinds of their own in the engine, so that
/// they are no numbers (no arithmetic; conversions to and from integers and bit strings).
inline constexpr TypeKind kChar = static_cast<TypeKind>(203);
inline constexpr TypeKind kWchar = static_cast<TypeKind>(204);
inline bool is_char(TypeKind t) {
  return t == kChar || t == kWchar;
}
inline bool is_string(TypeKind t) {
  return t == TypeKind::String || t == TypeKind::Wstring;
}
/// 64-bit values compared and ordered as unsigned.
inline bool is_unsigned64(TypeKind t) {
  return t == TypeKind::Ulint || t == TypeKind::Lword || is_calendar(t);
}
inline bool is_real(TypeKind t) {
  return t == TypeKind::Real || t == TypeKind::Lreal;
}
inline bool is_signed_int(TypeKind t) {
  return t == TypeKind::Sint || t == TypeKind::Int || t == TypeKind::Dint || t == TypeKind::Lint;
}
inline bool is_unsigned_int(TypeKind t) {
  return t == TypeKind::Usint || t == TypeKind::Uint || t == TypeKind::Udint ||
         t == TypeKind::Ulint;
}
inline bool is_bits(TypeKind t) {
  return t == TypeKind::Byte || t == TypeKind::Word || t == TypeKind::Dword || t == TypeKind::Lword;
}
inline bool is_int(TypeKind t) {
  return is_signed_int(t) || is_unsigned_int(t);
}
/// Bits of a type's value (BOOL: 1).
inline int width(TypeKind t) {
  switch (t) {
    case TypeKind::Bool:
      return 1;
    case TypeKind::Sint:
    case TypeKind::Usint:
    case TypeKind::Byte:
      return 8;
    case TypeKind::Int:
    case TypeKind::Uint:
    case TypeKind::Word:
      return 16;
    case TypeKind::Dint:
    case TypeKind::Udint:
    case TypeKind::Dword:
    case TypeKind::Real:
      return 32;
    default:
      return 64;
  }
}

/// A 64-bit result made a value of `t`: sign-extended or masked to its width (BOOL: 0 or 1).
inline std::int64_t wrap(TypeKind t, std::int64_t v) {
  switch (t) {
    case TypeKind::Bool:
      return v != 0;
    case TypeKind::Sint:
      return static_cast<std::int8_t>(v);
    case TypeKind::Int:
      return static_cast<std::int16_t>(v);
    case TypeKind::Dint:
      return static_cast<std::int32_t>(v);
    case TypeKind::Usint:
    case TypeKind::Byte:
      return static_cast<std::uint8_t>(v);
    case TypeKind::Uint:
    case TypeKind::Word:
      return static_cast<std::uint16_t>(v);
    case TypeKind::Udint:
    case TypeKind::Dword:
      return static_cast<std::uint32_t>(v);
    default:
      if (t == kChar) return static_cast<std::uint8_t>(v);
      if (t == kWchar) return static_cast<std::uint16_t>(v);
      return v;
  }
}

class Node {
 public:
  explicit Node(TypeKind t, int at) : type(t), line(at) {}
  virtual ~Node() = default;
  /// The value of an integer, bit-string or BOOL node (wrapped to its type).
  virtual std::int64_t i(Ctx&) const { return 0; }
  /// The value of a REAL or LREAL node.
  virtual double d(Ctx&) const { return 0.0; }
  /// The value of a STRING or WSTRING node: its storage, a constant, or the node's own buffer
  /// (valid until the node runs again).
  virtual const std::string& s(Ctx&) const {
    static const std::string empty;
    return empty;
  }
  /// A constant's value, folded at compile time (literals and what is made of them only).
  virtual bool constant() const { return false; }
  const TypeKind type;
  const int line;
};

enum class Flow : std::uint8_t { Normal, Exit, Continue, Return };

/// A statement that cannot fault, as a function and its operands that a block keeps beside its
/// event and calls without the tree (StBlock's own case): the function is the statement's.
struct Kernel {
  void (*run)(const Kernel&) = nullptr;
  void* target = nullptr;
  const void* a = nullptr;
  union {
    const void* b = nullptr;  ///< a second variable
    std::int64_t k;           ///< or a constant
  };
};

class Statement {
 public:
  explicit Statement(int at) : line(at) {}
  virtual ~Statement() = default;
  virtual Flow exec(Ctx&) const = 0;
  /// It cannot fault: it stores its value only once that is computed (a block may then write
  /// its target in place, docs/runtime.md, "Ports in place").
  virtual bool infallible() const { return false; }
  /// The same statement as a Kernel, if it has that form (then it is infallible too).
  virtual bool kernel(Kernel&) const { return false; }
  const int line;
};

using NodePtr = std::unique_ptr<Node>;
using StatementPtr = std::unique_ptr<Statement>;
using Statements = std::vector<StatementPtr>;

/// Runs statements in order; stops at a fault (as RETURN) or at EXIT/CONTINUE/RETURN.
inline Flow run_block(const Statements& b, Ctx& ctx) {
  for (const auto& s : b) {
    const Flow f = s->exec(ctx);
    if (ctx.failed) return Flow::Return;
    if (f != Flow::Normal) return f;
  }
  return Flow::Normal;
}

// ---- variables ------------------------------------------------------------------------------

inline std::int64_t load_int(TypeKind t, const void* p) {
  switch (t) {
    case TypeKind::Bool:
      return *static_cast<const bool*>(p);
    case TypeKind::Sint:
      return *static_cast<const std::int8_t*>(p);
    case TypeKind::Int:
      return *static_cast<const std::int16_t*>(p);
    case TypeKind::Dint:
      return *static_cast<const std::int32_t*>(p);
    case TypeKind::Lint:
      return *static_cast<const std::int64_t*>(p);
    case TypeKind::Usint:
    case TypeKind::Byte:
      return *static_cast<const std::uint8_t*>(p);
    case TypeKind::Uint:
    case TypeKind::Word:
      return *static_cast<const std::uint16_t*>(p);
    case TypeKind::Udint:
    case TypeKind::Dword:
      return *static_cast<const std::uint32_t*>(p);
    default: {
      if (t == kChar) return *static_cast<const std::uint8_t*>(p);
      if (t == kWchar) return *static_cast<const std::uint16_t*>(p);
      std::int64_t v = 0;
      std::memcpy(&v, p, 8);
      return v;
    }
  }
}

inline void store_int(TypeKind t, void* p, std::int64_t v) {
  switch (t) {
    case TypeKind::Bool:
      *static_cast<bool*>(p) = v != 0;
      break;
    case TypeKind::Sint:
      *static_cast<std::int8_t*>(p) = static_cast<std::int8_t>(v);
      break;
    case TypeKind::Int:
      *static_cast<std::int16_t*>(p) = static_cast<std::int16_t>(v);
      break;
    case TypeKind::Dint:
      *static_cast<std::int32_t*>(p) = static_cast<std::int32_t>(v);
      break;
    case TypeKind::Usint:
    case TypeKind::Byte:
      *static_cast<std::uint8_t*>(p) = static_cast<std::uint8_t>(v);
      break;
    case TypeKind::Uint:
    case TypeKind::Word:
      *static_cast<std::uint16_t*>(p) = static_cast<std::uint16_t>(v);
      break;
    case TypeKind::Udint:
    case TypeKind::Dword:
      *static_cast<std::uint32_t*>(p) = static_cast<std::uint32_t>(v);
      break;
    default:
      if (t == kChar)
        *static_cast<std::uint8_t*>(p) = static_cast<std::uint8_t>(v);
      else if (t == kWchar)
        *static_cast<std::uint16_t*>(p) = static_cast<std::uint16_t>(v);
      else
        std::memcpy(p, &v, 8);
      break;
  }
}

/// Sets the part of the bit string at `p` (of type `whole`) that `mask << shift` covers to `v`.
inline void store_part(TypeKind whole, void* p, int shift, std::uint64_t mask, std::int64_t v) {
  auto w = static_cast<std::uint64_t>(load_int(whole, p));
  w = (w & ~(mask << shift)) | ((static_cast<std::uint64_t>(v) & mask) << shift);
  store_int(whole, p, static_cast<std::int64_t>(w));
}

class VarNode final : public Node {
 public:
  VarNode(TypeKind t, void* storage, int at) : Node(t, at), storage_(storage) {}
  std::int64_t i(Ctx&) const override { return load_int(type, storage_); }
  double d(Ctx&) const override {
    return type == TypeKind::Real ? static_cast<double>(*static_cast<const float*>(storage_))
                                  : *static_cast<const double*>(storage_);
  }
  const std::string& s(Ctx&) const override { return *static_cast<const std::string*>(storage_); }
  void* storage() const { return storage_; }

 private:
  void* storage_;
};

}  // namespace jb::st
