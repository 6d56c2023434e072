#include "lexer.hpp"

#include "jointblocks/runtime/data_type.hpp"

#include <cctype>
#include <charconv>
#include <cstdlib>

namespace jb::st {

namespace {

std::string at(int line, int column) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column) + ": ";
}

int digit_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return 99;
}

/// Prefixes whose literal is a duration or a date: its text runs to the first character that
/// cannot be in one.
bool moment_prefix(const std::string& p, bool& date) {
  static const char* const kTimes[] = {"T", "TIME", "LT", "LTIME"};
  static const char* const kDates[] = {"D",   "DATE",          "LD",           "LDATE",
                                       "TOD", "LTOD",          "DT",           "TIME_OF_DAY",
                                       "LDT", "DATE_AND_TIME", "LTIME_OF_DAY", "LDATE_AND_TIME"};
  for (const char* t : kTimes)
    if (p == t) {
      date = false;
      return true;
    }
  for (const char* d : kDates)
    if (p == d) {
      date = true;
      return true;
    }
  return false;
}

/// The lexer's state: where it is in the text (index, line, column) and the tokens so far. Each
/// kind of token has a function of its own; tokenize() picks one by the first character.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : s(text) {}
  Result<std::vector<Token>> run();

 private:
  void advance(std::size_t n) {
    for (std::size_t k = 0; k < n && i < s.size(); ++k, ++i) {
      if (s[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
  }
  /// White space and comments at i: skipped (true), or nothing to skip (false).
  Result<bool> skip();
  /// An identifier or keyword (upper-cased), a typed literal's prefix, a duration or date.
  Result<bool> word(Token t);
  /// A STRING ('...') or WSTRING ("...") literal with the standard's escapes.
  Result<bool> string_literal(Token t);
  /// An integer (decimal or 2#, 8#, 16#) or a real literal.
  Result<bool> number(Token t);
  /// An operator or a punctuation mark.
  Result<bool> symbol(Token t);

  std::string_view s;
  std::size_t i = 0;
  int line = 1, column = 1;
  std::vector<Token> out;
};

Result<bool> Lexer::skip() {
  const char c = s[i];
  if (std::isspace(static_cast<unsigned char>(c))) {
    advance(1);
    return true;
  }
  if (c == '(' && i + 1 < s.size() && s[i + 1] == '*') {
    const int l = line, col = column;
    const auto end = s.find("*)", i + 2);
    if (end == std::string_view::npos) return Error{at(l, col) + "a comment (* is not closed"};
    advance(end + 2 - i);
    return true;
  }
  if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
    const int l = line, col = column;
    const auto end = s.find("*/", i + 2);
    if (end == std::string_view::npos) return Error{at(l, col) + "a comment /* is not closed"};
    advance(end + 2 - i);
    return true;
  }
  if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
    while (i < s.size() && s[i] != '\n') advance(1);
    return true;
  }
  return false;
}

Result<bool> Lexer::word(Token t) {
  std::size_t j = i;
  while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
  for (std::size_t k = i; k < j; ++k)
    t.text += static_cast<char>(std::toupper(static_cast<unsigned char>(s[k])));
  t.kind = Tok::Ident;
  advance(j - i);
  if (i < s.size() && s[i] == '#') {
    t.kind = Tok::TypedHash;
    advance(1);
    bool date = false;
    if (moment_prefix(t.text, date)) {
      // T#1h2m30s500ms, T#-5s, D#2024-01-31, TOD#12:30:15.25, DT#2024-01-31-12:30:15.25:
      // one token, parsed by the runtime as a port's value is.
      Token m;
      m.kind = Tok::Moment;
      m.line = line;
      m.column = column;
      std::size_t k = i;
      if (!date && k < s.size() && (s[k] == '-' || s[k] == '+')) ++k;
      while (k < s.size() && (std::isalnum(static_cast<unsigned char>(s[k])) || s[k] == '_' ||
                              s[k] == '.' || (date && (s[k] == '-' || s[k] == ':'))))
        ++k;
      m.text = std::string(s.substr(i, k - i));
      out.push_back(std::move(t));
      advance(k - i);
      out.push_back(std::move(m));
      return true;
    }
  }
  out.push_back(std::move(t));
  return true;
}

Result<bool> Lexer::string_literal(Token t) {
  // A string: $$, $', $", $L, $N, $P, $R, $T and $hh ($hhhh in a WSTRING) as the standard's.
  const char c = s[i];
  // A string: $$, $', $", $L, $N, $P, $R, $T and $hh ($hhhh in a WSTRING) as the standard's.
  const bool wide = c == '"';
  const int width = wide ? 4 : 2;
  std::size_t j = i + 1;
  std::string text;
  bool closed = false;
  while (j < s.size()) {
    const char d = s[j];
    if (d == c) {
      closed = true;
      ++j;
      break;
    }
    if (d == '\n') return Error{at(line, column) + "a string is not closed on its line"};
    if (d != '$') {
      text += d;
      ++j;
      continue;
    }
    if (j + 1 >= s.size()) break;
    const char e = static_cast<char>(std::toupper(static_cast<unsigned char>(s[j + 1])));
    const char* simple = "$$''\"\"L\nN\nP\fR\rT\t";
    bool done = false;
    for (const char* p = simple; *p; p += 2)
      if (e == p[0]) {
        text += p[1];
        j += 2;
        done = true;
        break;
      }
    if (done) continue;
    unsigned cp = 0;
    for (int k = 0; k < width; ++k) {
      const std::size_t q = j + 1 + static_cast<std::size_t>(k);
      if (q >= s.size() || digit_value(s[q]) > 15)
        return Error{at(line, column) + "'$" + std::string(1, s[j + 1]) +
                     "' is not an escape of a string ($$, $', $\", $L, $N, $P, $R, $T or $" +
                     (wide ? "hhhh" : "hh") + ")"};
      cp = cp * 16 + static_cast<unsigned>(digit_value(s[q]));
    }
    if (wide)
      text += rt::utf8_of_wchar(static_cast<std::uint16_t>(cp));  // as a port's value reads
    else
      text += static_cast<char>(cp);
    j += 1 + static_cast<std::size_t>(width);
  }
  if (!closed) return Error{at(line, column) + "a string is not closed"};
  t.kind = wide ? Tok::WString : Tok::String;
  t.text = std::move(text);
  advance(j - i);
  out.push_back(std::move(t));
  return true;
}

Result<bool> Lexer::number(Token t) {
  std::size_t j = i;
  std::string digits;
  while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '_')) {
    if (s[j] != '_') digits += s[j];
    ++j;
  }
  if (j < s.size() && s[j] == '#') {
    // A based literal: 2#, 8# or 16#.
    const int base = std::atoi(digits.c_str());
    if (base != 2 && base != 8 && base != 16)
      return Error{at(line, column) + "base " + digits + " is none of 2, 8, 16"};
    ++j;
    std::uint64_t v = 0;
    bool any = false;
    while (j < s.size() && (digit_value(s[j]) < base || s[j] == '_')) {
      if (s[j] != '_') {
        const auto d = static_cast<std::uint64_t>(digit_value(s[j]));
        if (v > (UINT64_MAX - d) / static_cast<std::uint64_t>(base))
          return Error{at(line, column) + "the literal does not fit 64 bits"};
        v = v * static_cast<std::uint64_t>(base) + d;
        any = true;
      }
      ++j;
    }
    if (!any) return Error{at(line, column) + "a based literal without digits"};
    t.kind = Tok::Integer;
    t.integer = v;
    t.text = std::string(s.substr(i, j - i));
    advance(j - i);
    out.push_back(std::move(t));
    return true;
  }
  bool real = false;
  if (j + 1 < s.size() && s[j] == '.' && std::isdigit(static_cast<unsigned char>(s[j + 1]))) {
    real = true;
    digits += '.';
    ++j;
    while (j < s.size() && (std::isdigit(static_cast<unsigned char>(s[j])) || s[j] == '_')) {
      if (s[j] != '_') digits += s[j];
      ++j;
    }
  }
  if (j < s.size() && (s[j] == 'e' || s[j] == 'E')) {
    std::size_t k = j + 1;
    if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
    if (k < s.size() && std::isdigit(static_cast<unsigned char>(s[k]))) {
      real = true;
      digits += 'e';
      digits.append(s.substr(j + 1, k - j - 1));
      j = k;
      while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) digits += s[j++];
    }
  }
  if (real) {
    t.kind = Tok::Real;
    t.real = std::strtod(digits.c_str(), nullptr);
  } else {
    t.kind = Tok::Integer;
    const auto r = std::from_chars(digits.data(), digits.data() + digits.size(), t.integer);
    if (r.ec != std::errc())
      return Error{at(line, column) + "the literal " + digits + " does not fit 64 bits"};
  }
  t.text = std::string(s.substr(i, j - i));
  advance(j - i);
  out.push_back(std::move(t));
  return true;
}

Result<bool> Lexer::symbol(Token t) {
  // The two-character ones first.
  static constexpr struct {
    char a, b;
    Tok kind;
  } kPairs[] = {{':', '=', Tok::Assign}, {'.', '.', Tok::Range}, {'*', '*', Tok::Power},
                {'<', '>', Tok::Ne},     {'<', '=', Tok::Le},    {'>', '=', Tok::Ge}};
  static constexpr struct {
    char c;
    Tok kind;
  } kSingles[] = {{':', Tok::Colon},  {';', Tok::Semicolon}, {',', Tok::Comma},
                  {'(', Tok::LParen}, {'[', Tok::LBracket},  {']', Tok::RBracket},
                  {')', Tok::RParen}, {'+', Tok::Plus},      {'-', Tok::Minus},
                  {'*', Tok::Star},   {'/', Tok::Slash},     {'&', Tok::Amp},
                  {'=', Tok::Eq},     {'<', Tok::Lt},        {'>', Tok::Gt},
                  {'.', Tok::Dot},    {'%', Tok::Percent}};
  const char c = s[i];
  Tok k = Tok::End;
  std::size_t n = 0;
  for (const auto& p : kPairs)
    if (c == p.a && i + 1 < s.size() && s[i + 1] == p.b) {
      k = p.kind;
      n = 2;
      break;
    }
  if (n == 0)
    for (const auto& p : kSingles)
      if (c == p.c) {
        k = p.kind;
        n = 1;
        break;
      }
  if (n == 0) return Error{at(line, column) + "unexpected character '" + std::string(1, c) + "'"};
  t.kind = k;
  t.text = std::string(s.substr(i, n));
  advance(n);
  out.push_back(std::move(t));
  return true;
}

Result<std::vector<Token>> Lexer::run() {
  while (i < s.size()) {
    auto skipped = skip();
    if (!skipped) return skipped.error();
    if (*skipped) continue;
    const char c = s[i];
    Token t;
    t.line = line;
    t.column = column;
    Result<bool> r = (std::isalpha(static_cast<unsigned char>(c)) || c == '_') ? word(std::move(t))
                     : (c == '\'' || c == '"')                     ? string_literal(std::move(t))
                     : std::isdigit(static_cast<unsigned char>(c)) ? number(std::move(t))
                                                                   : symbol(std::move(t));
    if (!r) return r.error();
  }
  Token end;
  end.line = line;
  end.column = column;
  out.push_back(end);
  return std::move(out);
}

}  // namespace

Result<std::vector<Token>> tokenize(std::string_view s) {
  return Lexer(s).run();
}

}  // namespace jb::st
