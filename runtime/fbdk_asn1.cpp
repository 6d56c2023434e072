// FORTE's fbdk ASN.1 encoding (fbdk_asn1.hpp). The tags are FORTE 3's (src/core/cominfra/
// fbdkasn1layer.h: application class 0x40, the Compliance Profile's type numbers, CHAR to LTIME
// numbered 23 to 28 after it); the layouts are those its serializer writes and its deserializer
// reads. FORTE 3 reads CHAR, WCHAR, the L- dates and LTIME but cannot send them: they are
// encoded here as its reader expects them.
#include "jointblocks/runtime/fbdk_asn1.hpp"

#include <cstring>

namespace jb::rt::fbdk {

namespace {

constexpr std::uint8_t kApp = 0x40;
constexpr std::uint8_t kArrayTag = 0x76;   // application, constructed, 22
constexpr std::uint8_t kStructTag = 0x61;  // application, constructed, 1: FORTE 3's CIEC_STRUCT
constexpr std::uint8_t kBoolTrue = kApp + 1;
constexpr std::uint8_t kBoolFalse = kApp;

bool is_long(const DataType& t) {
  const std::string& n = t.name();
  if (n.empty() || n[0] != 'L') return false;  // TIME, DATE, TOD, DT: one compare per message
  return n == "LTIME" || n == "LDATE" || n == "LTOD" || n == "LTIME_OF_DAY" || n == "LDT" ||
         n == "LDATE_AND_TIME";
}

/// Bytes of a value whose encoding is its number, big endian (0: not such a type).
std::size_t number_bytes(const DataType& t) {
  switch (t.kind()) {
    case TypeKind::Sint:
    case TypeKind::Usint:
    case TypeKind::Byte:
      return 1;
    case TypeKind::Int:
    case TypeKind::Uint:
    case TypeKind::Word:
      return 2;
    case TypeKind::Dint:
    case TypeKind::Udint:
    case TypeKind::Dword:
    case TypeKind::Real:
      return 4;
    case TypeKind::Lint:
    case TypeKind::Ulint:
    case TypeKind::Lword:
    case TypeKind::Lreal:
      return 8;
    default:
      return 0;
  }
}

void put_be(std::uint64_t v, std::size_t n, std::byte* out) {
  for (std::size_t i = 0; i < n; ++i)
    out[i] = std::byte(static_cast<std::uint8_t>(v >> (8 * (n - 1 - i))));
}

std::uint64_t get_be(const std::byte* in, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v = (v << 8) | std::to_integer<std::uint64_t>(in[i]);
  return v;
}

std::uint8_t byte_at(std::span<const std::byte> in, std::size_t i) {
  return std::to_integer<std::uint8_t>(in[i]);
}

/// UTF-16 code units of UTF-8 text (code points above U+FFFF as surrogate pairs); nothing if
/// the text is not UTF-8. Calls `unit` for each.
template <class Unit>
bool for_each_utf16(std::string_view s, Unit&& unit) {
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t n = b < 0x80             ? 1
                    : (b & 0xE0) == 0xC0 ? 2
                    : (b & 0xF0) == 0xE0 ? 3
                    : (b & 0xF8) == 0xF0 ? 4
                                         : 0;
    if (n == 0 || i + n > s.size()) return false;
    std::uint32_t cp = n == 1 ? b : n == 2 ? (b & 0x1Fu) : n == 3 ? (b & 0x0Fu) : (b & 0x07u);
    for (std::size_t k = 1; k < n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (c & 0x3Fu);
    }
    i += n;
    if (cp >= 0x10000) {
      cp -= 0x10000;
      unit(static_cast<std::uint16_t>(0xD800 + (cp >> 10)));
      unit(static_cast<std::uint16_t>(0xDC00 + (cp & 0x3FF)));
    } else {
      unit(static_cast<std::uint16_t>(cp));
    }
  }
  return true;
}

void append_utf8(std::uint32_t cp, std::string& out) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

std::size_t value_capacity(const DataType& t);

/// The value of a data point without its tag (a BOOL's is in the tag: 0 bytes, never called).
std::size_t encode_value(const DataType& t, const void* value, std::span<std::byte> out,
                         std::size_t max_string);

std::size_t encode_bool_point(const void* value, std::span<std::byte> out) {
  if (out.empty()) return 0;
  out[0] = std::byte(*static_cast<const bool*>(value) ? kBoolTrue : kBoolFalse);
  return 1;
}

std::size_t encode_array(const DataType& t, const void* value, std::span<std::byte> out,
                         std::size_t max_string) {
  const DataType& e = *t.element();
  const auto count = static_cast<std::size_t>(t.length());
  if (count > 0xFFFF || out.size() < 3) return 0;
  put_be(count, 2, out.data());
  std::size_t used = 2;
  const auto* p = static_cast<const std::byte*>(value);
  if (e.kind() == TypeKind::Bool) {
    for (std::size_t i = 0; i < count; ++i) {
      if (encode_bool_point(p + i * e.size(), out.subspan(used)) == 0) return 0;
      ++used;
    }
    return used;
  }
  const auto tag = tag_of(e);
  if (!tag) return 0;
  out[used++] = std::byte(*tag);
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t n = encode_value(e, p + i * e.size(), out.subspan(used), max_string);
    if (n == 0) return 0;
    used += n;
  }
  return used;
}

std::size_t encode_value(const DataType& t, const void* value, std::span<std::byte> out,
                         std::size_t max_string) {
  if (const std::size_t n = number_bytes(t); n > 0) {
    if (out.size() < n) return 0;
    std::uint64_t bits = 0;
    std::memcpy(&bits, value, n);  // little-endian host (wire_format.cpp asserts it)
    put_be(bits, n, out.data());
    return n;
  }
  switch (t.kind()) {
    case TypeKind::Time: {
      if (out.size() < 8) return 0;
      const std::int64_t us = static_cast<const Time*>(value)->ns / 1000;
      put_be(static_cast<std::uint64_t>(us), 8, out.data());
      return 8;
    }
    case TypeKind::String: {
      const auto& s = *static_cast<const std::string*>(value);
      if (s.size() > max_string || s.size() > kMaxString || out.size() < 2 + s.size()) return 0;
      put_be(s.size(), 2, out.data());
      std::memcpy(out.data() + 2, s.data(), s.size());
      return 2 + s.size();
    }
    case TypeKind::Wstring: {
      const auto& s = *static_cast<const std::string*>(value);
      std::size_t units = 0;
      bool fits = true;
      const bool utf8 = for_each_utf16(s, [&](std::uint16_t u) {
        if (2 + 2 * (units + 1) > out.size() || units + 1 > max_string || units + 1 > kMaxString) {
          fits = false;
          return;
        }
        put_be(u, 2, out.data() + 2 + 2 * units);
        ++units;
      });
      if (!utf8 || !fits) return 0;
      put_be(units, 2, out.data());
      return 2 + 2 * units;
    }
    case TypeKind::Array:
      return encode_array(t, value, out, max_string);
    case TypeKind::Struct: {
      std::size_t used = 0;
      const auto* p = static_cast<const std::byte*>(value);
      for (const auto& f : t.fields()) {
        const std::size_t n =
            f.type->kind() == TypeKind::Bool
                ? encode_bool_point(p + f.offset, out.subspan(used))
                : encode_value(*f.type, p + f.offset, out.subspan(used), max_string);
        if (n == 0) return 0;
        used += n;
      }
      return used;
    }
    default:
      return 0;
  }
}

std::size_t value_capacity(const DataType& t) {
  if (const std::size_t n = number_bytes(t); n > 0) return n;
  switch (t.kind()) {
    case TypeKind::Bool:
      return 1;  // as an element or member: its tag
    case TypeKind::Time:
      return 8;
    case TypeKind::String:
      return 2 + kMaxMessageString;
    case TypeKind::Wstring:
      return 2 + 2 * kMaxMessageString;
    case TypeKind::Array:
      return 3 + static_cast<std::size_t>(t.length()) * value_capacity(*t.element());
    case TypeKind::Struct: {
      std::size_t n = 0;
      for (const auto& f : t.fields()) n += value_capacity(*f.type);
      return n;
    }
    default:
      return 0;
  }
}

Asn1Decoded decode_value(const DataType& t, std::span<const std::byte> in, void* value,
                         std::size_t max_string);

Asn1Decoded decode_bool_point(std::span<const std::byte> in, void* value) {
  if (in.empty()) return {0, Asn1Error::Truncated};
  const std::uint8_t tag = byte_at(in, 0);
  if (tag != kBoolTrue && tag != kBoolFalse) return {0, Asn1Error::WrongTag, tag};
  *static_cast<bool*>(value) = tag == kBoolTrue;
  return {1};
}

Asn1Decoded decode_array(const DataType& t, std::span<const std::byte> in, void* value,
                         std::size_t max_string) {
  if (in.size() < 2) return {0, Asn1Error::Truncated};
  const std::size_t count = get_be(in.data(), 2);
  if (count != static_cast<std::size_t>(t.length())) return {0, Asn1Error::BadLength};
  std::size_t used = 2;
  const DataType& e = *t.element();
  auto* p = static_cast<std::byte*>(value);
  if (e.kind() == TypeKind::Bool) {
    for (std::size_t i = 0; i < count; ++i) {
      const Asn1Decoded d = decode_bool_point(in.subspan(used), p + i * e.size());
      if (d.error != Asn1Error::None) return d;
      used += d.used;
    }
    return {used};
  }
  if (in.size() < 3) return {0, Asn1Error::Truncated};
  const std::uint8_t tag = byte_at(in, 2);
  if (tag != tag_of(e)) return {0, Asn1Error::WrongTag, tag};
  used = 3;
  for (std::size_t i = 0; i < count; ++i) {
    const Asn1Decoded d = decode_value(e, in.subspan(used), p + i * e.size(), max_string);
    if (d.error != Asn1Error::None) return d;
    used += d.used;
  }
  return {used};
}

Asn1Decoded decode_value(const DataType& t, std::span<const std::byte> in, void* value,
                         std::size_t max_string) {
  if (const std::size_t n = number_bytes(t); n > 0) {
    if (in.size() < n) return {0, Asn1Error::Truncated};
    const std::uint64_t bits = get_be(in.data(), n);
    std::memcpy(value, &bits, n);  // little-endian host
    return {n};
  }
  switch (t.kind()) {
    case TypeKind::Time: {
      if (in.size() < 8) return {0, Asn1Error::Truncated};
      const auto us = static_cast<std::int64_t>(get_be(in.data(), 8));
      constexpr std::int64_t kLimit = INT64_MAX / 1000;
      if (us > kLimit || us < -kLimit) return {0, Asn1Error::OutOfRange};
      static_cast<Time*>(value)->ns = us * 1000;
      return {8};
    }
    case TypeKind::String: {
      if (in.size() < 2) return {0, Asn1Error::Truncated};
      const std::size_t n = get_be(in.data(), 2);
      if (n > max_string) return {0, Asn1Error::BadText};
      if (in.size() < 2 + n) return {0, Asn1Error::Truncated};
      static_cast<std::string*>(value)->assign(reinterpret_cast<const char*>(in.data() + 2), n);
      return {2 + n};
    }
    case TypeKind::Wstring: {
      if (in.size() < 2) return {0, Asn1Error::Truncated};
      const std::size_t units = get_be(in.data(), 2);
      if (units > max_string) return {0, Asn1Error::BadText};
      if (in.size() < 2 + 2 * units) return {0, Asn1Error::Truncated};
      auto& s = *static_cast<std::string*>(value);
      s.clear();  // keeps its capacity
      for (std::size_t i = 0; i < units; ++i) {
        std::uint32_t u = static_cast<std::uint32_t>(get_be(in.data() + 2 + 2 * i, 2));
        if (u >= 0xD800 && u <= 0xDBFF) {
          if (i + 1 >= units) return {0, Asn1Error::BadText};
          const auto lo = static_cast<std::uint32_t>(get_be(in.data() + 2 + 2 * (i + 1), 2));
          if (lo < 0xDC00 || lo > 0xDFFF) return {0, Asn1Error::BadText};
          u = 0x10000 + ((u - 0xD800) << 10) + (lo - 0xDC00);
          ++i;
        } else if (u >= 0xDC00 && u <= 0xDFFF) {
          return {0, Asn1Error::BadText};
        }
        append_utf8(u, s);
      }
      return {2 + 2 * units};
    }
    case TypeKind::Array:
      return decode_array(t, in, value, max_string);
    case TypeKind::Struct: {
      std::size_t used = 0;
      auto* p = static_cast<std::byte*>(value);
      for (const auto& f : t.fields()) {
        const Asn1Decoded d =
            f.type->kind() == TypeKind::Bool
                ? decode_bool_point(in.subspan(used), p + f.offset)
                : decode_value(*f.type, in.subspan(used), p + f.offset, max_string);
        if (d.error != Asn1Error::None) return d;
        used += d.used;
      }
      return {used};
    }
    default:
      return {0, Asn1Error::Unsupported};
  }
}

}  // namespace

std::optional<std::uint8_t> tag_of(const DataType& t) {
  if (t.unresolved()) return std::nullopt;
  using C = DataType::Calendar;
  switch (t.kind()) {
    case TypeKind::Bool:
      return kBoolTrue;
    case TypeKind::Sint:
      return kApp + 2;
    case TypeKind::Int:
      return kApp + 3;
    case TypeKind::Dint:
      return kApp + 4;
    case TypeKind::Lint:
      return kApp + 5;
    case TypeKind::Usint:
      return t.character() == DataType::Character::Char ? kApp + 23 : kApp + 6;
    case TypeKind::Uint:
      return t.character() == DataType::Character::Wchar ? kApp + 24 : kApp + 7;
    case TypeKind::Udint:
      return kApp + 8;
    case TypeKind::Ulint:
      switch (t.calendar()) {
        case C::Date:
          return is_long(t) ? kApp + 25 : kApp + 13;
        case C::TimeOfDay:
          return is_long(t) ? kApp + 26 : kApp + 14;
        case C::DateAndTime:
          return is_long(t) ? kApp + 27 : kApp + 15;
        case C::None:
          return kApp + 9;
      }
      return std::nullopt;
    case TypeKind::Real:
      return kApp + 10;
    case TypeKind::Lreal:
      return kApp + 11;
    case TypeKind::Time:
      return is_long(t) ? kApp + 28 : kApp + 12;
    case TypeKind::String:
      return kStringTag;
    case TypeKind::Byte:
      return kApp + 17;
    case TypeKind::Word:
      return kApp + 18;
    case TypeKind::Dword:
      return kApp + 19;
    case TypeKind::Lword:
      return kApp + 20;
    case TypeKind::Wstring:
      return kApp + 21;
    case TypeKind::Array:
      return kArrayTag;
    case TypeKind::Struct:
      return kStructTag;
    case TypeKind::Any:
      return std::nullopt;
  }
  return std::nullopt;
}

std::size_t capacity(const DataType& type) {
  if (!tag_of(type)) return 0;
  return type.kind() == TypeKind::Bool ? 1 : 1 + value_capacity(type);
}

std::size_t encode_point(const DataType& type, const void* value, std::span<std::byte> out,
                         std::size_t max_string) {
  const auto tag = tag_of(type);
  if (!tag || out.empty()) return 0;
  if (type.kind() == TypeKind::Bool) return encode_bool_point(value, out);
  out[0] = std::byte(*tag);
  const std::size_t n = encode_value(type, value, out.subspan(1), max_string);
  return n == 0 ? 0 : 1 + n;
}

Asn1Decoded decode_point(const DataType& type, std::span<const std::byte> in, void* value,
                         std::size_t max_string) {
  const auto tag = tag_of(type);
  if (!tag) return {0, Asn1Error::Unsupported};
  if (type.kind() == TypeKind::Bool) return decode_bool_point(in, value);
  if (in.empty()) return {0, Asn1Error::Truncated};
  if (byte_at(in, 0) != *tag) return {0, Asn1Error::WrongTag, byte_at(in, 0)};
  Asn1Decoded d = decode_value(type, in.subspan(1), value, max_string);
  if (d.error == Asn1Error::None) d.used += 1;
  return d;
}

std::string tag_name(std::uint8_t tag) {
  static constexpr const char* kNames[] = {
      "ANY",         "BOOL",          "SINT",   "INT",   "DINT",  "LINT",         "USINT",
      "UINT",        "UDINT",         "ULINT",  "REAL",  "LREAL", "TIME",         "DATE",
      "TIME_OF_DAY", "DATE_AND_TIME", "STRING", "BYTE",  "WORD",  "DWORD",        "LWORD",
      "WSTRING",     "ARRAY",         "CHAR",   "WCHAR", "LDATE", "LTIME_OF_DAY", "LDATE_AND_TIME",
      "LTIME"};
  if (tag == kNull) return "NULL";
  if (tag == kBoolFalse) return "BOOL";
  if (tag == kArrayTag) return "ARRAY";
  if (tag == kStructTag) return "STRUCT";
  if (tag > kApp && tag - kApp < static_cast<int>(std::size(kNames)) && tag != kApp + 22)
    return kNames[tag - kApp];
  static constexpr char kHex[] = "0123456789ABCDEF";
  return std::string("tag 0x") + kHex[tag >> 4] + kHex[tag & 0xF];
}

bool append_string(std::string_view text, std::vector<std::byte>& out) {
  if (text.size() > kMaxString) return false;
  out.push_back(std::byte(kStringTag));
  out.push_back(std::byte(static_cast<std::uint8_t>(text.size() >> 8)));
  out.push_back(std::byte(static_cast<std::uint8_t>(text.size() & 0xFF)));
  const auto* p = reinterpret_cast<const std::byte*>(text.data());
  out.insert(out.end(), p, p + text.size());
  return true;
}

StringPoint read_string(std::span<const std::byte> in) {
  StringPoint s;
  if (in.size() < 3) {
    s.error = Asn1Error::Truncated;
    return s;
  }
  if (byte_at(in, 0) != kStringTag) {
    s.error = Asn1Error::WrongTag;
    return s;
  }
  const std::size_t n = get_be(in.data() + 1, 2);
  if (in.size() < 3 + n) {
    s.error = Asn1Error::Truncated;
    return s;
  }
  s.text.assign(reinterpret_cast<const char*>(in.data() + 3), n);
  s.used = 3 + n;
  return s;
}

}  // namespace jb::rt::fbdk
