#include "lexer.hpp"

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

}  // namespace

Result<std::vector<Token>> tokenize(std::string_view s) {
  std::vector<Token> out;
  int line = 1, column = 1;
  std::size_t i = 0;
  auto advance = [&](std::size_t n) {
    for (std::size_t k = 0; k < n && i < s.size(); ++k, ++i) {
      if (s[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
  };
  while (i < s.size()) {
    const char c = s[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      advance(1);
      continue;
    }
    // Comments.
    if (c == '(' && i + 1 < s.size() && s[i + 1] == '*') {
      const int l = line, col = column;
      const auto end = s.find("*)", i + 2);
      if (end == std::string_view::npos) return Error{at(l, col) + "a comment (* is not closed"};
      advance(end + 2 - i);
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '*') {
      const int l = line, col = column;
      const auto end = s.find("*/", i + 2);
      if (end == std::string_view::npos) return Error{at(l, col) + "a comment /* is not closed"};
      advance(end + 2 - i);
      continue;
    }
    if (c == '/' && i + 1 < s.size() && s[i + 1] == '/') {
      while (i < s.size() && s[i] != '\n') advance(1);
      continue;
    }
    Token t;
    t.line = line;
    t.column = column;
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      std::size_t j = i;
      while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
      for (std::size_t k = i; k < j; ++k)
        t.text += static_cast<char>(std::toupper(static_cast<unsigned char>(s[k])));
      t.kind = Tok::Ident;
      advance(j - i);
      if (i < s.size() && s[i] == '#') {
        t.kind = Tok::TypedHash;
        advance(1);
      }
      out.push_back(std::move(t));
      continue;
    }
    if (std::isdigit(static_cast<unsigned char>(c))) {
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
        continue;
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
      continue;
    }
    auto two = [&](char a, char b) { return c == a && i + 1 < s.size() && s[i + 1] == b; };
    Tok k = Tok::End;
    std::size_t n = 1;
    if (two(':', '=')) {
      k = Tok::Assign;
      n = 2;
    } else if (two('.', '.')) {
      k = Tok::Range;
      n = 2;
    } else if (two('*', '*')) {
      k = Tok::Power;
      n = 2;
    } else if (two('<', '>')) {
      k = Tok::Ne;
      n = 2;
    } else if (two('<', '=')) {
      k = Tok::Le;
      n = 2;
    } else if (two('>', '=')) {
      k = Tok::Ge;
      n = 2;
    } else {
      switch (c) {
        case ':':
          k = Tok::Colon;
          break;
        case ';':
          k = Tok::Semicolon;
          break;
        case ',':
          k = Tok::Comma;
          break;
        case '(':
          k = Tok::LParen;
          break;
        case ')':
          k = Tok::RParen;
          break;
        case '+':
          k = Tok::Plus;
          break;
        case '-':
          k = Tok::Minus;
          break;
        case '*':
          k = Tok::Star;
          break;
        case '/':
          k = Tok::Slash;
          break;
        case '&':
          k = Tok::Amp;
          break;
        case '=':
          k = Tok::Eq;
          break;
        case '<':
          k = Tok::Lt;
          break;
        case '>':
          k = Tok::Gt;
          break;
        default:
          return Error{at(line, column) + "unexpected character '" + std::string(1, c) + "'"};
      }
    }
    t.kind = k;
    t.text = std::string(s.substr(i, n));
    advance(n);
    out.push_back(std::move(t));
  }
  Token end;
  end.line = line;
  end.column = column;
  out.push_back(end);
  return out;
}

}  // namespace jb::st
