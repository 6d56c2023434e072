#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt {

std::optional<std::uint16_t> wchar_of_utf8(std::string_view bytes) {
  if (bytes.empty()) return std::nullopt;
  const auto b = static_cast<unsigned char>(bytes[0]);
  if (b < 0x80) {
    if (bytes.size() != 1) return std::nullopt;
    return b;
  }
  // One UTF-8 sequence of two or three bytes: a code point of the BMP, as a WCHAR holds.
  const std::size_t n = (b & 0xE0) == 0xC0 ? 2 : (b & 0xF0) == 0xE0 ? 3 : 0;
  if (n == 0 || bytes.size() != n) return std::nullopt;
  std::uint32_t cp = n == 2 ? (b & 0x1Fu) : (b & 0x0Fu);
  for (std::size_t k = 1; k < n; ++k) {
    const auto c = static_cast<unsigned char>(bytes[k]);
    if ((c & 0xC0) != 0x80) return std::nullopt;
    cp = (cp << 6) | (c & 0x3Fu);
  }
  if (cp < (n == 2 ? 0x80u : 0x800u) || (cp >= 0xD800 && cp <= 0xDFFF)) return std::nullopt;
  return static_cast<std::uint16_t>(cp);
}

std::string utf8_of_wchar(std::uint16_t unit) {
  std::uint32_t cp = unit;
  if (cp >= 0xD800 && cp <= 0xDFFF) cp = 0xFFFD;
  std::string out;
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
  return out;
}

}  // namespace jb::rt
