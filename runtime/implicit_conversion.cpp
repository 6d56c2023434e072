#include "jointblocks/runtime/implicit_conversion.hpp"

#include <cstdint>
#include <cstring>

namespace jb::rt {

namespace {

/// An integer, bit string or BOOL as 64 bits: signed ones sign-extended, the rest zero-extended.
std::int64_t read_integer(TypeKind k, const void* p) {
  switch (k) {
    case TypeKind::Bool:
      return *static_cast<const bool*>(p) ? 1 : 0;
    case TypeKind::Sint:
      return *static_cast<const std::int8_t*>(p);
    case TypeKind::Int:
      return *static_cast<const std::int16_t*>(p);
    case TypeKind::Dint:
      return *static_cast<const std::int32_t*>(p);
    case TypeKind::Usint:
    case TypeKind::Byte:
      return *static_cast<const std::uint8_t*>(p);
    case TypeKind::Uint:
    case TypeKind::Word:
      return *static_cast<const std::uint16_t*>(p);
    case TypeKind::Udint:
    case TypeKind::Dword:
      return *static_cast<const std::uint32_t*>(p);
    default: {  // the 64-bit ones
      std::int64_t v = 0;
      std::memcpy(&v, p, sizeof v);
      return v;
    }
  }
}

void write_integer(TypeKind k, std::int64_t v, void* p) {
  switch (k) {
    case TypeKind::Bool:
      *static_cast<bool*>(p) = v != 0;
      return;
    case TypeKind::Sint:
    case TypeKind::Usint:
    case TypeKind::Byte: {
      const auto b = static_cast<std::uint8_t>(v);
      std::memcpy(p, &b, 1);
      return;
    }
    case TypeKind::Int:
    case TypeKind::Uint:
    case TypeKind::Word: {
      const auto w = static_cast<std::uint16_t>(v);
      std::memcpy(p, &w, 2);
      return;
    }
    case TypeKind::Dint:
    case TypeKind::Udint:
    case TypeKind::Dword: {
      const auto d = static_cast<std::uint32_t>(v);
      std::memcpy(p, &d, 4);
      return;
    }
    default:
      std::memcpy(p, &v, 8);
  }
}

}  // namespace

void convert_implicitly(const DataType& from_type, const void* from, const DataType& to_type,
                        void* to) {
  const TypeKind f = from_type.kind(), t = to_type.kind();
  if (f == t && from_type.size() == to_type.size()) {
    from_type.copy(to, from);  // one layout under two names: DT and DATE_AND_TIME
    return;
  }
  if (t == TypeKind::Real || t == TypeKind::Lreal) {
    const double v = f == TypeKind::Real    ? *static_cast<const float*>(from)
                     : f == TypeKind::Lreal ? *static_cast<const double*>(from)
                                            : static_cast<double>(read_integer(f, from));
    if (t == TypeKind::Real)
      *static_cast<float*>(to) = static_cast<float>(v);
    else
      *static_cast<double*>(to) = v;
    return;
  }
  write_integer(t, read_integer(f, from), to);
}

}  // namespace jb::rt
