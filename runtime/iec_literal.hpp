// IEC 61131-3 literals of the elementary types, read and written (DataType::parse and format):
// numbers with their bases and digit separators, durations, dates and times of day, strings with
// their $ escapes, characters, and the brackets of arrays and structs. Private to the runtime.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt::literal {

std::string upper(std::string_view s);
std::string_view trim(std::string_view s);
std::string_view strip_type_prefix(std::string_view s);
bool parse_integer(std::string_view s, long double& out);
bool parse_real(std::string_view s, double& out);
bool parse_time(std::string_view s, std::int64_t& ns);
bool parse_calendar(DataType::Calendar c, std::string_view s, void* p);
std::string format_calendar(DataType::Calendar c, const void* p);
std::string format_time(std::int64_t value);
bool parse_string(std::string_view s, std::string& out, char quote);
std::string format_string(const std::string& s, char quote);
std::string format_char(std::uint8_t c);
std::string format_wchar(std::uint16_t c);
bool parse_character(std::string_view s, bool wide, std::uint16_t& out);
std::string format_real(double v);
bool split_aggregate(std::string_view s, char open, char close,
                     std::vector<std::string_view>& parts);

template <class T>
bool parse_int_into(std::string_view s, void* p) {
  long double v = 0;
  if (!parse_integer(s, v)) return false;
  if (v < static_cast<long double>(std::numeric_limits<T>::min()) ||
      v > static_cast<long double>(std::numeric_limits<T>::max())) {
    return false;
  }
  *static_cast<T*>(p) = static_cast<T>(v);
  return true;
}

template <class T>
std::string int_to_string(const void* p) {
  return std::to_string(*static_cast<const T*>(p));
}

}  // namespace jb::rt::literal
