// The Structured Text compiler's parser and type checker: the class, and what its parts share.
// Its methods are in compiler.cpp (the frame of an algorithm, names and places), compile_statements
// (statements), compile_expressions (operators, literals, typing) and compile_calls (the standard
// functions, which the IEC 61131-3 function blocks run). Private to the engine.
#pragma once

// Structured Text to the operation tree (operations.hpp): a recursive-descent parser that types
// every expression as it builds it, so that each error is found at load time and named by line
// and column, and what runs is only the typed operations.
#include <algorithm>
#include <cctype>
#include <functional>
#include <memory>
#include <optional>

#include "bcd.hpp"
#include "elements.hpp"
#include "jointblocks/runtime/limits.hpp"
#include "jointblocks/runtime/value.hpp"
#include "jointblocks/st/program.hpp"
#include "lexer.hpp"
#include "operations.hpp"
#include "string_ops.hpp"
#include "typed_nodes.hpp"

namespace jb::st {

struct TypeName {
  const char* name;
  TypeKind kind;
};
constexpr TypeName kTypes[] = {
    {"BOOL", TypeKind::Bool},
    {"SINT", TypeKind::Sint},
    {"INT", TypeKind::Int},
    {"DINT", TypeKind::Dint},
    {"LINT", TypeKind::Lint},
    {"USINT", TypeKind::Usint},
    {"UINT", TypeKind::Uint},
    {"UDINT", TypeKind::Udint},
    {"ULINT", TypeKind::Ulint},
    {"BYTE", TypeKind::Byte},
    {"WORD", TypeKind::Word},
    {"DWORD", TypeKind::Dword},
    {"LWORD", TypeKind::Lword},
    {"REAL", TypeKind::Real},
    {"LREAL", TypeKind::Lreal},
    {"TIME", TypeKind::Time},
    {"LTIME", TypeKind::Time},
    {"STRING", TypeKind::String},
    {"WSTRING", TypeKind::Wstring},
    // The first name of each is the one messages use.
    {"DATE", kDate},
    {"LDATE", kDate},
    {"TIME_OF_DAY", kTimeOfDay},
    {"TOD", kTimeOfDay},
    {"LTOD", kTimeOfDay},
    {"LTIME_OF_DAY", kTimeOfDay},
    {"DATE_AND_TIME", kDateAndTime},
    {"DT", kDateAndTime},
    {"LDT", kDateAndTime},
    {"LDATE_AND_TIME", kDateAndTime},
    {"CHAR", kChar},
    {"WCHAR", kWchar},
};

/// Literal prefixes that are not type names (T#1s, D#2024-01-31).
inline std::optional<TypeKind> prefix_named(std::string_view n) {
  if (n == "T" || n == "LT") return TypeKind::Time;
  if (n == "D" || n == "LD") return kDate;
  return std::nullopt;
}

inline std::optional<TypeKind> type_named(std::string_view n) {
  for (const auto& t : kTypes)
    if (n == t.name) return t.kind;
  return std::nullopt;
}

inline const char* name_of(TypeKind k) {
  for (const auto& t : kTypes)
    if (t.kind == k) return t.name;
  return "?";
}

inline bool numeric(TypeKind t) {
  return is_int(t) || is_real(t);
}

/// The standard's implicit conversions (IEC 61131-3 Ed. 3, table 11): to a type that holds
/// every value of the other, within the same kind (integers to reals where exact).
inline bool implicit(TypeKind from, TypeKind to) {
  if (from == to) return true;
  const int wf = width(from), wt = width(to);
  if (is_signed_int(from)) {
    if (is_signed_int(to)) return wt >= wf;
    if (to == TypeKind::Real) return wf <= 16;
    if (to == TypeKind::Lreal) return wf <= 32;
    return false;
  }
  if (is_unsigned_int(from)) {
    if (is_unsigned_int(to)) return wt >= wf;
    if (is_signed_int(to)) return wt > wf;
    if (to == TypeKind::Real) return wf <= 16;
    if (to == TypeKind::Lreal) return wf <= 32;
    return false;
  }
  if (from == TypeKind::Real) return to == TypeKind::Lreal;
  if (is_bits(from)) return is_bits(to) && wt >= wf;
  if (from == TypeKind::Bool) return is_bits(to);
  return false;
}

/// Whether the integer `v` (as written, in 64 bits) is a value of `t`.
inline bool fits(TypeKind t, std::int64_t v, bool negative_literal) {
  if (is_real(t)) return true;
  // Written as a number, none of these is a value of its type (a character, a text, a moment).
  if (is_char(t) || is_string(t) || is_calendar(t) || t == TypeKind::Time) return false;
  if (t == TypeKind::Bool) return v == 0 || v == 1;
  if (is_unsigned_int(t) || is_bits(t)) {
    if (negative_literal) return false;
    const int w = width(t);
    return w == 64 || static_cast<std::uint64_t>(v) < (std::uint64_t{1} << w);
  }
  if (t == TypeKind::Lint) return negative_literal || v >= 0;
  const std::int64_t lo = -(std::int64_t{1} << (width(t) - 1));
  const std::int64_t hi = (std::int64_t{1} << (width(t) - 1)) - 1;
  return v >= lo && v <= hi;
}

/// An expression as the parser holds it: typed, or a literal that takes the type its use asks
/// for (as the IDE's ANY_INT and ANY_REAL literals do).
struct Expr {
  /// AnyInt/AnyReal: a literal. Deferred: a call on literals only (MIN(1, 2), SEL(b, 0, 1)),
  /// built for the type its use asks for.
  enum class Lit : std::uint8_t { None, AnyInt, AnyReal, Deferred };
  NodePtr node;  ///< null for a literal
  Lit lit = Lit::None;
  std::int64_t iv = 0;
  bool negative = false;  ///< an AnyInt below zero (iv holds it)
  double dv = 0.0;
  std::function<Result<NodePtr>(TypeKind)> build;  ///< Deferred
  TypeKind deferred_type = TypeKind::Lint;         ///< Deferred, where nothing asks for one
  int line = 0, column = 0;
  TypeKind type() const {
    if (lit == Lit::Deferred) return deferred_type;
    return lit == Lit::AnyInt ? TypeKind::Lint : lit == Lit::AnyReal ? TypeKind::Lreal : node->type;
  }
};

/// The parser and type checker (one pass).
class Compiler {
 public:
  Compiler(std::vector<Token> tokens, const Scope& scope) : t_(std::move(tokens)), scope_(scope) {}

  Result<Code> algorithm();

  Result<Condition> condition();

 private:
  // ---- tokens ---------------------------------------------------------------------------------
  const Token& peek(std::size_t ahead = 0) const { return t_[std::min(p_ + ahead, t_.size() - 1)]; }
  bool is_word(const char* w, std::size_t ahead = 0) const;
  static std::string where(const Token& t);
  Error fail(const std::string& expected) const;
  Error error_at(const Token& t, const std::string& what) const { return Error{where(t) + what}; }
  Error error_at(const Expr& e, const std::string& what) const;
  bool accept(Tok k);
  Result<bool> expect(Tok k, const char* what);
  Result<bool> expect_word(const char* w);
  static bool keyword(const std::string& w);

  // ---- variables ------------------------------------------------------------------------------
  struct Var {
    TypeKind type;
    void* storage;
    const rt::DataType* data_type = nullptr;  ///< arrays and structs (null for a temporary)
    bool read_only = false;                   ///< Scope::Variable::read_only
  };
  std::optional<Var> variable(const std::string& name) const;
  /// The variable named at the current token: a name, or an adapter's port `Plug.Port` (a
  /// variable of that whole name), whose first two tokens it then consumes; the caller consumes
  /// the last.
  std::optional<Var> variable_here();

  /// What a variable's name with its indices and fields (a[i], s.x, a[2].x) designates: a
  /// fixed place (no computed index: `steps` empty, at `base`) or one found at run time.
  struct Place {
    TypeKind type;
    const rt::DataType* data_type;
    char* base;
    std::vector<IndexStep> steps;
    bool aggregate() const { return type == TypeKind::Array || type == TypeKind::Struct; }
  };

  /// After a variable's name: its `[index]` and `.field` parts, as far as they go.
  Result<Place> place_of(const Var& v, const Token& name);

  static bool same_name(const std::string& a, const std::string& b);

  /// The value at a place of an elementary type.
  NodePtr read(Place pl, int line);

  Result<bool> temps();

  /// `ARRAY [lo..hi, lo2..hi2] OF type [:= [v, v, ...]];` in VAR_TEMP, after the names: an
  /// array (of arrays, for more than one range) of an elementary type; it starts at its initial
  /// values (the rest zero, or empty strings) on every run.
  Result<bool> temp_array(const std::vector<Token>& names);

  // ---- statements -----------------------------------------------------------------------------
  Result<Statements> statements(std::initializer_list<const char*> ends);

  bool case_label_ahead() const;

  Result<StatementPtr> statement();

  /// `a := b;` of a whole array or struct: b must be a variable (or element, or field) of the
  /// same type, at a fixed place.
  Result<StatementPtr> whole_assignment(Place target, const Token& name, int line);

  Result<NodePtr> bool_expression(const char* what);

  Result<StatementPtr> if_statement();

  /// A CASE label's value: an integer literal, signed or typed.
  Result<std::int64_t> case_value(TypeKind selector);

  Result<StatementPtr> case_statement();

  Result<StatementPtr> for_statement();

  Result<StatementPtr> while_statement();

  Result<StatementPtr> repeat_statement();

  // ---- types of expressions -------------------------------------------------------------------
  /// `e` as a value of `to`: a literal takes the type if its value is one; a typed value
  /// converts where the standard converts implicitly; anything else is an error naming `what`.
  /// Whether `a` is a string literal that, among arguments of which one is a CHAR or WCHAR,
  /// is read as that character (SEL(g, c, 'a'), EQ(c, 'a')), as `c = 'a'` is.
  static bool text_among_chars(const Expr& a, const std::vector<Expr>& args);

  /// The one character of a constant string node, as a CHAR (a STRING's) or a WCHAR (a
  /// WSTRING's); nothing if it is not exactly one.
  static std::optional<std::int64_t> char_of_literal(const Node& text, TypeKind to);

  Result<NodePtr> coerce(Expr e, TypeKind to, const std::string& what);

  /// The type both operands of a binary operator take.
  Result<TypeKind> common(const Expr& a, const Expr& b, const Token& op);

  static Expr typed(NodePtr n, const Token& at);

  // ---- expressions, by precedence (IEC 61131-3 Ed. 3, table 71) -------------------------------
  /// How deep parentheses, unary operators, calls and nested statements may go, and how many
  /// binary operators one chain may have: the parser and the compiled tree recurse, and a text
  /// past these (no IDE writes one) must be an error, not a stack overflow (the fuzzer's find).
  static constexpr int kMaxNesting = 64;
  static constexpr int kMaxChain = 128;
  struct Nest {
    explicit Nest(int& d) : depth(++d) {}
    ~Nest() { --depth; }
    int& depth;
  };
  Result<bool> nest_ok() const;

  Result<Expr> expression();

  template <class Next>
  Result<Expr> left_assoc(Next next, std::initializer_list<std::pair<Tok, Op>> tokens,
                          std::initializer_list<std::pair<const char*, Op>> words) {
    auto a = (this->*next)();
    if (!a) return a;
    for (int chain = 0;; ++chain) {
      const Token op = peek();
      std::optional<Op> which;
      for (const auto& [k, o] : tokens)
        if (op.kind == k) which = o;
      for (const auto& [w, o] : words)
        if (op.kind == Tok::Ident && op.text == w) which = o;
      if (!which) return a;
      if (chain >= kMaxChain)
        return error_at(op, "more than " + std::to_string(kMaxChain) +
                                " operators in one expression: split it");
      ++p_;
      auto b = (this->*next)();
      if (!b) return b;
      auto r = binary(*which, std::move(*a), std::move(*b), op);
      if (!r) return r;
      a = std::move(r);
    }
  }

  Result<Expr> or_expr() { return left_assoc(&Compiler::xor_expr, {}, {{"OR", Op::Or}}); }
  Result<Expr> xor_expr() { return left_assoc(&Compiler::and_expr, {}, {{"XOR", Op::Xor}}); }
  Result<Expr> and_expr();
  Result<Expr> eq_expr();
  Result<Expr> rel_expr();
  Result<Expr> add_expr();
  Result<Expr> mul_expr();

  Result<Expr> unary();

  Result<Expr> power();

  Result<Expr> binary(Op op, Expr a, Expr b, const Token& at);

  /// + - * / with a TIME or a date (operations.hpp, TimeArith): the standard's combinations
  /// only (ADD_TIME, ADD_TOD_TIME, ADD_DT_TIME, SUB_*, MUL_TIME, DIV_TIME); nothing if neither
  /// operand is one, an error for any other combination.
  std::optional<Result<Expr>> moment_arith(Op op, Expr& a, Expr& b, const Token& at);

  Result<Expr> primary();

  /// After a variable of type `whole`: `.3`, `.%X3` (a bit), `.%B1`, `.%W1`, `.%D1` (a byte, word
  /// or double word of it; IEC 61131-3 Ed. 3, 6.5.6): the part's type and its place.
  Result<std::pair<TypeKind, int>> partial(TypeKind whole, const Token& var);

  /// CHAR_TO_STRING ('a' -> 'a', one character long), STRING_TO_CHAR (the first character, $00
  /// of an empty string), the same for WCHAR and WSTRING, and a CHAR or WCHAR to or from an
  /// integer or a bit string (its code, wrapped as the target's type).
  Result<Expr> char_conversion(const Token& name, TypeKind from, TypeKind to, NodePtr x);

  Result<Expr> typed_literal();

  Result<Expr> call();

  /// Where a conversion's name splits: at "_TO_", or at "_AS_" with a STRING or WSTRING on one
  /// side (4diac 3.0's names for the same functions); npos if it is none.
  static std::size_t as_or_to(const std::string& n);

  /// USINT_TO_BCD_BYTE, UINT_TO_BCD_WORD, UDINT_TO_BCD_DWORD, ULINT_TO_BCD_LWORD and back
  /// (BYTE_BCD_TO_USINT...); nothing if `name` is none of them.
  std::optional<Result<Expr>> bcd_call(const Token& name, std::vector<Expr>& args);

  /// A typed expression of a string type (an error naming `what` otherwise).
  Result<NodePtr> string_argument(Expr e, const std::string& what);
  /// An integer argument (a length, a position) as whatever integer type it has.
  Result<NodePtr> integer_argument(Expr e, const std::string& what);

  /// LEN, FIND, LEFT, RIGHT, MID, CONCAT, INSERT, DELETE, REPLACE (string_ops.hpp); nothing if
  /// `name` is none of them.
  std::optional<Result<Expr>> string_call(const Token& name, std::vector<Expr>& args);

  /// The operators as functions, the way the IDE's function blocks name them: ADD and MUL of
  /// two or more, SUB, DIV, MOD, MOVE; the comparisons GT, GE, EQ, LE, LT of two or more (true
  /// when each neighbouring pair is in order: GT(a, b, c) is a > b AND b > c) and NE of two.
  std::optional<Result<Expr>> operator_call(const Token& name, std::vector<Expr>& args);

  std::vector<Token> t_;
  std::size_t p_ = 0;
  const Scope& scope_;
  int loops_ = 0;
  int in_case_labels_ = 0;
  int depth_ = 0;  ///< nesting now (Nest)
  std::vector<std::pair<std::string, Var>> temps_;
  std::vector<std::unique_ptr<std::uint64_t[]>> temp_storage_;
  std::vector<std::unique_ptr<std::string>> string_temps_;
  std::vector<std::shared_ptr<const rt::DataType>> array_types_;
  std::vector<std::unique_ptr<rt::Value>> array_temps_;
  Statements prologue_;  ///< the temporaries' initial values, run first
};

}  // namespace jb::st
