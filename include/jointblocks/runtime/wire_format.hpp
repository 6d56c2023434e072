// The fixed binary layout of a runtime value, for messages between processes. Elementary values
// are their bytes in little-endian order (the byte order of every target this builds for; a
// static_assert says so), BOOL one byte (0 or 1), TIME and the date types 8 bytes; STRING and
// WSTRING a 4-byte length and at most kMaxWireString bytes; arrays element by element, structs
// field by field. Every type has a fixed largest encoding (wire_capacity), so a message buffer is
// sized once when a connection is made and nothing is allocated per message.
#pragma once

#include <cstddef>
#include <span>

#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt {

/// The longest string a message carries; a longer one is not sent (encode fails).
inline constexpr std::size_t kMaxWireString = 1024;

/// The most bytes `type`'s encoding takes.
std::size_t wire_capacity(const DataType& type);

/// Writes `value` at the front of `out`; the bytes written, or 0 if it does not fit or a string
/// is longer than kMaxWireString (a value's encoding is never empty).
std::size_t encode_value(const DataType& type, const void* value, std::span<std::byte> out);

enum class DecodeError : std::uint8_t {
  None,
  Truncated,   ///< the message ends inside the value
  BadBool,     ///< a BOOL byte other than 0 or 1
  TooLong,     ///< a string length over kMaxWireString
  NotANumber,  ///< a REAL/LREAL that is NaN or infinite (refused when asked)
};

struct Decoded {
  std::size_t used = 0;
  DecodeError error = DecodeError::None;
};

/// Reads a value of `type` from the front of `in` into `value` (constructed). With
/// `finite_only`, a NaN or infinite REAL/LREAL anywhere in it is an error. On an error `value`
/// may hold part of the message: decode into scratch storage first where that matters.
Decoded decode_value(const DataType& type, std::span<const std::byte> in, void* value,
                     bool finite_only = false);

}  // namespace jb::rt
