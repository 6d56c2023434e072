#include "iec_literal.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

namespace jb::rt::literal {

std::string upper(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

/// Strips a typed-literal prefix such as `INT#` or `LREAL#` (case-insensitive).
std::string_view strip_type_prefix(std::string_view s) {
  const auto hash = s.find('#');
  if (hash == std::string_view::npos) return s;
  const std::string prefix = upper(s.substr(0, hash));
  // Radix prefixes (16#, 8#, 2#) are not type prefixes.
  if (prefix == "16" || prefix == "8" || prefix == "2") return s;
  if (find_builtin_type(prefix) != nullptr) return s.substr(hash + 1);
  return s;
}

bool parse_integer(std::string_view s, long double& out) {
  s = trim(strip_type_prefix(trim(s)));
  std::string digits;
  int base = 10;
  if (const auto hash = s.find('#'); hash != std::string_view::npos) {
    const std::string_view b = s.substr(0, hash);
    if (b == "16")
      base = 16;
    else if (b == "8")
      base = 8;
    else if (b == "2")
      base = 2;
    else
      return false;
    s = s.substr(hash + 1);
  }
  bool negative = false;
  if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
    negative = s.front() == '-';
    s.remove_prefix(1);
  }
  for (char c : s) {
    if (c != '_') digits += c;
  }
  if (digits.empty()) return false;
  unsigned long long v = 0;
  auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v, base);
  if (ec != std::errc() || ptr != digits.data() + digits.size()) return false;
  out = negative ? -static_cast<long double>(v) : static_cast<long double>(v);
  return true;
}

bool parse_real(std::string_view s, double& out) {
  s = trim(strip_type_prefix(trim(s)));
  std::string digits;
  for (char c : s) {
    if (c != '_') digits += c;
  }
  if (digits.empty()) return false;
  const char* begin = digits.data();
  if (*begin == '+') ++begin;
  auto [ptr, ec] = std::from_chars(begin, digits.data() + digits.size(), out);
  return ec == std::errc() && ptr == digits.data() + digits.size() && std::isfinite(out);
}

/// `T#1h2m3s4ms5us6ns`, `TIME#1.5s`, `t#-10ms`, `T#100` (plain number: milliseconds, as FORTE).
bool parse_time(std::string_view s, std::int64_t& ns) {
  s = trim(s);
  const auto hash = s.find('#');
  if (hash != std::string_view::npos) {
    const std::string prefix = upper(s.substr(0, hash));
    if (prefix != "T" && prefix != "TIME" && prefix != "LT" && prefix != "LTIME") return false;
    s = s.substr(hash + 1);
  }
  bool negative = false;
  if (!s.empty() && s.front() == '-') {
    negative = true;
    s.remove_prefix(1);
  }
  if (s.empty()) return false;
  long double total = 0;
  bool any = false;
  while (!s.empty()) {
    std::size_t i = 0;
    while (i < s.size() &&
           (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.' || s[i] == '_'))
      ++i;
    if (i == 0) return false;
    std::string num;
    for (char c : s.substr(0, i)) {
      if (c != '_') num += c;
    }
    double v = 0;
    auto [ptr, ec] = std::from_chars(num.data(), num.data() + num.size(), v);
    if (ec != std::errc() || ptr != num.data() + num.size()) return false;
    s.remove_prefix(i);
    std::size_t j = 0;
    while (j < s.size() && std::isalpha(static_cast<unsigned char>(s[j]))) ++j;
    const std::string unit = upper(s.substr(0, j));
    s.remove_prefix(j);
    while (!s.empty() && s.front() == '_') s.remove_prefix(1);
    long double scale = 0;
    if (unit == "D")
      scale = 86400e9L;
    else if (unit == "H")
      scale = 3600e9L;
    else if (unit == "M")
      scale = 60e9L;
    else if (unit == "S")
      scale = 1e9L;
    else if (unit == "MS" || unit.empty())
      scale = 1e6L;
    else if (unit == "US")
      scale = 1e3L;
    else if (unit == "NS")
      scale = 1.0L;
    else
      return false;
    total += v * scale;
    any = true;
    if (unit.empty() && !s.empty()) return false;
  }
  if (!any) return false;
  // 64-bit nanoseconds reach about 106 751 days: beyond, the literal is no TIME.
  if (total >= 9.2233720368547758e18L) return false;
  ns = static_cast<std::int64_t>(std::llroundl(negative ? -total : total));
  return true;
}

// ---- DATE, TIME_OF_DAY, DATE_AND_TIME --------------------------------------------------------

constexpr std::int64_t kNsPerDay = 86'400'000'000'000;

/// Days since 1970-01-01 of a proleptic Gregorian date (H. Hinnant's days_from_civil).
std::int64_t days_from_civil(std::int64_t y, unsigned m, unsigned d) {
  y -= m <= 2;
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const auto yoe = static_cast<unsigned>(y - era * 400);
  const unsigned doy = (153 * (m + (m > 2 ? -3 : 9)) + 2) / 5 + d - 1;
  const unsigned doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + static_cast<std::int64_t>(doe) - 719468;
}

void civil_from_days(std::int64_t z, std::int64_t& y, unsigned& m, unsigned& d) {
  z += 719468;
  const std::int64_t era = (z >= 0 ? z : z - 146096) / 146097;
  const auto doe = static_cast<unsigned>(z - era * 146097);
  const unsigned yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
  const unsigned doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
  const unsigned mp = (5 * doy + 2) / 153;
  d = doy - (153 * mp + 2) / 5 + 1;
  m = mp < 10 ? mp + 3 : mp - 9;
  y = static_cast<std::int64_t>(yoe) + era * 400 + (m <= 2);
}

/// Reads an unsigned decimal of at most `max_digits` digits; advances `s`.
bool read_number(std::string_view& s, unsigned max_digits, std::uint64_t& v) {
  std::size_t n = 0;
  v = 0;
  while (n < s.size() && n < max_digits && s[n] >= '0' && s[n] <= '9') v = v * 10 + (s[n++] - '0');
  s.remove_prefix(n);
  return n > 0;
}

bool read_char(std::string_view& s, char c) {
  if (s.empty() || s[0] != c) return false;
  s.remove_prefix(1);
  return true;
}

bool parse_date_part(std::string_view& s, std::int64_t& days) {
  std::uint64_t y = 0, m = 0, d = 0;
  if (!read_number(s, 4, y) || !read_char(s, '-') || !read_number(s, 2, m) || !read_char(s, '-') ||
      !read_number(s, 2, d))
    return false;
  // Nanoseconds since 1970 in 64 bits reach 2262-04-11: later dates do not fit.
  if (m < 1 || m > 12 || d < 1 || y < 1970 || y > 2261) return false;
  static constexpr unsigned kDays[] = {31, 29, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (y % 4 == 0 && y % 100 != 0) || y % 400 == 0;
  if (d > kDays[m - 1] || (m == 2 && d == 29 && !leap)) return false;
  days = days_from_civil(static_cast<std::int64_t>(y), static_cast<unsigned>(m),
                         static_cast<unsigned>(d));
  return true;
}

bool parse_time_of_day_part(std::string_view& s, std::int64_t& ns) {
  std::uint64_t h = 0, mi = 0, sec = 0;
  if (!read_number(s, 2, h) || !read_char(s, ':') || !read_number(s, 2, mi) || !read_char(s, ':') ||
      !read_number(s, 2, sec))
    return false;
  if (h > 23 || mi > 59 || sec > 59) return false;
  std::int64_t frac = 0;
  if (read_char(s, '.')) {
    std::int64_t scale = 100'000'000;
    std::size_t n = 0;
    while (!s.empty() && s[0] >= '0' && s[0] <= '9') {
      if (n++ < 9) {
        frac += (s[0] - '0') * scale;
        scale /= 10;
      }
      s.remove_prefix(1);
    }
    if (n == 0) return false;
  }
  ns = ((static_cast<std::int64_t>(h) * 60 + static_cast<std::int64_t>(mi)) * 60 +
        static_cast<std::int64_t>(sec)) *
           1'000'000'000 +
       frac;
  return true;
}

bool parse_calendar(DataType::Calendar c, std::string_view s, void* p) {
  using C = DataType::Calendar;
  // The type prefix (D#, DATE#, LD#, LDATE#, TOD#, ..., DT#, DATE_AND_TIME#, LDT#), if any.
  if (const auto hash = s.find('#'); hash != std::string_view::npos) {
    const std::string prefix = upper(s.substr(0, hash));
    static const std::pair<const char*, C> kPrefixes[] = {
        {"D", C::Date},          {"DATE", C::Date},
        {"LD", C::Date},         {"LDATE", C::Date},
        {"TOD", C::TimeOfDay},   {"TIME_OF_DAY", C::TimeOfDay},
        {"LTOD", C::TimeOfDay},  {"LTIME_OF_DAY", C::TimeOfDay},
        {"DT", C::DateAndTime},  {"DATE_AND_TIME", C::DateAndTime},
        {"LDT", C::DateAndTime}, {"LDATE_AND_TIME", C::DateAndTime}};
    bool known = false;
    for (const auto& [name, kind] : kPrefixes) known = known || (prefix == name && kind == c);
    if (!known) return false;
    s.remove_prefix(hash + 1);
  }
  // A bare integer: the nanoseconds themselves (what FORTE boot files may carry).
  if (!s.empty() && s.find_first_not_of("0123456789") == std::string_view::npos)
    return parse_int_into<std::uint64_t>(s, p);
  std::int64_t days = 0, ns = 0;
  switch (c) {
    case C::Date:
      if (!parse_date_part(s, days)) return false;
      break;
    case C::TimeOfDay:
      if (!parse_time_of_day_part(s, ns)) return false;
      break;
    case C::DateAndTime:
      if (!parse_date_part(s, days) || !read_char(s, '-') || !parse_time_of_day_part(s, ns))
        return false;
      break;
    case C::None:
      return false;
  }
  if (!s.empty()) return false;
  *static_cast<std::uint64_t*>(p) = static_cast<std::uint64_t>(days * kNsPerDay + ns);
  return true;
}

std::string format_calendar(DataType::Calendar c, const void* p) {
  using C = DataType::Calendar;
  const std::uint64_t v = *static_cast<const std::uint64_t*>(p);
  const auto days = static_cast<std::int64_t>(v / static_cast<std::uint64_t>(kNsPerDay));
  const auto ns = static_cast<std::int64_t>(v % static_cast<std::uint64_t>(kNsPerDay));
  char buf[64];
  std::string date;
  if (c != C::TimeOfDay) {
    std::int64_t y = 0;
    unsigned m = 0, d = 0;
    civil_from_days(days, y, m, d);
    std::snprintf(buf, sizeof buf, "%04lld-%02u-%02u", static_cast<long long>(y), m, d);
    date = buf;
  }
  std::string tod;
  if (c != C::Date) {
    const std::int64_t sec = ns / 1'000'000'000;
    std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld", static_cast<long long>(sec / 3600),
                  static_cast<long long>(sec / 60 % 60), static_cast<long long>(sec % 60));
    tod = buf;
    if (const std::int64_t frac = ns % 1'000'000'000; frac != 0) {
      std::snprintf(buf, sizeof buf, ".%09lld", static_cast<long long>(frac));
      std::string f = buf;
      while (f.back() == '0') f.pop_back();
      tod += f;
    }
  }
  switch (c) {
    case C::Date:
      return "D#" + date;
    case C::TimeOfDay:
      return "TOD#" + tod;
    default:
      return "DT#" + date + "-" + tod;
  }
}

std::string format_time(std::int64_t value) {
  std::string out = "T#";
  // The magnitude unsigned: -INT64_MIN has no int64 (a wrapped TIME can be it).
  auto ns = static_cast<std::uint64_t>(value);
  if (value < 0) {
    out += '-';
    ns = 0 - ns;
  }
  if (ns == 0) return out + "0ms";
  struct Unit {
    std::uint64_t ns;
    const char* name;
  };
  static constexpr Unit units[] = {
      {86400000000000LL, "d"}, {3600000000000LL, "h"}, {60000000000LL, "m"}, {1000000000LL, "s"},
      {1000000LL, "ms"},       {1000LL, "us"},         {1LL, "ns"}};
  for (const auto& u : units) {
    if (ns >= u.ns) {
      out += std::to_string(ns / u.ns) + u.name;
      ns %= u.ns;
    }
  }
  return out;
}

/// IEC string literal: 'text' with $ escapes ($$, $', $L, $N, $P, $R, $T, $hh).
bool parse_string(std::string_view s, std::string& out, char quote) {
  s = trim(strip_type_prefix(trim(s)));
  if (s.size() < 2 || s.front() != quote || s.back() != quote) {
    // FORTE accepts an unquoted parameter value as the text itself.
    out.assign(s);
    return true;
  }
  s = s.substr(1, s.size() - 2);
  out.clear();
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '$') {
      out += s[i];
      continue;
    }
    if (++i >= s.size()) return false;
    switch (std::toupper(static_cast<unsigned char>(s[i]))) {
      case '$':
        out += '$';
        break;
      case '\'':
        out += '\'';
        break;
      case '"':
        out += '"';
        break;
      case 'L':
      case 'N':
        out += '\n';
        break;
      case 'P':
        out += '\f';
        break;
      case 'R':
        out += '\r';
        break;
      case 'T':
        out += '\t';
        break;
      default: {
        // $hh in a STRING is a byte; $hhhh in a WSTRING a character, kept as its UTF-8 (as the
        // ST lexer reads both).
        const std::size_t digits = quote == '"' ? 4 : 2;
        if (i + digits > s.size()) return false;
        unsigned v = 0;
        auto [p, ec] = std::from_chars(s.data() + i, s.data() + i + digits, v, 16);
        if (ec != std::errc() || p != s.data() + i + digits) return false;
        if (digits == 4)
          out += utf8_of_wchar(static_cast<std::uint16_t>(v));
        else
          out += static_cast<char>(v);
        i += digits - 1;
      }
    }
  }
  return true;
}

std::string format_string(const std::string& s, char quote) {
  std::string out(1, quote);
  for (char c : s) {
    if (c == '$')
      out += "$$";
    else if (c == quote)
      out += std::string("$") + quote;
    else if (c == '\n')
      out += "$N";
    else if (c == '\r')
      out += "$R";
    else if (c == '\t')
      out += "$T";
    else
      out += c;
  }
  return out + quote;
}

/// A CHAR as its literal: 'a', with $ escapes for the quote, $ and what does not print.
std::string format_char(std::uint8_t c) {
  if (c == '$' || c == '\'') return std::string("'$") + static_cast<char>(c) + "'";
  if (c < 0x20 || c > 0x7E) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "'$%02X'", static_cast<unsigned>(c));
    return buf;
  }
  return std::string("'") + static_cast<char>(c) + "'";
}

/// A WCHAR as its literal: "a", or "$00E9" (its code unit in hex) for what is not printable ASCII.
std::string format_wchar(std::uint16_t c) {
  if (c == '$' || c == '"') return std::string("\"$") + static_cast<char>(c) + "\"";
  if (c < 0x20 || c > 0x7E) {
    char buf[12];
    std::snprintf(buf, sizeof buf, "\"$%04X\"", static_cast<unsigned>(c));
    return buf;
  }
  return std::string("\"") + static_cast<char>(c) + "\"";
}

/// One character from its literal (CHAR#'a', 'a', '$41'; WCHAR#"a", "$00E9", or one UTF-8
/// character of the BMP): false if it is not exactly one character of the type.
bool parse_character(std::string_view s, bool wide, std::uint16_t& out) {
  s = trim(strip_type_prefix(trim(s)));
  const char quote = wide ? '"' : '\'';
  if (wide && s.size() == 7 && s.front() == quote && s.back() == quote && s[1] == '$') {
    unsigned v = 0;
    auto [p, ec] = std::from_chars(s.data() + 2, s.data() + 6, v, 16);
    if (ec == std::errc() && p == s.data() + 6) {
      if (v >= 0xD800 && v <= 0xDFFF) return false;  // half of a pair: no character alone
      out = static_cast<std::uint16_t>(v);
      return true;
    }
  }
  if (s.size() < 2 || s.front() != quote || s.back() != quote) return false;
  std::string text;
  if (!parse_string(s, text, quote) || text.empty()) return false;
  if (!wide) {
    if (text.size() != 1) return false;
    out = static_cast<unsigned char>(text[0]);
    return true;
  }
  const auto unit = wchar_of_utf8(text);
  if (!unit) return false;
  out = *unit;
  return true;
}

std::string format_real(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

/// Splits `[a, b, (c, d)]` or `(x := 1, y := 2)` at top-level commas.
bool split_aggregate(std::string_view s, char open, char close,
                     std::vector<std::string_view>& parts) {
  s = trim(s);
  if (s.size() < 2 || s.front() != open || s.back() != close) return false;
  s = s.substr(1, s.size() - 2);
  parts.clear();
  if (trim(s).empty()) return true;
  int depth = 0;
  char quote = 0;  // the quote of the string literal we are in ('text' or "text"), or none
  std::size_t start = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (quote != 0) {
      if (c == '$')
        ++i;  // an escape: $$, $' or $" (or $hh, whose digits are no quote) stays in the text
      else if (c == quote)
        quote = 0;
      continue;
    }
    if (c == '\'' || c == '"') {
      quote = c;
      continue;
    }
    if (c == '[' || c == '(') ++depth;
    if (c == ']' || c == ')') --depth;
    if (c == ',' && depth == 0) {
      parts.push_back(trim(s.substr(start, i - start)));
      start = i + 1;
    }
  }
  parts.push_back(trim(s.substr(start)));
  return depth == 0 && quote == 0;
}

}  // namespace jb::rt::literal
