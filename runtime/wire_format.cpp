#include "jointblocks/runtime/wire_format.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>

namespace jb::rt {

static_assert(std::endian::native == std::endian::little,
              "the wire format is the host's bytes; this host is not little-endian");

std::size_t wire_capacity(const DataType& type) {
  switch (type.kind()) {
    case TypeKind::Bool:
      return 1;
    case TypeKind::String:
    case TypeKind::Wstring:
      return 4 + kMaxWireString;
    case TypeKind::Array:
      return static_cast<std::size_t>(type.length()) * wire_capacity(*type.element());
    case TypeKind::Struct: {
      std::size_t n = 0;
      for (const auto& f : type.fields()) n += wire_capacity(*f.type);
      return n;
    }
    case TypeKind::Any:
      return 0;
    default:
      return type.size();
  }
}

namespace {

bool is_real(const DataType& t) {
  return t.kind() == TypeKind::Real || t.kind() == TypeKind::Lreal;
}

/// A type whose encoding is its memory, byte for byte (no BOOL, no string, no padding).
bool memory_is_wire(const DataType& t) {
  switch (t.kind()) {
    case TypeKind::Bool:
    case TypeKind::String:
    case TypeKind::Wstring:
    case TypeKind::Struct:
    case TypeKind::Any:
      return false;
    case TypeKind::Array:
      return memory_is_wire(*t.element());
    default:
      return true;
  }
}

}  // namespace

std::size_t encode_value(const DataType& type, const void* value, std::span<std::byte> out) {
  const auto* p = static_cast<const std::byte*>(value);
  if (memory_is_wire(type)) {
    if (out.size() < type.size()) return 0;
    std::memcpy(out.data(), p, type.size());
    return type.size();
  }
  switch (type.kind()) {
    case TypeKind::Bool:
      if (out.empty()) return 0;
      out[0] = std::byte{*static_cast<const bool*>(value) ? std::uint8_t{1} : std::uint8_t{0}};
      return 1;
    case TypeKind::String:
    case TypeKind::Wstring: {
      const auto& s = *static_cast<const std::string*>(value);
      if (s.size() > kMaxWireString || out.size() < 4 + s.size()) return 0;
      const auto n = static_cast<std::uint32_t>(s.size());
      std::memcpy(out.data(), &n, 4);
      std::memcpy(out.data() + 4, s.data(), s.size());
      return 4 + s.size();
    }
    case TypeKind::Array: {
      std::size_t used = 0;
      for (int i = 0; i < type.length(); ++i) {
        const std::size_t n =
            encode_value(*type.element(), p + static_cast<std::size_t>(i) * type.element()->size(),
                         out.subspan(used));
        if (n == 0) return 0;
        used += n;
      }
      return used;
    }
    case TypeKind::Struct: {
      std::size_t used = 0;
      for (const auto& f : type.fields()) {
        const std::size_t n = encode_value(*f.type, p + f.offset, out.subspan(used));
        if (n == 0) return 0;
        used += n;
      }
      return used == 0 ? 0 : used;
    }
    default:
      return 0;
  }
}

Decoded decode_value(const DataType& type, std::span<const std::byte> in, void* value,
                     bool finite_only) {
  auto* p = static_cast<std::byte*>(value);
  if (memory_is_wire(type)) {
    if (in.size() < type.size()) return {0, DecodeError::Truncated};
    // An array of arrays of ... reals: check every scalar before writing, so that a refused
    // value leaves the destination as it was.
    const DataType* scalar = &type;
    std::size_t count = 1;
    while (scalar->kind() == TypeKind::Array) {
      count *= static_cast<std::size_t>(scalar->length());
      scalar = scalar->element();
    }
    if (finite_only && is_real(*scalar)) {
      for (std::size_t i = 0; i < count; ++i) {
        double v = 0.0;
        if (scalar->kind() == TypeKind::Lreal) {
          std::memcpy(&v, in.data() + i * 8, 8);
        } else {
          float f = 0.0F;
          std::memcpy(&f, in.data() + i * 4, 4);
          v = f;
        }
        if (!std::isfinite(v)) return {0, DecodeError::NotANumber};
      }
    }
    std::memcpy(p, in.data(), type.size());
    return {type.size(), DecodeError::None};
  }
  switch (type.kind()) {
    case TypeKind::Bool: {
      if (in.empty()) return {0, DecodeError::Truncated};
      const auto b = std::to_integer<std::uint8_t>(in[0]);
      if (b > 1) return {0, DecodeError::BadBool};
      *static_cast<bool*>(value) = b == 1;
      return {1, DecodeError::None};
    }
    case TypeKind::String:
    case TypeKind::Wstring: {
      if (in.size() < 4) return {0, DecodeError::Truncated};
      std::uint32_t n = 0;
      std::memcpy(&n, in.data(), 4);
      if (n > kMaxWireString) return {0, DecodeError::TooLong};
      if (in.size() < 4 + static_cast<std::size_t>(n)) return {0, DecodeError::Truncated};
      // Assignment reuses the string's capacity: no allocation once it has held as much.
      static_cast<std::string*>(value)->assign(reinterpret_cast<const char*>(in.data() + 4), n);
      return {4 + static_cast<std::size_t>(n), DecodeError::None};
    }
    case TypeKind::Array: {
      std::size_t used = 0;
      for (int i = 0; i < type.length(); ++i) {
        const Decoded d =
            decode_value(*type.element(), in.subspan(used),
                         p + static_cast<std::size_t>(i) * type.element()->size(), finite_only);
        if (d.error != DecodeError::None) return d;
        used += d.used;
      }
      return {used, DecodeError::None};
    }
    case TypeKind::Struct: {
      std::size_t used = 0;
      for (const auto& f : type.fields()) {
        const Decoded d = decode_value(*f.type, in.subspan(used), p + f.offset, finite_only);
        if (d.error != DecodeError::None) return d;
        used += d.used;
      }
      return {used, DecodeError::None};
    }
    default:
      return {0, DecodeError::Truncated};
  }
}

}  // namespace jb::rt
