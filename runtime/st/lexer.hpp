// Structured Text's tokens: identifiers and keywords (case-insensitive, kept upper-cased),
// literals, operators; comments (* *), /* */ and // skipped. Each token knows its line and
// column in the text.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/result.hpp"

namespace jb::st {

enum class Tok : std::uint8_t {
  End,
  Ident,      ///< text upper-cased (keywords too: the parser tells them apart)
  Integer,    ///< an integer literal (decimal or based); `integer`, `text` as written
  Real,       ///< a real literal; `real`
  TypedHash,  ///< `NAME#` before a literal: text is NAME, upper-cased
  String,     ///< 'text': `text` holds it with its $ escapes resolved
  WString,    ///< "text", the same (UTF-8)
  Moment,     ///< what follows T#, TIME#, D#, TOD#, DT# (and their long forms), as written
  Dot,        ///< . (partial access: x.3, x.%X3)
  Percent,    ///< %
  Assign,     ///< :=
  Colon,
  Semicolon,
  Comma,
  LParen,
  RParen,
  LBracket,  ///< [ (an array's index)
  RBracket,
  Range,  ///< ..
  Plus,
  Minus,
  Star,
  Power,  ///< **
  Slash,
  Amp,  ///< &
  Eq,
  Ne,  ///< <>
  Lt,
  Le,
  Gt,
  Ge,
};

struct Token {
  Tok kind = Tok::End;
  std::string text;
  std::uint64_t integer = 0;
  double real = 0.0;
  int line = 1;
  int column = 1;
};

/// The tokens of `text`, ending with Tok::End; an error names the line and column.
Result<std::vector<Token>> tokenize(std::string_view text);

}  // namespace jb::st
