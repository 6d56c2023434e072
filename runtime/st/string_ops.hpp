// Structured Text's string functions (IEC 61131-3 Ed. 3, table 29) and the conversions to and
// from text. Positions count from 1, as the standard's do. A length or position outside the
// string is clamped to it (FORTE's choice too: the result is the part that exists, never a
// fault). Each node that makes a string keeps it in a buffer of its own, reused from one run to
// the next: string code allocates only when a result outgrows what that buffer has held before.
// WSTRING is UTF-8 in the runtime, and these count bytes for it as for STRING.
#pragma once

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "jointblocks/runtime/data_type.hpp"
#include "nodes.hpp"

namespace jb::st {

enum class StrFn : std::uint8_t {
  Len,      ///< LEN(IN): integer
  Find,     ///< FIND(IN1, IN2): where IN2 first is in IN1 (1-based), 0 if not
  Left,     ///< LEFT(IN, L)
  Right,    ///< RIGHT(IN, L)
  Mid,      ///< MID(IN, L, P)
  Concat,   ///< CONCAT(IN1, IN2, ...)
  Insert,   ///< INSERT(IN1, IN2, P): IN2 after the P-th character of IN1
  Delete,   ///< DELETE(IN, L, P): L characters from the P-th
  Replace,  ///< REPLACE(IN1, IN2, L, P): L characters of IN1 from the P-th replaced by IN2
};

class StringCall final : public Node {
 public:
  /// `args`: the string arguments first, in the standard's order, then the integers (L, P).
  StringCall(StrFn fn, TypeKind t, std::vector<NodePtr> args, int at)
      : Node(t, at), fn_(fn), args_(std::move(args)) {}

  std::int64_t i(Ctx& c) const override {
    if (fn_ == StrFn::Len) return wrap(type, static_cast<std::int64_t>(args_[0]->s(c).size()));
    // FIND
    const std::string& in = args_[0]->s(c);
    const std::string& what = args_[1]->s(c);
    const auto at = in.find(what);
    return wrap(type, at == std::string::npos ? 0 : static_cast<std::int64_t>(at) + 1);
  }

  const std::string& s(Ctx& c) const override {
    std::string& out = buffer_;
    switch (fn_) {
      case StrFn::Left: {
        const std::string& in = args_[0]->s(c);
        out.assign(in, 0, count(arg(1, c), in.size()));
        break;
      }
      case StrFn::Right: {
        const std::string& in = args_[0]->s(c);
        const std::size_t n = count(arg(1, c), in.size());
        out.assign(in, in.size() - n, n);
        break;
      }
      case StrFn::Mid: {
        const std::string& in = args_[0]->s(c);
        const std::size_t from = position(arg(2, c), in.size());
        out.assign(in, from, count(arg(1, c), in.size() - from));
        break;
      }
      case StrFn::Concat: {
        // Into the buffer: an argument may be this node's own earlier result only through a
        // variable, which holds a copy.
        out.clear();
        for (const auto& a : args_) out += a->s(c);
        break;
      }
      case StrFn::Insert: {
        const std::string& in = args_[0]->s(c);
        const std::string& add = args_[1]->s(c);
        const std::size_t after = count(arg(2, c), in.size());
        out.assign(in, 0, after);
        out += add;
        out.append(in, after, std::string::npos);
        break;
      }
      case StrFn::Delete: {
        const std::string& in = args_[0]->s(c);
        const std::size_t from = position(arg(2, c), in.size());
        const std::size_t n = count(arg(1, c), in.size() - from);
        out.assign(in, 0, from);
        out.append(in, from + n, std::string::npos);
        break;
      }
      case StrFn::Replace: {
        const std::string& in = args_[0]->s(c);
        const std::string& by = args_[1]->s(c);
        const std::size_t from = position(arg(3, c), in.size());
        const std::size_t n = count(arg(2, c), in.size() - from);
        out.assign(in, 0, from);
        out += by;
        out.append(in, from + n, std::string::npos);
        break;
      }
      default:
        out.clear();
        break;
    }
    return out;
  }

 private:
  /// Integer argument `k`, a ULINT or LWORD past LINT's range made the largest LINT (it is past
  /// any string's end either way).
  std::int64_t arg(std::size_t k, Ctx& c) const {
    const std::int64_t v = args_[k]->i(c);
    return is_unsigned64(args_[k]->type) && v < 0 ? std::numeric_limits<std::int64_t>::max() : v;
  }
  /// A count of characters, clamped to [0, available].
  static std::size_t count(std::int64_t n, std::size_t available) {
    if (n <= 0) return 0;
    return std::min(static_cast<std::size_t>(n), available);
  }
  /// The 0-based offset of 1-based position `p`, clamped to [0, size].
  static std::size_t position(std::int64_t p, std::size_t size) {
    if (p <= 1) return 0;
    return std::min(static_cast<std::size_t>(p - 1), size);
  }
  StrFn fn_;
  std::vector<NodePtr> args_;
  mutable std::string buffer_;
};

/// X_TO_STRING / X_TO_WSTRING: the value as the runtime writes it without its type (`5`, `1.5`,
/// `TRUE`, `T#1s500ms`, `16#FF` for bit strings), a STRING made a WSTRING and back unchanged.
class ToString final : public Node {
 public:
  ToString(TypeKind to, NodePtr from, const rt::DataType* from_type, int at)
      : Node(to, at), from_(std::move(from)), from_type_(from_type) {}
  const std::string& s(Ctx& c) const override {
    if (is_string(from_->type)) return from_->s(c);
    // The value in the runtime's layout, then its text.
    alignas(8) unsigned char raw[8] = {};
    if (is_real(from_->type)) {
      const double v = from_->d(c);
      if (from_->type == TypeKind::Real) {
        const auto f = static_cast<float>(v);
        std::memcpy(raw, &f, sizeof f);
      } else {
        std::memcpy(raw, &v, sizeof v);
      }
    } else {
      store_int(is_calendar(from_->type) ? TypeKind::Ulint : from_->type, raw, from_->i(c));
    }
    buffer_ = from_type_->format(raw);
    return buffer_;
  }

 private:
  NodePtr from_;
  const rt::DataType* from_type_;
  mutable std::string buffer_;
};

/// STRING_TO_X / WSTRING_TO_X: the text parsed as a literal of X (as a port's value is); text
/// that is not one is a fault naming it.
class FromString final : public Node {
 public:
  FromString(TypeKind to, NodePtr from, const rt::DataType* to_type, int at)
      : Node(to, at), from_(std::move(from)), to_type_(to_type) {}
  std::int64_t i(Ctx& c) const override {
    alignas(8) unsigned char raw[8] = {};
    if (!parse(c, raw)) return 0;
    return load_int(is_calendar(type) ? TypeKind::Ulint : type, raw);
  }
  double d(Ctx& c) const override {
    alignas(8) unsigned char raw[8] = {};
    if (!parse(c, raw)) return 0.0;
    if (type == TypeKind::Real) {
      float f = 0;
      std::memcpy(&f, raw, sizeof f);
      return f;
    }
    double v = 0;
    std::memcpy(&v, raw, sizeof v);
    return v;
  }

 private:
  bool parse(Ctx& c, unsigned char* raw) const {
    const std::string& text = from_->s(c);
    if (to_type_->parse(text, raw).empty()) return true;
    c.fail("the text is not a value of the type converted to", line);
    return false;
  }
  NodePtr from_;
  const rt::DataType* to_type_;
};

/// CHAR_TO_STRING / WCHAR_TO_WSTRING: the string of that one character (UTF-8 for a WCHAR).
class CharToString final : public Node {
 public:
  CharToString(TypeKind to, NodePtr from, int at) : Node(to, at), from_(std::move(from)) {}
  const std::string& s(Ctx& c) const override {
    const auto code = from_->i(c);
    if (from_->type == kChar)
      buffer_.assign(1, static_cast<char>(code));
    else
      buffer_ = rt::utf8_of_wchar(static_cast<std::uint16_t>(code));
    return buffer_;
  }

 private:
  NodePtr from_;
  mutable std::string buffer_;
};

/// STRING_TO_CHAR / WSTRING_TO_WCHAR: the string's first character; $00 of an empty string, and
/// U+FFFD for a first character a WCHAR cannot hold (beyond the BMP, or no UTF-8).
class StringToChar final : public Node {
 public:
  StringToChar(TypeKind to, NodePtr from, int at) : Node(to, at), from_(std::move(from)) {}
  std::int64_t i(Ctx& c) const override {
    const std::string& text = from_->s(c);
    if (text.empty()) return 0;
    const auto lead = static_cast<unsigned char>(text[0]);
    if (type == kChar || lead < 0x80) return lead;
    const std::size_t n = (lead & 0xE0) == 0xC0 ? 2 : (lead & 0xF0) == 0xE0 ? 3 : 1;
    const auto unit = rt::wchar_of_utf8(std::string_view(text).substr(0, n));
    return unit ? *unit : 0xFFFD;
  }

 private:
  NodePtr from_;
};

}  // namespace jb::st
