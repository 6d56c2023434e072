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

namespace {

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
std::optional<TypeKind> prefix_named(std::string_view n) {
  if (n == "T" || n == "LT") return TypeKind::Time;
  if (n == "D" || n == "LD") return kDate;
  return std::nullopt;
}

std::optional<TypeKind> type_named(std::string_view n) {
  for (const auto& t : kTypes)
    if (n == t.name) return t.kind;
  return std::nullopt;
}

const char* name_of(TypeKind k) {
  for (const auto& t : kTypes)
    if (t.kind == k) return t.name;
  return "?";
}

bool numeric(TypeKind t) {
  return is_int(t) || is_real(t);
}

/// The standard's implicit conversions (IEC 61131-3 Ed. 3, table 11): to a type that holds
/// every value of the other, within the same kind (integers to reals where exact).
bool implicit(TypeKind from, TypeKind to) {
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
bool fits(TypeKind t, std::int64_t v, bool negative_literal) {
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

}  // namespace

Code::Code() = default;
Code::~Code() = default;
Code::Code(Code&&) noexcept = default;
Condition::Condition() = default;
Condition::~Condition() = default;
Condition::Condition(Condition&&) noexcept = default;

bool supported(TypeKind t) {
  return t <= TypeKind::Lreal || t == TypeKind::Time || is_string(t) || is_calendar(t) ||
         is_char(t);
}

TypeKind engine_kind(const rt::DataType& t) {
  if (t.character() != rt::DataType::Character::None)
    return t.character() == rt::DataType::Character::Char ? kChar : kWchar;
  switch (t.calendar()) {
    case rt::DataType::Calendar::Date:
      return kDate;
    case rt::DataType::Calendar::TimeOfDay:
      return kTimeOfDay;
    case rt::DataType::Calendar::DateAndTime:
      return kDateAndTime;
    default:
      return t.kind();
  }
}

bool converts_implicitly(const rt::DataType& from, const rt::DataType& to) {
  if (&from == &to) return true;
  if (!from.is_elementary() || !to.is_elementary() || from.is_any() || to.is_any()) return false;
  return implicit(engine_kind(from), engine_kind(to));
}

const rt::DataType* wider_of(const rt::DataType& a, const rt::DataType& b) {
  if (converts_implicitly(a, b)) return &b;
  if (converts_implicitly(b, a)) return &a;
  return nullptr;
}

const Scope::Variable* Scope::find(std::string_view name) const {
  for (const auto& v : vars_) {
    if (v.name.size() != name.size()) continue;
    bool same = true;
    for (std::size_t k = 0; k < name.size() && same; ++k)
      same = std::toupper(static_cast<unsigned char>(v.name[k])) ==
             std::toupper(static_cast<unsigned char>(name[k]));
    if (same) return &v;
  }
  return nullptr;
}

bool Code::run(Fault& fault) const {
  Ctx c;
  c.fault = &fault;
  run_block(body_, c);
  return !c.failed;
}

bool Condition::eval(Fault& fault) const {
  Ctx c;
  c.fault = &fault;
  const bool v = node_->i(c) != 0;
  return v && !c.failed;
}

/// The parser and type checker (one pass).
class Compiler {
 public:
  Compiler(std::vector<Token> tokens, const Scope& scope) : t_(std::move(tokens)), scope_(scope) {}

  Result<Code> algorithm() {
    Code code;
    // The IDE's newer files frame the text: ALGORITHM name ... END_ALGORITHM.
    if (is_word("ALGORITHM")) {
      ++p_;
      if (peek().kind != Tok::Ident) return fail("a name after ALGORITHM");
      ++p_;
    }
    if (auto r = temps(); !r) return r.error();
    auto body = statements({"END_ALGORITHM"});
    if (!body) return body.error();
    if (is_word("END_ALGORITHM")) ++p_;
    if (peek().kind != Tok::End) return fail("the end of the algorithm");
    code.body_ = std::move(*body);
    code.temps_ = std::move(temp_storage_);
    code.string_temps_ = std::move(string_temps_);
    code.array_types_ = std::move(array_types_);
    code.array_temps_ = std::move(array_temps_);
    return code;
  }

  Result<Condition> condition() {
    auto e = expression();
    if (!e) return e.error();
    if (peek().kind != Tok::End) return fail("the end of the condition");
    auto n = coerce(std::move(*e), TypeKind::Bool, "the condition");
    if (!n) return n.error();
    Condition c;
    c.node_ = std::move(*n);
    return c;
  }

 private:
  // ---- tokens ---------------------------------------------------------------------------------
  const Token& peek(std::size_t ahead = 0) const { return t_[std::min(p_ + ahead, t_.size() - 1)]; }
  bool is_word(const char* w, std::size_t ahead = 0) const {
    return peek(ahead).kind == Tok::Ident && peek(ahead).text == w;
  }
  static std::string where(const Token& t) {
    return "line " + std::to_string(t.line) + ", column " + std::to_string(t.column) + ": ";
  }
  Error fail(const std::string& expected) const {
    const Token& t = peek();
    const std::string got = t.kind == Tok::End ? "the end" : "'" + t.text + "'";
    return Error{where(t) + "expected " + expected + ", found " + got};
  }
  Error error_at(const Token& t, const std::string& what) const { return Error{where(t) + what}; }
  Error error_at(const Expr& e, const std::string& what) const {
    return Error{"line " + std::to_string(e.line) + ", column " + std::to_string(e.column) + ": " +
                 what};
  }
  bool accept(Tok k) {
    if (peek().kind != k) return false;
    ++p_;
    return true;
  }
  Result<bool> expect(Tok k, const char* what) {
    if (!accept(k)) return fail(what);
    return true;
  }
  Result<bool> expect_word(const char* w) {
    if (!is_word(w)) return fail(w);
    ++p_;
    return true;
  }
  static bool keyword(const std::string& w) {
    static const char* const kWords[] = {
        "IF",        "THEN",   "ELSIF",   "ELSE",       "END_IF",       "CASE",     "OF",
        "END_CASE",  "FOR",    "TO",      "BY",         "DO",           "END_FOR",  "WHILE",
        "END_WHILE", "REPEAT", "UNTIL",   "END_REPEAT", "EXIT",         "CONTINUE", "RETURN",
        "AND",       "OR",     "XOR",     "NOT",        "MOD",          "TRUE",     "FALSE",
        "VAR_TEMP",  "VAR",    "END_VAR", "ALGORITHM",  "END_ALGORITHM"};
    return std::any_of(std::begin(kWords), std::end(kWords), [&](const char* k) { return w == k; });
  }

  // ---- variables ------------------------------------------------------------------------------
  struct Var {
    TypeKind type;
    void* storage;
    const rt::DataType* data_type = nullptr;  ///< arrays and structs (null for a temporary)
  };
  std::optional<Var> variable(const std::string& name) const {
    for (const auto& [n, v] : temps_)
      if (n == name) return v;
    if (const Scope::Variable* v = scope_.find(name)) return Var{v->type, v->storage, v->data_type};
    return std::nullopt;
  }
  /// The variable named at the current token: a name, or an adapter's port `Plug.Port` (a
  /// variable of that whole name), whose first two tokens it then consumes; the caller consumes
  /// the last.
  std::optional<Var> variable_here() {
    const Token& t = peek();
    if (auto v = variable(t.text)) return v;
    if (peek(1).kind == Tok::Dot && peek(2).kind == Tok::Ident) {
      if (auto v = variable(t.text + "." + peek(2).text)) {
        p_ += 2;
        return v;
      }
    }
    return std::nullopt;
  }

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
  Result<Place> place_of(const Var& v, const Token& name) {
    Place pl{v.type, v.data_type, static_cast<char*>(v.storage), {}};
    auto advance = [&](std::size_t bytes) {
      if (pl.steps.empty())
        pl.base += bytes;
      else
        pl.steps.back().offset_after += bytes;
    };
    bool more = false;  // after `a[i,`: the next index, of the element (a[i, j] is a[i][j])
    for (;;) {
      if (more || peek().kind == Tok::LBracket) {
        const Token open = peek();
        if (!pl.data_type || pl.data_type->kind() != TypeKind::Array)
          return error_at(open, "'" + name.text + "' is indexed" + (more ? " more" : "") +
                                    ", but it is no array" + (more ? " of arrays" : ""));
        if (!more) ++p_;
        auto e = expression();
        if (!e) return e.error();
        more = accept(Tok::Comma);
        if (!more)
          if (auto r = expect(Tok::RBracket, "']'"); !r) return r.error();
        const rt::DataType& array = *pl.data_type;
        const rt::DataType& element = *array.element();
        const std::int64_t lower = array.lower_bound(), length = array.length();
        if (e->lit == Expr::Lit::AnyInt) {
          // A constant index is checked now and is a fixed offset. A literal past LINT's range
          // (iv negative without a minus sign) is outside any array.
          std::int64_t k = 0;
          const bool huge = !e->negative && e->iv < 0;
          if (huge || __builtin_sub_overflow(e->iv, lower, &k) || k < 0 || k >= length)
            return error_at(*e, "index " +
                                    (huge ? std::to_string(static_cast<std::uint64_t>(e->iv))
                                          : std::to_string(e->iv)) +
                                    " is outside '" + name.text + "''s bounds [" +
                                    std::to_string(lower) + ".." +
                                    std::to_string(lower + length - 1) + "]");
          advance(static_cast<std::size_t>(k) * element.size());
        } else {
          if (e->lit != Expr::Lit::None || !is_int(e->node->type))
            return error_at(*e, "an array's index must be an integer, this one is " +
                                    std::string(name_of(e->type())));
          pl.steps.push_back({std::move(e->node), lower, length, element.size(), 0});
        }
        pl.data_type = &element;
        pl.type = engine_kind(element);
        continue;
      }
      if (peek().kind == Tok::Dot && peek(1).kind == Tok::Ident && pl.data_type &&
          pl.data_type->kind() == TypeKind::Struct) {
        ++p_;
        const Token field = peek();
        const rt::DataType::Field* f = nullptr;
        for (const auto& candidate : pl.data_type->fields())
          if (same_name(candidate.name, field.text)) f = &candidate;
        if (!f)
          return error_at(field,
                          "'" + pl.data_type->name() + "' has no field '" + field.text + "'");
        ++p_;
        advance(f->offset);
        pl.data_type = f->type;
        pl.type = engine_kind(*f->type);
        continue;
      }
      return pl;
    }
  }

  static bool same_name(const std::string& a, const std::string& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (std::toupper(static_cast<unsigned char>(a[k])) !=
          std::toupper(static_cast<unsigned char>(b[k])))
        return false;
    return true;
  }

  /// The value at a place of an elementary type.
  NodePtr read(Place pl, int line) {
    if (pl.steps.empty()) return make_variable(pl.type, pl.base, line);
    return std::make_unique<ElementRead>(pl.type, Address(pl.base, std::move(pl.steps)), line);
  }

  Result<bool> temps() {
    while (is_word("VAR_TEMP") || is_word("VAR")) {
      ++p_;
      while (!is_word("END_VAR")) {
        std::vector<Token> names;
        do {
          if (peek().kind != Tok::Ident || keyword(peek().text)) return fail("a variable name");
          names.push_back(peek());
          ++p_;
        } while (accept(Tok::Comma));
        if (auto r = expect(Tok::Colon, "':'"); !r) return r;
        if (is_word("ARRAY")) {
          if (auto r = temp_array(names); !r) return r;
          continue;
        }
        const Token type_token = peek();
        const auto type = peek().kind == Tok::Ident ? type_named(peek().text) : std::nullopt;
        if (!type) return fail("an elementary type (BOOL, INT, LREAL, TIME, STRING...)");
        ++p_;
        // The initial value, compiled once per name (from the same tokens) after the names are
        // declared: it may name only constants.
        std::optional<std::size_t> initial_at;
        if (accept(Tok::Assign)) {
          initial_at = p_;
          auto e = expression();
          if (!e) return e.error();
        }
        if (auto r = expect(Tok::Semicolon, "';'"); !r) return r;
        for (const Token& n : names) {
          if (variable(n.text)) return error_at(n, "'" + n.text + "' is declared already");
          void* storage = nullptr;
          if (is_string(*type)) {
            string_temps_.push_back(std::make_unique<std::string>());
            storage = string_temps_.back().get();
          } else {
            temp_storage_.push_back(std::make_unique<std::uint64_t[]>(1));
            storage = temp_storage_.back().get();
          }
          // A temporary starts at its initial value (zero, empty, without one) on every run.
          NodePtr value;
          if (initial_at) {
            const std::size_t resume = p_;
            p_ = *initial_at;
            auto e = expression();
            p_ = resume;
            if (!e) return e.error();
            if (e->lit == Expr::Lit::None && !e->node->constant())
              return error_at(type_token, "an initial value must be a literal");
            auto v = coerce(std::move(*e), *type, "'" + n.text + "'");
            if (!v) return v.error();
            value = std::move(*v);
          } else if (is_string(*type)) {
            value = std::make_unique<StrConst>(*type, std::string(), n.line);
          } else if (is_real(*type)) {
            value = std::make_unique<RealConst>(*type, 0.0, n.line);
          } else {
            value = std::make_unique<IntConst>(*type, 0, n.line);
          }
          temps_.emplace_back(n.text, Var{*type, storage});
          if (is_string(*type))
            prologue_.push_back(std::make_unique<AssignString>(storage, std::move(value), n.line));
          else
            prologue_.push_back(std::make_unique<Assign>(*type, storage, std::move(value), n.line));
        }
      }
      ++p_;  // END_VAR
      accept(Tok::Semicolon);
    }
    return true;
  }

  /// `ARRAY [lo..hi, lo2..hi2] OF type [:= [v, v, ...]];` in VAR_TEMP, after the names: an
  /// array (of arrays, for more than one range) of an elementary type; it starts at its initial
  /// values (the rest zero, or empty strings) on every run.
  Result<bool> temp_array(const std::vector<Token>& names) {
    const Token array_token = peek();
    ++p_;  // ARRAY
    if (auto r = expect(Tok::LBracket, "'['"); !r) return r;
    std::vector<std::pair<std::int64_t, std::int64_t>> ranges;
    auto bound = [&]() -> Result<std::int64_t> {
      const bool minus = accept(Tok::Minus);
      const Token b = peek();
      if (b.kind != Tok::Integer || b.integer > (std::uint64_t{1} << 40))
        return error_at(b, "an array's bound must be an integer literal");
      ++p_;
      const auto v = static_cast<std::int64_t>(b.integer);
      return minus ? -v : v;
    };
    do {
      auto lo = bound();
      if (!lo) return lo.error();
      if (auto r = expect(Tok::Range, "'..'"); !r) return r;
      auto hi = bound();
      if (!hi) return hi.error();
      if (*hi < *lo || *hi - *lo >= (std::int64_t{1} << 20) || *lo < INT32_MIN || *hi > INT32_MAX)
        return error_at(array_token, "ARRAY [" + std::to_string(*lo) + ".." + std::to_string(*hi) +
                                         "]: the bounds are no range");
      ranges.emplace_back(*lo, *hi);
      if (ranges.size() > rt::kMaxArrayDimensions)
        return error_at(array_token, "an ARRAY of more than " +
                                         std::to_string(rt::kMaxArrayDimensions) + " dimensions");
    } while (accept(Tok::Comma));
    if (auto r = expect(Tok::RBracket, "']'"); !r) return r;
    if (auto r = expect_word("OF"); !r) return r;
    const Token element_token = peek();
    const auto kind = peek().kind == Tok::Ident ? type_named(peek().text) : std::nullopt;
    const rt::DataType* element = kind ? rt::find_builtin_type(peek().text) : nullptr;
    if (!element || !element->is_elementary())
      return fail("an elementary type (BOOL, INT, LREAL, TIME, STRING...)");
    ++p_;
    // The innermost range last: ARRAY [0..1, 0..2] is an array of 2 arrays of 3.
    const rt::DataType* type = element;
    for (auto r = ranges.rbegin(); r != ranges.rend(); ++r) {
      const auto n = static_cast<int>(r->second - r->first + 1);
      if (type->size() * static_cast<std::size_t>(n) > rt::kMaxValueBytes)
        return error_at(array_token,
                        "the array is more than " + std::to_string(rt::kMaxValueBytes) + " bytes");
      const std::string key = "ARRAY [" + std::to_string(r->first) + ".." +
                              std::to_string(r->second) + "] OF " + type->name();
      array_types_.push_back(rt::DataType::make_array(key, type, static_cast<int>(r->first), n));
      type = array_types_.back().get();
    }
    // The initial values, of the elements in order (flattened over the ranges): constants.
    rt::Value initial(*type);
    if (accept(Tok::Assign)) {
      if (auto r = expect(Tok::LBracket, "'[' (an array's initial values)"); !r) return r;
      const std::size_t count = type->size() / element->size();
      std::size_t k = 0;
      do {
        const Token at = peek();
        if (k >= count) return error_at(at, "more initial values than the array has elements");
        auto e = expression();
        if (!e) return e.error();
        if (e->lit == Expr::Lit::None && !e->node->constant())
          return error_at(at, "an initial value must be a literal");
        auto v = coerce(std::move(*e), engine_kind(*element), "the array's element");
        if (!v) return v.error();
        Fault f;
        Ctx c;
        c.fault = &f;
        void* place = static_cast<char*>(initial.data()) + k * element->size();
        if (is_string((*v)->type)) {
          *static_cast<std::string*>(place) = (*v)->s(c);
        } else if (is_real((*v)->type)) {
          const double d = (*v)->d(c);
          if (element->kind() == TypeKind::Real)
            *static_cast<float*>(place) = static_cast<float>(d);
          else
            *static_cast<double*>(place) = d;
        } else {
          store_int(element->kind(), place, (*v)->i(c));
        }
        ++k;
      } while (accept(Tok::Comma));
      if (auto r = expect(Tok::RBracket, "']'"); !r) return r;
    }
    if (auto r = expect(Tok::Semicolon, "';'"); !r) return r;
    for (const Token& n : names) {
      if (variable(n.text)) return error_at(n, "'" + n.text + "' is declared already");
      array_temps_.push_back(std::make_unique<rt::Value>(*type));
      char* storage = static_cast<char*>(array_temps_.back()->data());
      array_temps_.push_back(std::make_unique<rt::Value>(initial));
      char* start = static_cast<char*>(array_temps_.back()->data());
      temps_.emplace_back(n.text, Var{TypeKind::Array, storage, type});
      prologue_.push_back(
          std::make_unique<CopyValue>(*type, Address(storage, {}), Address(start, {}), n.line));
    }
    return true;
  }

  // ---- statements -----------------------------------------------------------------------------
  Result<Statements> statements(std::initializer_list<const char*> ends) {
    Nest nest(depth_);
    if (auto ok = nest_ok(); !ok) return ok.error();
    Statements out;
    for (auto& s : prologue_) out.push_back(std::move(s));
    prologue_.clear();
    for (;;) {
      if (peek().kind == Tok::End) return out;
      if (peek().kind == Tok::Ident &&
          std::any_of(ends.begin(), ends.end(), [&](const char* e) { return peek().text == e; }))
        return out;
      if (in_case_labels_ > 0 && case_label_ahead()) return out;
      if (accept(Tok::Semicolon)) continue;  // an empty statement
      auto s = statement();
      if (!s) return s.error();
      out.push_back(std::move(*s));
    }
  }

  bool case_label_ahead() const {
    const Token& t = peek();
    return t.kind == Tok::Integer || t.kind == Tok::TypedHash ||
           (t.kind == Tok::Minus && peek(1).kind == Tok::Integer);
  }

  Result<StatementPtr> statement() {
    const Token& t = peek();
    if (t.kind != Tok::Ident) return fail("a statement");
    const int line = t.line;
    if (t.text == "IF") return if_statement();
    if (t.text == "CASE") return case_statement();
    if (t.text == "FOR") return for_statement();
    if (t.text == "WHILE") return while_statement();
    if (t.text == "REPEAT") return repeat_statement();
    if (t.text == "EXIT" || t.text == "CONTINUE") {
      if (loops_ == 0) return error_at(t, t.text + " outside a loop");
      const Flow f = t.text == "EXIT" ? Flow::Exit : Flow::Continue;
      ++p_;
      if (auto r = expect(Tok::Semicolon, "';'"); !r) return r.error();
      return StatementPtr(std::make_unique<Jump>(f, line));
    }
    if (t.text == "RETURN") {
      ++p_;
      if (auto r = expect(Tok::Semicolon, "';'"); !r) return r.error();
      return StatementPtr(std::make_unique<Jump>(Flow::Return, line));
    }
    if (keyword(t.text)) return fail("a statement");
    // An assignment.
    const Token target = t;
    const auto v = variable_here();
    if (!v) return error_at(t, "'" + t.text + "' is not a variable of this block");
    ++p_;
    auto placed = place_of(*v, target);
    if (!placed) return placed.error();
    Place pl = std::move(*placed);
    if (pl.aggregate()) return whole_assignment(std::move(pl), target, line);
    if (!supported(pl.type))
      return error_at(t, "'" + t.text + "' is of a type this engine does not compute with yet");
    std::optional<std::pair<TypeKind, int>> part;
    if (peek().kind == Tok::Dot) {
      auto p = partial(pl.type, target);
      if (!p) return p.error();
      part = *p;
    }
    if (!accept(Tok::Assign)) return fail("':='");
    auto e = expression();
    if (!e) return e.error();
    auto value = coerce(std::move(*e), part ? part->first : pl.type, "'" + target.text + "'");
    if (!value) return value.error();
    if (auto r = expect(Tok::Semicolon, "';'"); !r) return r.error();
    if (part && !pl.steps.empty()) {
      const int bits = width(part->first);
      return StatementPtr(std::make_unique<AssignElementPart>(
          pl.type, Address(pl.base, std::move(pl.steps)), part->second * bits,
          bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1, std::move(*value),
          line));
    }
    if (part)
      return StatementPtr(std::make_unique<PartAssign>(pl.type, pl.base, part->first, part->second,
                                                       std::move(*value), line));
    if (!pl.steps.empty())
      return StatementPtr(std::make_unique<AssignElement>(
          pl.type, Address(pl.base, std::move(pl.steps)), std::move(*value), line));
    if (is_string(pl.type))
      return StatementPtr(std::make_unique<AssignString>(pl.base, std::move(*value), line));
    return StatementPtr(make_assignment(pl.type, pl.base, *value, line));
  }

  /// `a := b;` of a whole array or struct: b must be a variable (or element, or field) of the
  /// same type, at a fixed place.
  Result<StatementPtr> whole_assignment(Place target, const Token& name, int line) {
    if (!accept(Tok::Assign)) return fail("':='");
    const Token s = peek();
    const auto v = s.kind == Tok::Ident ? variable_here() : std::nullopt;
    if (!v) return fail("a variable of type " + target.data_type->name());
    ++p_;
    auto source = place_of(*v, s);
    if (!source) return source.error();
    if (source->data_type != target.data_type &&
        !(source->data_type && source->data_type->name() == target.data_type->name()))
      return error_at(
          s,
          "'" + name.text + "' is " + target.data_type->name() + ", '" + s.text + "' is " +
              (source->data_type ? source->data_type->name() : std::string(name_of(source->type))));
    if (auto r = expect(Tok::Semicolon, "';'"); !r) return r.error();
    const rt::DataType& type = *target.data_type;
    return StatementPtr(
        std::make_unique<CopyValue>(type, Address(target.base, std::move(target.steps)),
                                    Address(source->base, std::move(source->steps)), line));
  }

  Result<NodePtr> bool_expression(const char* what) {
    auto e = expression();
    if (!e) return e.error();
    return coerce(std::move(*e), TypeKind::Bool, what);
  }

  Result<StatementPtr> if_statement() {
    auto s = std::make_unique<If>(peek().line);
    ++p_;  // IF
    for (;;) {
      auto cond = bool_expression("IF's condition");
      if (!cond) return cond.error();
      if (auto r = expect_word("THEN"); !r) return r.error();
      auto body = statements({"ELSIF", "ELSE", "END_IF"});
      if (!body) return body.error();
      s->branches.emplace_back(std::move(*cond), std::move(*body));
      if (is_word("ELSIF")) {
        ++p_;
        continue;
      }
      break;
    }
    if (is_word("ELSE")) {
      ++p_;
      auto body = statements({"END_IF"});
      if (!body) return body.error();
      s->otherwise = std::move(*body);
    }
    if (auto r = expect_word("END_IF"); !r) return r.error();
    accept(Tok::Semicolon);
    return StatementPtr(std::move(s));
  }

  /// A CASE label's value: an integer literal, signed or typed.
  Result<std::int64_t> case_value(TypeKind selector) {
    const Token at = peek();
    auto e = unary();
    if (!e) return e.error();
    if (e->lit != Expr::Lit::AnyInt) {
      // A typed constant (INT#5, BYTE#16#F0) of a type the selector takes.
      if (e->node && e->node->constant() && (is_int(e->node->type) || is_bits(e->node->type)) &&
          implicit(e->node->type, selector)) {
        Ctx c;
        Fault f;
        c.fault = &f;
        return e->node->i(c);
      }
      return error_at(at, std::string("a CASE label must be an integer literal of the "
                                      "selector's type ") +
                              name_of(selector));
    }
    if (!fits(selector, e->iv, e->negative))
      return error_at(at, std::to_string(e->iv) + " is not a value of the selector's type " +
                              name_of(selector));
    return e->iv;
  }

  Result<StatementPtr> case_statement() {
    auto s = std::make_unique<Case>(peek().line);
    ++p_;  // CASE
    auto sel = expression();
    if (!sel) return sel.error();
    const TypeKind st = sel->lit == Expr::Lit::AnyInt ? TypeKind::Lint : sel->type();
    if (!is_int(st) && !is_bits(st))
      return error_at(*sel, std::string("CASE needs an integer selector, not ") + name_of(st));
    auto sn = coerce(std::move(*sel), st, "CASE's selector");
    if (!sn) return sn.error();
    s->selector = std::move(*sn);
    s->is_unsigned = is_unsigned_int(st) || is_bits(st);
    if (auto r = expect_word("OF"); !r) return r.error();
    ++in_case_labels_;
    while (case_label_ahead()) {
      Case::Branch b;
      do {
        auto lo = case_value(st);
        if (!lo) return lo.error();
        std::int64_t hi = *lo;
        if (accept(Tok::Range)) {
          auto h = case_value(st);
          if (!h) return h.error();
          hi = *h;
        }
        b.ranges.emplace_back(*lo, hi);
      } while (accept(Tok::Comma));
      if (auto r = expect(Tok::Colon, "':' after the CASE labels"); !r) return r.error();
      auto body = statements({"ELSE", "END_CASE"});
      if (!body) return body.error();
      b.body = std::move(*body);
      s->branches.push_back(std::move(b));
    }
    --in_case_labels_;
    if (is_word("ELSE")) {
      ++p_;
      auto body = statements({"END_CASE"});
      if (!body) return body.error();
      s->otherwise = std::move(*body);
    }
    if (auto r = expect_word("END_CASE"); !r) return r.error();
    accept(Tok::Semicolon);
    return StatementPtr(std::move(s));
  }

  Result<StatementPtr> for_statement() {
    auto s = std::make_unique<For>(peek().line);
    ++p_;  // FOR
    const Token var = peek();
    if (var.kind != Tok::Ident) return fail("FOR's control variable");
    const auto v = variable(var.text);
    if (!v) return error_at(var, "'" + var.text + "' is not a variable of this block");
    if (!is_int(v->type))
      return error_at(var, "FOR's control variable must be an integer, '" + var.text + "' is " +
                               name_of(v->type));
    ++p_;
    if (auto r = expect(Tok::Assign, "':='"); !r) return r.error();
    s->type = v->type;
    s->var = v->storage;
    auto from = expression();
    if (!from) return from.error();
    auto f = coerce(std::move(*from), v->type, "FOR's start");
    if (!f) return f.error();
    s->from = std::move(*f);
    if (auto r = expect_word("TO"); !r) return r.error();
    auto to = expression();
    if (!to) return to.error();
    auto t = coerce(std::move(*to), v->type, "FOR's end");
    if (!t) return t.error();
    s->to = std::move(*t);
    if (is_word("BY")) {
      ++p_;
      auto by = expression();
      if (!by) return by.error();
      // A negative step is allowed even for an unsigned variable: it counts down.
      const TypeKind step_type = is_unsigned_int(v->type) ? TypeKind::Lint : v->type;
      auto b = coerce(std::move(*by), step_type, "FOR's step");
      if (!b) return b.error();
      s->by = std::move(*b);
    }
    if (auto r = expect_word("DO"); !r) return r.error();
    ++loops_;
    auto body = statements({"END_FOR"});
    --loops_;
    if (!body) return body.error();
    s->body = std::move(*body);
    if (auto r = expect_word("END_FOR"); !r) return r.error();
    accept(Tok::Semicolon);
    return StatementPtr(std::move(s));
  }

  Result<StatementPtr> while_statement() {
    auto s = std::make_unique<While>(peek().line);
    ++p_;
    auto cond = bool_expression("WHILE's condition");
    if (!cond) return cond.error();
    s->cond = std::move(*cond);
    if (auto r = expect_word("DO"); !r) return r.error();
    ++loops_;
    auto body = statements({"END_WHILE"});
    --loops_;
    if (!body) return body.error();
    s->body = std::move(*body);
    if (auto r = expect_word("END_WHILE"); !r) return r.error();
    accept(Tok::Semicolon);
    return StatementPtr(std::move(s));
  }

  Result<StatementPtr> repeat_statement() {
    auto s = std::make_unique<Repeat>(peek().line);
    ++p_;
    ++loops_;
    auto body = statements({"UNTIL"});
    --loops_;
    if (!body) return body.error();
    s->body = std::move(*body);
    if (auto r = expect_word("UNTIL"); !r) return r.error();
    auto cond = bool_expression("UNTIL's condition");
    if (!cond) return cond.error();
    s->until = std::move(*cond);
    if (auto r = expect_word("END_REPEAT"); !r) return r.error();
    accept(Tok::Semicolon);
    return StatementPtr(std::move(s));
  }

  // ---- types of expressions -------------------------------------------------------------------
  /// `e` as a value of `to`: a literal takes the type if its value is one; a typed value
  /// converts where the standard converts implicitly; anything else is an error naming `what`.
  /// Whether `a` is a string literal that, among arguments of which one is a CHAR or WCHAR,
  /// is read as that character (SEL(g, c, 'a'), EQ(c, 'a')), as `c = 'a'` is.
  static bool text_among_chars(const Expr& a, const std::vector<Expr>& args) {
    if (a.lit != Expr::Lit::None || !is_string(a.node->type) || !a.node->constant()) return false;
    return std::any_of(args.begin(), args.end(), [](const Expr& x) {
      return x.lit == Expr::Lit::None && is_char(x.node->type);
    });
  }

  /// The one character of a constant string node, as a CHAR (a STRING's) or a WCHAR (a
  /// WSTRING's); nothing if it is not exactly one.
  static std::optional<std::int64_t> char_of_literal(const Node& text, TypeKind to) {
    if (text.type != (to == kChar ? TypeKind::String : TypeKind::Wstring)) return std::nullopt;
    Fault f;
    Ctx c;
    c.fault = &f;
    const std::string& v = text.s(c);
    if (to == kChar) {
      if (v.size() != 1) return std::nullopt;
      return static_cast<unsigned char>(v[0]);
    }
    const auto unit = rt::wchar_of_utf8(v);
    if (!unit) return std::nullopt;
    return *unit;
  }

  Result<NodePtr> coerce(Expr e, TypeKind to, const std::string& what) {
    if (e.lit == Expr::Lit::Deferred) {
      if (is_real(e.deferred_type) && !is_real(to))
        return error_at(e, what + " is " + name_of(to) + ": the call's value is real");
      if (!numeric(to) && !is_bits(to))
        return error_at(e, what + " is " + name_of(to) + ", the call's value a number");
      return e.build(to);
    }
    if (e.lit == Expr::Lit::AnyInt) {
      if (to == TypeKind::Time || is_calendar(to) || is_string(to) || is_char(to))
        return error_at(e, what + " is " + name_of(to) + "; " + std::to_string(e.iv) +
                               " is a number (write a " + name_of(to) + " literal)");
      if (to == TypeKind::Bool && (e.iv == 0 || e.iv == 1) && !e.negative)
        return NodePtr(std::make_unique<IntConst>(to, e.iv, e.line));
      if (to == TypeKind::Bool)
        return error_at(e, what + " is BOOL; " + std::to_string(e.iv) + " is not a BOOL");
      if (!fits(to, e.iv, e.negative))
        return error_at(
            e, std::to_string(e.iv) + " is not a value of " + name_of(to) + " (" + what + ")");
      if (is_real(to))
        return NodePtr(std::make_unique<RealConst>(to, static_cast<double>(e.iv), e.line));
      return NodePtr(std::make_unique<IntConst>(to, e.iv, e.line));
    }
    if (e.lit == Expr::Lit::AnyReal) {
      if (!is_real(to))
        return error_at(e, what + " is " + name_of(to) + ": a real literal needs a conversion");
      return NodePtr(std::make_unique<RealConst>(to, e.dv, e.line));
    }
    const TypeKind from = e.node->type;
    if (from == to) return std::move(e.node);
    if (is_char(to) && is_string(from) && e.node->constant()) {
      // 'a' where a CHAR is wanted ("a" for a WCHAR): the literal's one character.
      const auto unit = char_of_literal(*e.node, to);
      const bool other_quotes = from != (to == kChar ? TypeKind::String : TypeKind::Wstring);
      if (!unit && other_quotes)
        return error_at(e, what + " is " + name_of(to) + ": its literal is in " +
                               (to == kChar ? "'single quotes'" : "\"double quotes\""));
      if (!unit)
        return error_at(e, what + " is " + name_of(to) + ": the literal is not one " +
                               (to == kChar ? "character ('a')" : "character (\"a\")"));
      return NodePtr(std::make_unique<IntConst>(to, *unit, e.line));
    }
    if (implicit(from, to))
      return NodePtr(std::make_unique<Convert>(to, std::move(e.node), e.line));
    return error_at(e, what + " is " + name_of(to) + ", the value is " + name_of(from) +
                           " (convert it: " + name_of(from) + "_TO_" + name_of(to) + ")");
  }

  /// The type both operands of a binary operator take.
  Result<TypeKind> common(const Expr& a, const Expr& b, const Token& op) {
    const bool la = a.lit != Expr::Lit::None, lb = b.lit != Expr::Lit::None;
    if (la && !lb) {
      if ((a.lit == Expr::Lit::AnyReal ||
           (a.lit == Expr::Lit::Deferred && is_real(a.deferred_type))) &&
          !is_real(b.node->type))
        return error_at(op, std::string("a real literal and ") + name_of(b.node->type) +
                                " do not mix without a conversion");
      return b.node->type;
    }
    if (lb && !la) {
      if ((b.lit == Expr::Lit::AnyReal ||
           (b.lit == Expr::Lit::Deferred && is_real(b.deferred_type))) &&
          !is_real(a.node->type))
        return error_at(op, std::string(name_of(a.node->type)) +
                                " and a real literal do not mix without a conversion");
      return a.node->type;
    }
    const TypeKind x = a.type(), y = b.type();
    if (x == y) return x;
    if (is_char(x) && is_string(y) && b.node->constant()) return x;  // c = 'a'
    if (is_char(y) && is_string(x) && a.node->constant()) return y;
    if (implicit(x, y)) return y;
    if (implicit(y, x)) return x;
    return error_at(op, std::string(name_of(x)) + " and " + name_of(y) +
                            " do not mix without a conversion (" + op.text + ")");
  }

  static Expr typed(NodePtr n, const Token& at) {
    Expr e;
    e.node = std::move(n);
    e.line = at.line;
    e.column = at.column;
    return e;
  }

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
  Result<bool> nest_ok() const {
    if (depth_ > kMaxNesting)
      return error_at(peek(), "nested more than " + std::to_string(kMaxNesting) +
                                  " levels deep (parentheses, unary operators or statements)");
    return true;
  }

  Result<Expr> expression() {
    Nest n(depth_);
    if (auto ok = nest_ok(); !ok) return ok.error();
    return or_expr();
  }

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
  Result<Expr> and_expr() {
    return left_assoc(&Compiler::eq_expr, {{Tok::Amp, Op::And}}, {{"AND", Op::And}});
  }
  Result<Expr> eq_expr() {
    return left_assoc(&Compiler::rel_expr, {{Tok::Eq, Op::Eq}, {Tok::Ne, Op::Ne}}, {});
  }
  Result<Expr> rel_expr() {
    return left_assoc(&Compiler::add_expr,
                      {{Tok::Lt, Op::Lt}, {Tok::Le, Op::Le}, {Tok::Gt, Op::Gt}, {Tok::Ge, Op::Ge}},
                      {});
  }
  Result<Expr> add_expr() {
    return left_assoc(&Compiler::mul_expr, {{Tok::Plus, Op::Add}, {Tok::Minus, Op::Sub}}, {});
  }
  Result<Expr> mul_expr() {
    return left_assoc(&Compiler::unary, {{Tok::Star, Op::Mul}, {Tok::Slash, Op::Div}},
                      {{"MOD", Op::Mod}});
  }

  Result<Expr> unary() {
    const Token op = peek();
    std::optional<Nest> nest;  // a prefix operator recurses
    if (op.kind == Tok::Minus || op.kind == Tok::Plus || is_word("NOT")) {
      nest.emplace(depth_);
      if (auto ok = nest_ok(); !ok) return ok.error();
    }
    if (accept(Tok::Minus)) {
      auto a = unary();
      if (!a) return a;
      if (a->lit == Expr::Lit::AnyInt) {
        a->iv = static_cast<std::int64_t>(0u - static_cast<std::uint64_t>(a->iv));
        a->negative = !a->negative && a->iv != 0;
        a->line = op.line;
        a->column = op.column;
        return a;
      }
      if (a->lit == Expr::Lit::AnyReal) {
        a->dv = -a->dv;
        return a;
      }
      if (a->lit == Expr::Lit::Deferred) {
        const TypeKind dt = is_real(a->deferred_type) ? TypeKind::Lreal : TypeKind::Lint;
        auto built = coerce(std::move(*a), dt, "'-''s operand");
        if (!built) return built.error();
        return typed(std::make_unique<Negate>(std::move(*built), op.line), op);
      }
      const TypeKind t = a->node->type;
      if (!is_signed_int(t) && !is_real(t) && t != TypeKind::Time)
        return error_at(op, std::string("'-' of ") + name_of(t) + " (not a signed number)");
      return typed(std::make_unique<Negate>(std::move(a->node), op.line), op);
    }
    if (accept(Tok::Plus)) return unary();
    if (is_word("NOT")) {
      ++p_;
      auto a = unary();
      if (!a) return a;
      if (a->lit != Expr::Lit::None) return error_at(op, "NOT of a number literal");
      const TypeKind t = a->node->type;
      if (t != TypeKind::Bool && !is_bits(t))
        return error_at(op, std::string("NOT of ") + name_of(t) + " (BOOL or a bit string)");
      return typed(std::make_unique<Complement>(std::move(a->node), op.line), op);
    }
    return power();
  }

  Result<Expr> power() {
    auto a = primary();
    if (!a) return a;
    for (int chain = 0; peek().kind == Tok::Power; ++chain) {
      if (chain >= kMaxChain)
        return error_at(peek(), "more than " + std::to_string(kMaxChain) +
                                    " operators in one expression: split it");
      const Token op = peek();
      ++p_;
      auto b = primary();
      if (!b) return b;
      auto r = binary(Op::Pow, std::move(*a), std::move(*b), op);
      if (!r) return r;
      a = std::move(r);
    }
    return a;
  }

  Result<Expr> binary(Op op, Expr a, Expr b, const Token& at) {
    const bool arith =
        op == Op::Add || op == Op::Sub || op == Op::Mul || op == Op::Div || op == Op::Mod;
    // Two literals: folded here (exactly as the run would compute them in 64 bits).
    if (a.lit == Expr::Lit::AnyInt && b.lit == Expr::Lit::AnyInt && arith) {
      if ((op == Op::Div || op == Op::Mod) && b.iv == 0) return error_at(at, "division by zero");
      Ctx c;
      Fault f;
      c.fault = &f;
      IntArith n(op, std::make_unique<IntConst>(TypeKind::Lint, a.iv, at.line),
                 std::make_unique<IntConst>(TypeKind::Lint, b.iv, at.line), at.line);
      Expr r;
      r.lit = Expr::Lit::AnyInt;
      r.iv = n.i(c);
      r.negative = r.iv < 0;
      r.line = a.line;
      r.column = a.column;
      return r;
    }
    if (op == Op::Pow) {
      // EXPT: a real base, any number as the exponent.
      if (a.lit == Expr::Lit::AnyInt) {
        a.lit = Expr::Lit::AnyReal;
        a.dv = static_cast<double>(a.iv);
      }
      const TypeKind bt = a.lit != Expr::Lit::None ? TypeKind::Lreal : a.node->type;
      if (!is_real(bt)) return error_at(at, std::string("'**' of ") + name_of(bt) + " (a real)");
      const TypeKind et = b.lit != Expr::Lit::None ? TypeKind::Lreal : b.node->type;
      if (a.lit == Expr::Lit::Deferred && !is_real(a.deferred_type))
        return error_at(at, "'**' of an integer (a real)");
      if (!numeric(et)) return error_at(at, std::string("'**' to the power of ") + name_of(et));
      auto x = coerce(std::move(a), bt, "'**''s base");
      if (!x) return x.error();
      NodePtr y;
      if (b.lit != Expr::Lit::None) {
        auto yy = coerce(std::move(b), TypeKind::Lreal, "'**''s exponent");
        if (!yy) return yy.error();
        y = std::move(*yy);
      } else if (is_real(b.node->type)) {
        y = std::move(b.node);
      } else {
        // An integer exponent, computed as the real it is (the fuzzer found it read as one).
        y = std::make_unique<Convert>(TypeKind::Lreal, std::move(b.node), at.line);
      }
      return typed(std::make_unique<RealArith>(Op::Pow, bt, std::move(*x), std::move(y), at.line),
                   at);
    }
    if (arith) {
      if (auto r = moment_arith(op, a, b, at)) return std::move(*r);
    }
    auto t = common(a, b, at);
    if (!t) return t.error();
    const TypeKind type = *t;
    auto x = coerce(std::move(a), type, "'" + at.text + "''s left side");
    if (!x) return x.error();
    auto y = coerce(std::move(b), type, "'" + at.text + "''s right side");
    if (!y) return y.error();
    if (arith) {
      if (!numeric(type))
        return error_at(at, "'" + at.text + "' of " + name_of(type) + " (not a number)");
      if (op == Op::Mod && !is_int(type))
        return error_at(at, std::string("MOD of ") + name_of(type) + " (an integer)");
      if (is_real(type)) {
        if (NodePtr n = make_lreal_op(op, type, *x, *y, at.line)) return typed(std::move(n), at);
        return typed(std::make_unique<RealArith>(op, type, std::move(*x), std::move(*y), at.line),
                     at);
      }
      if (NodePtr n = make_int_op(op, type, *x, *y, at.line)) return typed(std::move(n), at);
      return typed(std::make_unique<IntArith>(op, std::move(*x), std::move(*y), at.line), at);
    }
    if (op == Op::And || op == Op::Or || op == Op::Xor) {
      if (type != TypeKind::Bool && !is_bits(type))
        return error_at(at, "'" + at.text + "' of " + name_of(type) + " (BOOL or a bit string)");
      return typed(std::make_unique<Logic>(op, std::move(*x), std::move(*y), at.line), at);
    }
    if (NodePtr n = make_compare(op, **x, **y, at.line)) return typed(std::move(n), at);
    return typed(std::make_unique<Compare>(op, std::move(*x), std::move(*y), at.line), at);
  }

  /// + - * / with a TIME or a date (operations.hpp, TimeArith): the standard's combinations
  /// only (ADD_TIME, ADD_TOD_TIME, ADD_DT_TIME, SUB_*, MUL_TIME, DIV_TIME); nothing if neither
  /// operand is one, an error for any other combination.
  std::optional<Result<Expr>> moment_arith(Op op, Expr& a, Expr& b, const Token& at) {
    const TypeKind x = a.lit == Expr::Lit::None ? a.node->type : TypeKind::Lint;
    const TypeKind y = b.lit == Expr::Lit::None ? b.node->type : TypeKind::Lint;
    const auto moment = [](TypeKind k) { return k == TypeKind::Time || is_calendar(k); };
    if (!moment(x) && !moment(y)) return std::nullopt;
    std::optional<TypeKind> result;
    const bool number_b = b.lit != Expr::Lit::None || numeric(y);
    const bool number_a = a.lit != Expr::Lit::None || numeric(x);
    if (op == Op::Add) {
      if (x == TypeKind::Time && y == TypeKind::Time) result = TypeKind::Time;
      if ((x == kTimeOfDay || x == kDateAndTime) && y == TypeKind::Time) result = x;
    } else if (op == Op::Sub) {
      if (x == y && x != TypeKind::Time) result = TypeKind::Time;  // DATE/TOD/DT - itself
      if (x == TypeKind::Time && y == TypeKind::Time) result = TypeKind::Time;
      if ((x == kTimeOfDay || x == kDateAndTime) && y == TypeKind::Time) result = x;
    } else if (op == Op::Mul) {
      if (x == TypeKind::Time && number_b) result = TypeKind::Time;
      if (y == TypeKind::Time && number_a) {
        std::swap(a, b);  // the factor second
        result = TypeKind::Time;
      }
    } else if (op == Op::Div) {
      if (x == TypeKind::Time && number_b) result = TypeKind::Time;
    }
    if (!result)
      return Result<Expr>(error_at(at, "'" + at.text + "' of " + name_of(x) + " and " + name_of(y) +
                                           " (not one of the standard's TIME " +
                                           "and date operations)"));
    NodePtr left = std::move(a.node);  // typed: the TIME or the date
    NodePtr right;
    if (b.lit == Expr::Lit::AnyReal || b.lit == Expr::Lit::Deferred) {
      auto r = coerce(std::move(b), b.lit == Expr::Lit::AnyReal ? TypeKind::Lreal : TypeKind::Lint,
                      "'" + at.text + "''s right side");
      if (!r) return Result<Expr>(r.error());
      right = std::move(*r);
    } else if (b.lit == Expr::Lit::AnyInt) {
      auto r = coerce(std::move(b), TypeKind::Lint, "'" + at.text + "''s right side");
      if (!r) return Result<Expr>(r.error());
      right = std::move(*r);
    } else {
      right = std::move(b.node);
    }
    return Result<Expr>(typed(
        std::make_unique<TimeArith>(op, *result, std::move(left), std::move(right), at.line), at));
  }

  Result<Expr> primary() {
    const Token t = peek();
    if (t.kind == Tok::String || t.kind == Tok::WString) {
      ++p_;
      const TypeKind k = t.kind == Tok::String ? TypeKind::String : TypeKind::Wstring;
      return typed(std::make_unique<StrConst>(k, t.text, t.line), t);
    }
    if (accept(Tok::LParen)) {
      auto e = expression();
      if (!e) return e;
      if (auto r = expect(Tok::RParen, "')'"); !r) return r.error();
      return e;
    }
    if (t.kind == Tok::Integer) {
      ++p_;
      Expr e;
      e.lit = Expr::Lit::AnyInt;
      e.iv = static_cast<std::int64_t>(t.integer);
      e.line = t.line;
      e.column = t.column;
      return e;
    }
    if (t.kind == Tok::Real) {
      ++p_;
      Expr e;
      e.lit = Expr::Lit::AnyReal;
      e.dv = t.real;
      e.line = t.line;
      e.column = t.column;
      return e;
    }
    if (t.kind == Tok::TypedHash) return typed_literal();
    if (t.kind != Tok::Ident) return fail("a value");
    if (t.text == "TRUE" || t.text == "FALSE") {
      ++p_;
      return typed(std::make_unique<IntConst>(TypeKind::Bool, t.text == "TRUE", t.line), t);
    }
    // MOD, AND, OR and XOR are operators and, called, the functions of the same name.
    const bool operator_function =
        t.text == "MOD" || t.text == "AND" || t.text == "OR" || t.text == "XOR";
    if (keyword(t.text) && !(operator_function && peek(1).kind == Tok::LParen))
      return fail("a value");
    if (peek(1).kind == Tok::LParen) return call();
    const auto v = variable_here();
    if (!v) return error_at(t, "'" + t.text + "' is not a variable of this block");
    ++p_;
    auto placed = place_of(*v, t);
    if (!placed) return placed.error();
    if (placed->aggregate())
      return error_at(t, "'" + t.text + "' is " + placed->data_type->name() +
                             ": name one of its elements or fields (a[i], s.x)");
    if (!supported(placed->type))
      return error_at(t, "'" + t.text + "' is of a type this engine does not compute with yet");
    const TypeKind type = placed->type;
    NodePtr value = read(std::move(*placed), t.line);
    if (peek().kind == Tok::Dot) {
      auto part = partial(type, t);
      if (!part) return part.error();
      return typed(std::make_unique<PartRead>(part->first, std::move(value), part->second, t.line),
                   t);
    }
    return typed(std::move(value), t);
  }

  /// After a variable of type `whole`: `.3`, `.%X3` (a bit), `.%B1`, `.%W1`, `.%D1` (a byte, word
  /// or double word of it; IEC 61131-3 Ed. 3, 6.5.6): the part's type and its place.
  Result<std::pair<TypeKind, int>> partial(TypeKind whole, const Token& var) {
    ++p_;  // .
    TypeKind part = TypeKind::Bool;
    int index = -1;
    const Token at = peek();
    if (accept(Tok::Integer)) {
      index = static_cast<int>(std::min<std::uint64_t>(at.integer, 1000));
    } else if (accept(Tok::Percent)) {
      const Token spec = peek();
      if (spec.kind != Tok::Ident || spec.text.size() < 2 ||
          spec.text.find_first_not_of("0123456789", 1) != std::string::npos)
        return fail("a partial access (%X3, %B1, %W0, %D1)");
      const char c = spec.text[0];
      part = c == 'X'   ? TypeKind::Bool
             : c == 'B' ? TypeKind::Byte
             : c == 'W' ? TypeKind::Word
             : c == 'D' ? TypeKind::Dword
                        : TypeKind::Any;
      if (part == TypeKind::Any) return fail("a partial access (%X3, %B1, %W0, %D1)");
      // Digits only (checked above); past 1000 it is out of every type's range anyway.
      std::uint64_t place = 0;
      for (std::size_t k = 1; k < spec.text.size() && place <= 1000; ++k)
        place = place * 10 + static_cast<std::uint64_t>(spec.text[k] - '0');
      index = static_cast<int>(std::min<std::uint64_t>(place, 1001));
      ++p_;
    } else {
      return fail("a bit's place after '.' (x.3 or x.%X3)");
    }
    if (!is_bits(whole))
      return error_at(var, "'" + var.text + "' is " + name_of(whole) +
                               ": partial access is to a bit string (BYTE, WORD, DWORD, LWORD)");
    const int count = width(whole) / width(part);
    if (width(part) >= width(whole) || index < 0 || index >= count)
      return error_at(
          at, std::string("'") + var.text + "' (" + name_of(whole) + ") has " +
                  (width(part) >= width(whole)
                       ? std::string("no ") + name_of(part) + " parts"
                       : std::to_string(count) + " " +
                             (part == TypeKind::Bool ? "bits" : std::string(name_of(part)) + "s") +
                             ", 0 to " + std::to_string(count - 1)));
    return std::pair{part, index};
  }

  /// CHAR_TO_STRING ('a' -> 'a', one character long), STRING_TO_CHAR (the first character, $00
  /// of an empty string), the same for WCHAR and WSTRING, and a CHAR or WCHAR to or from an
  /// integer or a bit string (its code, wrapped as the target's type).
  Result<Expr> char_conversion(const Token& name, TypeKind from, TypeKind to, NodePtr x) {
    const bool wide =
        from == kWchar || to == kWchar || from == TypeKind::Wstring || to == TypeKind::Wstring;
    const bool narrow =
        from == kChar || to == kChar || from == TypeKind::String || to == TypeKind::String;
    if (is_string(to) || is_string(from)) {
      if (wide && narrow)
        return error_at(name, name.text + " is not offered: a CHAR goes with a STRING, a WCHAR " +
                                  "with a WSTRING");
      if (is_string(to))
        return typed(std::make_unique<CharToString>(to, std::move(x), name.line), name);
      return typed(std::make_unique<StringToChar>(to, std::move(x), name.line), name);
    }
    const auto code = [](TypeKind k) { return is_int(k) || is_bits(k) || is_char(k); };
    if (!code(from) || !code(to))
      return error_at(name, name.text + ": a CHAR or WCHAR converts to and from an integer, a " +
                                "bit string or a string only");
    return typed(std::make_unique<Convert>(to, std::move(x), name.line), name);
  }

  Result<Expr> typed_literal() {
    const Token t = peek();
    auto type = type_named(t.text);
    if (!type) type = prefix_named(t.text);
    if (!type) return error_at(t, "'" + t.text + "#' is not an elementary type's literal");
    ++p_;
    if (peek().kind == Tok::Moment) {
      // Parsed as a port's value is, so that ST and the .sys files read literals alike.
      const Token m = peek();
      ++p_;
      const rt::DataType* rt_type = rt::find_builtin_type(*type == TypeKind::Time ? "TIME"
                                                          : *type == kDate        ? "DATE"
                                                          : *type == kTimeOfDay   ? "TOD"
                                                                                  : "DT");
      if (!rt_type || (*type != TypeKind::Time && !is_calendar(*type)))
        return error_at(t, t.text + "# before a duration or a date");
      std::uint64_t raw = 0;
      // The runtime also reads bare numbers (what FORTE boot files carry); written in ST a
      // duration has its units and a date its dashes or colons.
      const bool written_out = *type == TypeKind::Time
                                   ? m.text.find_first_not_of("0123456789_.+-") != std::string::npos
                                   : m.text.find_first_of("-:") != std::string::npos;
      if (!written_out || !rt_type->parse(t.text + "#" + m.text, &raw).empty())
        return error_at(
            t, t.text + "#" + m.text + " is not a " + name_of(*type) +
                   (*type == TypeKind::Time ? " (e.g. T#1h2m3s, T#-5ms, T#1.5s)"
                    : *type == kDate        ? " (e.g. D#2024-01-31)"
                    : *type == kTimeOfDay   ? " (e.g. TOD#12:30:15.25; 0-23 h, 0-59 min and s)"
                                            : " (e.g. DT#2024-01-31-12:30:15.25)"));
      return typed(std::make_unique<IntConst>(*type, static_cast<std::int64_t>(raw), t.line), t);
    }
    if ((peek().kind == Tok::String || peek().kind == Tok::WString) && is_char(*type)) {
      const Token v = peek();
      const TypeKind k = v.kind == Tok::String ? TypeKind::String : TypeKind::Wstring;
      const StrConst text(k, v.text, v.line);
      const auto unit = char_of_literal(text, *type);
      if (!unit)
        return error_at(t, t.text + "# before one character " +
                               (*type == kChar ? "in 'quotes'" : "in \"double quotes\""));
      ++p_;
      return typed(std::make_unique<IntConst>(*type, *unit, t.line), t);
    }
    if (is_char(*type))
      return error_at(t, t.text + "# before one character " +
                             (*type == kChar ? "in 'quotes'" : "in \"double quotes\""));
    if (peek().kind == Tok::String || peek().kind == Tok::WString) {
      const Token v = peek();
      const TypeKind k = v.kind == Tok::String ? TypeKind::String : TypeKind::Wstring;
      if (*type != k)
        return error_at(
            t, t.text + "# before " + (k == TypeKind::String ? "a 'string'" : "a \"wide string\""));
      ++p_;
      return typed(std::make_unique<StrConst>(k, v.text, t.line), t);
    }
    bool negative = false;
    if (accept(Tok::Minus))
      negative = true;
    else
      accept(Tok::Plus);
    const Token v = peek();
    if (*type == TypeKind::Bool && v.kind == Tok::Ident &&
        (v.text == "TRUE" || v.text == "FALSE")) {
      ++p_;
      return typed(std::make_unique<IntConst>(TypeKind::Bool, v.text == "TRUE", t.line), t);
    }
    if (v.kind == Tok::Integer) {
      ++p_;
      auto iv = static_cast<std::int64_t>(v.integer);
      if (negative) iv = static_cast<std::int64_t>(0u - v.integer);
      if (!is_real(*type) && !fits(*type, iv, negative))
        return error_at(
            t, t.text + "#" + (negative ? "-" : "") + v.text + " is not a value of " + t.text);
      if (is_real(*type))
        return typed(std::make_unique<RealConst>(*type, static_cast<double>(iv), t.line), t);
      return typed(std::make_unique<IntConst>(*type, iv, t.line), t);
    }
    if (v.kind == Tok::Real) {
      ++p_;
      if (!is_real(*type)) return error_at(t, t.text + "# of a real number");
      return typed(std::make_unique<RealConst>(*type, negative ? -v.real : v.real, t.line), t);
    }
    return fail("a literal after " + t.text + "#");
  }

  Result<Expr> call() {
    const Token name = peek();
    p_ += 2;  // NAME (
    std::vector<Expr> args;
    if (!accept(Tok::RParen)) {
      do {
        if (args.size() >= 64) return error_at(name, name.text + " with more than 64 arguments");
        auto a = expression();
        if (!a) return a;
        args.push_back(std::move(*a));
      } while (accept(Tok::Comma));
      if (auto r = expect(Tok::RParen, "')'"); !r) return r.error();
    }
    const std::string& n = name.text;
    // 4diac's TIME_IN_S_TO_LINT and its kind (the IDE's F_TIME_IN_*): a duration in a unit the
    // name says. TIME_TO_LINT is not offered: the standard leaves its unit open.
    if (n.rfind("TIME_IN_", 0) == 0) {
      static constexpr std::pair<const char*, std::int64_t> kUnits[] = {
          {"NS", 1}, {"US", 1'000}, {"MS", 1'000'000}, {"S", 1'000'000'000}};
      const auto sep = n.find("_TO_");
      const std::string unit = sep == std::string::npos ? "" : n.substr(8, sep - 8);
      const auto to = sep == std::string::npos ? std::nullopt : type_named(n.substr(sep + 4));
      std::int64_t per = 0;
      for (const auto& [u, ns] : kUnits)
        if (unit == u) per = ns;
      if (!per || !to ||
          (*to != TypeKind::Dint && *to != TypeKind::Lint && *to != TypeKind::Udint &&
           *to != TypeKind::Ulint && *to != TypeKind::Lreal))
        return error_at(name, "unknown function '" + n +
                                  "' (TIME_IN_{S,MS,US,NS}_TO_{DINT,LINT,UDINT,ULINT,LREAL})");
      if (args.size() != 1) return error_at(name, n + " takes one argument");
      auto x = coerce(std::move(args[0]), TypeKind::Time, n + "'s argument");
      if (!x) return x.error();
      return typed(std::make_unique<TimeIn>(*to, per, std::move(*x), name.line), name);
    }
    if (n == "CONCAT_DATE_TOD") {
      if (args.size() != 2) return error_at(name, n + " takes two arguments (a DATE, a TOD)");
      auto d = coerce(std::move(args[0]), kDate, n + "'s first argument");
      if (!d) return d.error();
      auto tod = coerce(std::move(args[1]), kTimeOfDay, n + "'s second argument");
      if (!tod) return tod.error();
      return typed(
          std::make_unique<ConcatDateTod>(kDateAndTime, std::move(*d), std::move(*tod), name.line),
          name);
    }
    if (auto r = bcd_call(name, args)) return std::move(*r);
    // X_TO_Y and TRUNC; 4diac 3.0's X_AS_STRING and STRING_AS_X are X_TO_STRING, STRING_TO_X.
    if (const auto sep = as_or_to(n); sep != std::string::npos) {
      const auto from = type_named(n.substr(0, sep));
      const auto to = type_named(n.substr(sep + 4));
      if (!from || !to) return error_at(name, "unknown function '" + n + "'");
      if (args.size() != 1) return error_at(name, n + " takes one argument");
      auto x = coerce(std::move(args[0]), *from, n + "'s argument");
      if (!x) return x.error();
      const auto moment = [](TypeKind k) { return k == TypeKind::Time || is_calendar(k); };
      if (is_char(*from) || is_char(*to)) return char_conversion(name, *from, *to, std::move(*x));
      if (is_string(*to)) {
        const rt::DataType* ft = rt::find_builtin_type(name_of(*from));
        if (!ft) return error_at(name, "unknown function '" + n + "'");
        return typed(std::make_unique<ToString>(*to, std::move(*x), ft, name.line), name);
      }
      if (is_string(*from)) {
        const rt::DataType* tt = rt::find_builtin_type(name_of(*to));
        if (!tt) return error_at(name, "unknown function '" + n + "'");
        return typed(std::make_unique<FromString>(*to, std::move(*x), tt, name.line), name);
      }
      if (*from == kDateAndTime && (*to == kDate || *to == kTimeOfDay))
        return typed(std::make_unique<DateTimePart>(*to, *to == kDate, std::move(*x), name.line),
                     name);
      if (*from == *to && moment(*from)) return typed(std::move(*x), name);  // LTIME_TO_TIME
      if (moment(*from) || moment(*to))
        return error_at(name, n + ": conversions of TIME and dates to and from numbers are not "
                                  "offered (the standard leaves their unit to the implementer): "
                                  "TIME_IN_MS_TO_LINT(t) counts a TIME in ms, n * T#1ms makes "
                                  "one");
      return typed(std::make_unique<Convert>(*to, std::move(*x), name.line), name);
    }
    if (auto r = string_call(name, args)) return std::move(*r);
    if (auto r = operator_call(name, args)) return std::move(*r);
    if (n == "TRUNC") {
      if (args.size() != 1) return error_at(name, "TRUNC takes one argument");
      const TypeKind t = args[0].lit != Expr::Lit::None ? TypeKind::Lreal : args[0].node->type;
      if (!is_real(t)) return error_at(name, "TRUNC of a real number");
      auto x = coerce(std::move(args[0]), t, "TRUNC's argument");
      if (!x) return x.error();
      return typed(std::make_unique<Truncate>(TypeKind::Dint, std::move(*x), name.line), name);
    }
    struct FnName {
      const char* name;
      Fn fn;
      int min_args, max_args;
    };
    static constexpr FnName kFns[] = {
        {"ABS", Fn::Abs, 1, 1},   {"SQRT", Fn::Sqrt, 1, 1}, {"LN", Fn::Ln, 1, 1},
        {"LOG", Fn::Log, 1, 1},   {"EXP", Fn::Exp, 1, 1},   {"SIN", Fn::Sin, 1, 1},
        {"COS", Fn::Cos, 1, 1},   {"TAN", Fn::Tan, 1, 1},   {"ASIN", Fn::Asin, 1, 1},
        {"ACOS", Fn::Acos, 1, 1}, {"ATAN", Fn::Atan, 1, 1}, {"EXPT", Fn::Expt, 2, 2},
        {"MIN", Fn::Min, 2, 64},  {"MAX", Fn::Max, 2, 64},  {"LIMIT", Fn::Limit, 3, 3},
        {"SEL", Fn::Sel, 3, 3},   {"MUX", Fn::Mux, 2, 64},  {"SHL", Fn::Shl, 2, 2},
        {"SHR", Fn::Shr, 2, 2},   {"ROL", Fn::Rol, 2, 2},   {"ROR", Fn::Ror, 2, 2},
    };
    const FnName* f = nullptr;
    for (const auto& k : kFns)
      if (n == k.name) f = &k;
    if (!f) return error_at(name, "unknown function '" + n + "'");
    const int count = static_cast<int>(args.size());
    if (count < f->min_args || count > f->max_args)
      return error_at(
          name, n + " takes " + std::to_string(f->min_args) +
                    (f->max_args != f->min_args ? " or more arguments"
                                                : (f->min_args == 1 ? " argument" : " arguments")));
    // The type of the values: the common type of the value arguments (SEL's and MUX's selector
    // and the shifts' count aside).
    const std::size_t first = (f->fn == Fn::Sel || f->fn == Fn::Mux) ? 1 : 0;
    const bool shift = f->fn == Fn::Shl || f->fn == Fn::Shr || f->fn == Fn::Rol || f->fn == Fn::Ror;
    const std::size_t last = shift ? 1 : args.size();
    std::optional<TypeKind> type;
    bool any_real_literal = false;
    for (std::size_t k = first; k < last; ++k) {
      if (args[k].lit == Expr::Lit::AnyReal ||
          (args[k].lit == Expr::Lit::Deferred && is_real(args[k].deferred_type)))
        any_real_literal = true;
      if (args[k].lit != Expr::Lit::None || text_among_chars(args[k], args)) continue;
      const TypeKind t = args[k].node->type;
      if (!type || implicit(*type, t)) {
        type = t;
      } else if (!implicit(t, *type)) {
        return error_at(name, n + ": " + name_of(*type) + " and " + name_of(t) +
                                  " do not mix without a conversion");
      }
    }
    const bool real_fn = f->fn == Fn::Sqrt || f->fn == Fn::Ln || f->fn == Fn::Log ||
                         f->fn == Fn::Exp || f->fn == Fn::Sin || f->fn == Fn::Cos ||
                         f->fn == Fn::Tan || f->fn == Fn::Asin || f->fn == Fn::Acos ||
                         f->fn == Fn::Atan || f->fn == Fn::Expt;
    // By value: a call on literals only is built later, for the type its use asks for, when
    // this function's locals are gone.
    auto check = [this, n, real_fn, shift, fn = f->fn, at = name](TypeKind t) -> Result<bool> {
      if (real_fn && !is_real(t))
        return error_at(at, n + " of " + name_of(t) + " (a real number; convert it)");
      if (shift && !is_bits(t)) return error_at(at, n + " of " + name_of(t) + " (a bit string)");
      const bool magnitude = numeric(t) || t == TypeKind::Time || is_calendar(t);
      if ((fn == Fn::Abs && !numeric(t) && t != TypeKind::Time) ||
          ((fn == Fn::Min || fn == Fn::Max || fn == Fn::Limit) && !magnitude))
        return error_at(at, n + " of " + name_of(t) + " (a number, a TIME or a date)");
      return true;
    };
    // Builds the call for values of type `t` (the arguments made values of it).
    auto shared = std::make_shared<std::vector<Expr>>(std::move(args));
    const Fn fn = f->fn;
    const int line = name.line;
    auto build = [this, shared, fn, first, last, line, n, check](TypeKind t) -> Result<NodePtr> {
      if (auto ok = check(t); !ok) return ok.error();
      std::vector<NodePtr> nodes;
      for (std::size_t k = 0; k < shared->size(); ++k) {
        Expr& a = (*shared)[k];
        TypeKind want = t;
        if (k < first) want = fn == Fn::Sel ? TypeKind::Bool : TypeKind::Lint;
        if (k >= last) want = TypeKind::Lint;
        if ((k < first || k >= last) && a.lit == Expr::Lit::None && want == TypeKind::Lint &&
            is_int(a.node->type))
          want = a.node->type;  // any integer selects or counts
        auto x = coerce(std::move(a), want, n + "'s argument " + std::to_string(k + 1));
        if (!x) return x.error();
        nodes.push_back(std::move(*x));
      }
      return NodePtr(std::make_unique<Call>(fn, t, std::move(nodes), line));
    };
    if (!type && !real_fn) {
      // Only literals give the values: the call takes the type its use asks for.
      Expr e;
      e.lit = Expr::Lit::Deferred;
      e.deferred_type = any_real_literal ? TypeKind::Lreal : TypeKind::Lint;
      e.build = build;
      e.line = name.line;
      e.column = name.column;
      return e;
    }
    if (!type) type = TypeKind::Lreal;
    auto node = build(*type);
    if (!node) return node.error();
    return typed(std::move(*node), name);
  }

  /// Where a conversion's name splits: at "_TO_", or at "_AS_" with a STRING or WSTRING on one
  /// side (4diac 3.0's names for the same functions); npos if it is none.
  static std::size_t as_or_to(const std::string& n) {
    if (const auto sep = n.find("_TO_"); sep != std::string::npos) return sep;
    const auto sep = n.find("_AS_");
    if (sep == std::string::npos) return sep;
    const std::string a = n.substr(0, sep), b = n.substr(sep + 4);
    return a == "STRING" || a == "WSTRING" || b == "STRING" || b == "WSTRING" ? sep
                                                                              : std::string::npos;
  }

  /// USINT_TO_BCD_BYTE, UINT_TO_BCD_WORD, UDINT_TO_BCD_DWORD, ULINT_TO_BCD_LWORD and back
  /// (BYTE_BCD_TO_USINT...); nothing if `name` is none of them.
  std::optional<Result<Expr>> bcd_call(const Token& name, std::vector<Expr>& args) {
    struct Pair {
      const char* number;
      const char* bits;
      TypeKind n, b;
      int width;
    };
    static constexpr Pair kPairs[] = {
        {"USINT", "BYTE", TypeKind::Usint, TypeKind::Byte, 8},
        {"UINT", "WORD", TypeKind::Uint, TypeKind::Word, 16},
        {"UDINT", "DWORD", TypeKind::Udint, TypeKind::Dword, 32},
        {"ULINT", "LWORD", TypeKind::Ulint, TypeKind::Lword, 64},
    };
    for (const Pair& p : kPairs) {
      const bool encode = name.text == std::string(p.number) + "_TO_BCD_" + p.bits;
      if (!encode && name.text != std::string(p.bits) + "_BCD_TO_" + p.number) continue;
      if (args.size() != 1) return Result<Expr>(error_at(name, name.text + " takes one argument"));
      auto x = coerce(std::move(args[0]), encode ? p.n : p.b, name.text + "'s argument");
      if (!x) return Result<Expr>(x.error());
      return Result<Expr>(typed(
          std::make_unique<Bcd>(encode ? p.b : p.n, encode, p.width, std::move(*x), name.line),
          name));
    }
    return std::nullopt;
  }

  /// A typed expression of a string type (an error naming `what` otherwise).
  Result<NodePtr> string_argument(Expr e, const std::string& what) {
    if (e.lit != Expr::Lit::None || !is_string(e.node->type))
      return error_at(e, what + " is not a STRING or WSTRING");
    return std::move(e.node);
  }
  /// An integer argument (a length, a position) as whatever integer type it has.
  Result<NodePtr> integer_argument(Expr e, const std::string& what) {
    if (e.lit == Expr::Lit::None && is_int(e.node->type)) return std::move(e.node);
    if (e.lit == Expr::Lit::AnyInt || e.lit == Expr::Lit::Deferred)
      return coerce(std::move(e), TypeKind::Lint, what);
    return error_at(e, what + " is not an integer");
  }

  /// LEN, FIND, LEFT, RIGHT, MID, CONCAT, INSERT, DELETE, REPLACE (string_ops.hpp); nothing if
  /// `name` is none of them.
  std::optional<Result<Expr>> string_call(const Token& name, std::vector<Expr>& args) {
    struct Shape {
      const char* name;
      StrFn fn;
      int strings, integers;  ///< the arguments: strings first, then integers
    };
    static constexpr Shape kShapes[] = {
        {"LEN", StrFn::Len, 1, 0},         {"FIND", StrFn::Find, 2, 0},
        {"LEFT", StrFn::Left, 1, 1},       {"RIGHT", StrFn::Right, 1, 1},
        {"MID", StrFn::Mid, 1, 2},         {"CONCAT", StrFn::Concat, 2, 0},
        {"INSERT", StrFn::Insert, 2, 1},   {"DELETE", StrFn::Delete, 1, 2},
        {"REPLACE", StrFn::Replace, 2, 2},
    };
    const Shape* shape = nullptr;
    for (const auto& k : kShapes)
      if (name.text == k.name) shape = &k;
    if (!shape) return std::nullopt;
    const std::string& n = name.text;
    const std::size_t want = static_cast<std::size_t>(shape->strings + shape->integers);
    if (shape->fn == StrFn::Concat ? args.size() < 2 : args.size() != want)
      return Result<Expr>(
          error_at(name, n + " takes " +
                             (shape->fn == StrFn::Concat
                                  ? std::string("two or more strings")
                                  : std::to_string(want) + " argument" + (want == 1 ? "" : "s"))));
    const std::size_t strings =
        shape->fn == StrFn::Concat ? args.size() : static_cast<std::size_t>(shape->strings);
    std::vector<NodePtr> nodes;
    std::optional<TypeKind> kind;
    for (std::size_t k = 0; k < args.size(); ++k) {
      const std::string what = n + "'s argument " + std::to_string(k + 1);
      auto x = k < strings ? string_argument(std::move(args[k]), what)
                           : integer_argument(std::move(args[k]), what);
      if (!x) return Result<Expr>(x.error());
      if (k < strings) {
        if (kind && *kind != (*x)->type)
          return Result<Expr>(error_at(name, n + " of a STRING and a WSTRING (convert one)"));
        kind = (*x)->type;
      }
      nodes.push_back(std::move(*x));
    }
    if (shape->fn == StrFn::Len || shape->fn == StrFn::Find) {
      // An integer of the type its use asks for (ANY_INT), INT where nothing asks.
      auto shared = std::make_shared<std::vector<NodePtr>>(std::move(nodes));
      const StrFn fn = shape->fn;
      const int line = name.line;
      Expr e;
      e.lit = Expr::Lit::Deferred;
      e.deferred_type = TypeKind::Int;
      e.build = [shared, fn, line, n, name, this](TypeKind t) -> Result<NodePtr> {
        if (!is_int(t)) return error_at(name, n + " gives an integer, not " + name_of(t));
        if (shared->empty()) return error_at(name, n + " used twice");
        return NodePtr(std::make_unique<StringCall>(fn, t, std::move(*shared), line));
      };
      e.line = name.line;
      e.column = name.column;
      return Result<Expr>(std::move(e));
    }
    return Result<Expr>(
        typed(std::make_unique<StringCall>(shape->fn, *kind, std::move(nodes), name.line), name));
  }

  /// The operators as functions, the way the IDE's function blocks name them: ADD and MUL of
  /// two or more, SUB, DIV, MOD, MOVE; the comparisons GT, GE, EQ, LE, LT of two or more (true
  /// when each neighbouring pair is in order: GT(a, b, c) is a > b AND b > c) and NE of two.
  std::optional<Result<Expr>> operator_call(const Token& name, std::vector<Expr>& args) {
    struct Named {
      const char* name;
      Op op;
      bool chain;  ///< a comparison of two or more
      std::size_t min, max;
    };
    static constexpr Named kOps[] = {
        {"ADD", Op::Add, false, 2, 64}, {"MUL", Op::Mul, false, 2, 64},
        {"SUB", Op::Sub, false, 2, 2},  {"DIV", Op::Div, false, 2, 2},
        {"MOD", Op::Mod, false, 2, 2},  {"GT", Op::Gt, true, 2, 64},
        {"GE", Op::Ge, true, 2, 64},    {"EQ", Op::Eq, true, 2, 64},
        {"LE", Op::Le, true, 2, 64},    {"LT", Op::Lt, true, 2, 64},
        {"NE", Op::Ne, true, 2, 2},     {"AND", Op::And, false, 2, 64},
        {"OR", Op::Or, false, 2, 64},   {"XOR", Op::Xor, false, 2, 64},
    };
    const std::string& n = name.text;
    if (n == "MOVE") {
      if (args.size() != 1) return Result<Expr>(error_at(name, "MOVE takes one argument"));
      return Result<Expr>(std::move(args[0]));
    }
    const Named* op = nullptr;
    for (const auto& k : kOps)
      if (n == k.name) op = &k;
    if (!op) return std::nullopt;
    if (args.size() < op->min || args.size() > op->max)
      return Result<Expr>(error_at(
          name, n + (op->max == 2 ? " takes two arguments" : " takes two or more arguments")));
    Token at = name;
    at.text = n;
    if (!op->chain || args.size() == 2) {
      // A left fold through the operator's own typing.
      Expr acc = std::move(args[0]);
      for (std::size_t k = 1; k < args.size(); ++k) {
        auto r = binary(op->op, std::move(acc), std::move(args[k]), at);
        if (!r) return Result<Expr>(r.error());
        acc = std::move(*r);
      }
      return Result<Expr>(std::move(acc));
    }
    // A chain: every argument converted once to the common type of all, each evaluated once.
    std::optional<TypeKind> type;
    for (const Expr& a : args) {
      if (a.lit != Expr::Lit::None || text_among_chars(a, args)) continue;
      const TypeKind t = a.node->type;
      if (!type || implicit(*type, t))
        type = t;
      else if (!implicit(t, *type))
        return Result<Expr>(error_at(name, n + ": " + name_of(*type) + " and " + name_of(t) +
                                               " do not mix without a conversion"));
    }
    if (!type)
      type = std::any_of(args.begin(), args.end(),
                         [](const Expr& a) { return a.lit == Expr::Lit::AnyReal; })
                 ? TypeKind::Lreal
                 : TypeKind::Lint;
    std::vector<NodePtr> nodes;
    for (std::size_t k = 0; k < args.size(); ++k) {
      auto x = coerce(std::move(args[k]), *type, n + "'s argument " + std::to_string(k + 1));
      if (!x) return Result<Expr>(x.error());
      nodes.push_back(std::move(*x));
    }
    return Result<Expr>(
        typed(std::make_unique<CompareChain>(op->op, std::move(nodes), name.line), name));
  }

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

Result<Code> compile_algorithm(std::string_view text, const Scope& scope) {
  auto tokens = tokenize(text);
  if (!tokens) return tokens.error();
  Compiler c(std::move(*tokens), scope);
  return c.algorithm();
}

Result<Condition> compile_condition(std::string_view text, const Scope& scope) {
  auto tokens = tokenize(text);
  if (!tokens) return tokens.error();
  Compiler c(std::move(*tokens), scope);
  return c.condition();
}

}  // namespace jb::st
