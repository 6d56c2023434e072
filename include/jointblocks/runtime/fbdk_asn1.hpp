// FORTE's `fbdk` encoding of IEC 61131-3 values: the ASN.1 (ISO/IEC 8825) subset of the IEC 61499
// Compliance Profile for Feasibility Demonstrations, byte for byte as FORTE 3's fbdkasn1layer
// writes and reads it. It carries PUBLISH/SUBSCRIBE and CLIENT/SERVER data of an
// `fbdk[].ip[...]` ID and the management requests of the 4diac IDE (docs/ide.md).
//
// A data point is a tag byte (application class, 0x40 + the type's number) and its value, big
// endian: BOOL is its tag alone (0x41 TRUE, 0x40 FALSE); TIME and LTIME are microseconds in 8
// bytes; the dates and times of day are FORTE's 8-byte nanoseconds; STRING a 2-byte length and
// its bytes; WSTRING a 2-byte count of UTF-16 code units and the units; an ARRAY (0x76) its count,
// then either one tag and the elements' values, or, for BOOL, each element's tag; a STRUCT (0x61)
// its members' values, a BOOL member as its tag. A message of no values is ASN.1 NULL (0x05).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt::fbdk {

inline constexpr std::uint8_t kNull = 0x05;             ///< a message with no data points
inline constexpr std::uint8_t kStringTag = 0x50;        ///< STRING
inline constexpr std::size_t kMaxString = 0xFFFF;       ///< a 2-byte length
inline constexpr std::size_t kMaxMessageString = 1024;  ///< longest string a block's message holds

/// The tag of a data point of `type` (for BOOL, the TRUE tag); nothing for a type the encoding has
/// no tag for (ANY, an unresolved type).
std::optional<std::uint8_t> tag_of(const DataType& type);

/// The most bytes a data point of `type` takes when its strings hold at most kMaxMessageString
/// bytes (a WSTRING's: that many UTF-16 units): a block's message buffer is sized once from it.
std::size_t capacity(const DataType& type);

/// Writes one data point (tag and value) at the front of `out`: the bytes written, or 0 if it does
/// not fit, a string is longer than `max_string`, or the type has no encoding.
std::size_t encode_point(const DataType& type, const void* value, std::span<std::byte> out,
                         std::size_t max_string = kMaxMessageString);

enum class Asn1Error : std::uint8_t {
  None,
  Truncated,    ///< the message ends inside the data point
  WrongTag,     ///< the tag is not the one of the receiving type (the text names both)
  BadLength,    ///< an ARRAY's count is not the receiving array's length
  BadText,      ///< a WSTRING that is not UTF-16, or a STRING longer than allowed
  Unsupported,  ///< the receiving type has no encoding
  OutOfRange,   ///< a TIME whose microseconds do not fit the nanoseconds it is kept in
};

struct Asn1Decoded {
  std::size_t used = 0;
  Asn1Error error = Asn1Error::None;
  std::uint8_t tag = 0;  ///< with WrongTag: the tag that came
};

/// Reads one data point of `type` from the front of `in` into `value` (constructed). On an error
/// `value` may hold part of it.
Asn1Decoded decode_point(const DataType& type, std::span<const std::byte> in, void* value,
                         std::size_t max_string = kMaxString);

/// The name of the type whose tag is `tag` ("DINT", "ARRAY", "STRUCT"), for messages; "tag 0xNN"
/// if none.
std::string tag_name(std::uint8_t tag);

/// A STRING data point (the management protocol's frames): appended to `out`; false if longer
/// than kMaxString.
bool append_string(std::string_view text, std::vector<std::byte>& out);
/// Reads a STRING data point from the front of `in`: its text and the bytes used, or nothing
/// with `error` set (Truncated: more bytes are needed).
struct StringPoint {
  std::string text;
  std::size_t used = 0;
  Asn1Error error = Asn1Error::None;
};
StringPoint read_string(std::span<const std::byte> in);

}  // namespace jb::rt::fbdk
