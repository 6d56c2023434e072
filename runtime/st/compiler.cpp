#include "compiler.hpp"

namespace jb::st {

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

auto Compiler::algorithm() -> Result<Code> {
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

auto Compiler::condition() -> Result<Condition> {
  auto e = expression();
  if (!e) return e.error();
  if (peek().kind != Tok::End) return fail("the end of the condition");
  auto n = coerce(std::move(*e), TypeKind::Bool, "the condition");
  if (!n) return n.error();
  Condition c;
  c.node_ = std::move(*n);
  return c;
}

auto Compiler::is_word(const char* w, std::size_t ahead) const -> bool {
  return peek(ahead).kind == Tok::Ident && peek(ahead).text == w;
}

auto Compiler::where(const Token& t) -> std::string {
  return "line " + std::to_string(t.line) + ", column " + std::to_string(t.column) + ": ";
}

auto Compiler::fail(const std::string& expected) const -> Error {
  const Token& t = peek();
  const std::string got = t.kind == Tok::End ? "the end" : "'" + t.text + "'";
  return Error{where(t) + "expected " + expected + ", found " + got};
}

auto Compiler::error_at(const Expr& e, const std::string& what) const -> Error {
  return Error{"line " + std::to_string(e.line) + ", column " + std::to_string(e.column) + ": " +
               what};
}

auto Compiler::accept(Tok k) -> bool {
  if (peek().kind != k) return false;
  ++p_;
  return true;
}

auto Compiler::expect(Tok k, const char* what) -> Result<bool> {
  if (!accept(k)) return fail(what);
  return true;
}

auto Compiler::expect_word(const char* w) -> Result<bool> {
  if (!is_word(w)) return fail(w);
  ++p_;
  return true;
}

auto Compiler::keyword(const std::string& w) -> bool {
  static const char* const kWords[] = {
      "IF",        "THEN",   "ELSIF",   "ELSE",       "END_IF",       "CASE",     "OF",
      "END_CASE",  "FOR",    "TO",      "BY",         "DO",           "END_FOR",  "WHILE",
      "END_WHILE", "REPEAT", "UNTIL",   "END_REPEAT", "EXIT",         "CONTINUE", "RETURN",
      "AND",       "OR",     "XOR",     "NOT",        "MOD",          "TRUE",     "FALSE",
      "VAR_TEMP",  "VAR",    "END_VAR", "ALGORITHM",  "END_ALGORITHM"};
  return std::any_of(std::begin(kWords), std::end(kWords), [&](const char* k) { return w == k; });
}

auto Compiler::variable(const std::string& name) const -> std::optional<Var> {
  for (const auto& [n, v] : temps_)
    if (n == name) return v;
  if (const Scope::Variable* v = scope_.find(name))
    return Var{v->type, v->storage, v->data_type, v->read_only};
  return std::nullopt;
}

auto Compiler::variable_here() -> std::optional<Var> {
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

auto Compiler::place_of(const Var& v, const Token& name) -> Result<Place> {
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
        return error_at(field, "'" + pl.data_type->name() + "' has no field '" + field.text + "'");
      ++p_;
      advance(f->offset);
      pl.data_type = f->type;
      pl.type = engine_kind(*f->type);
      continue;
    }
    return pl;
  }
}

auto Compiler::same_name(const std::string& a, const std::string& b) -> bool {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::toupper(static_cast<unsigned char>(a[k])) !=
        std::toupper(static_cast<unsigned char>(b[k])))
      return false;
  return true;
}

auto Compiler::read(Place pl, int line) -> NodePtr {
  if (pl.steps.empty()) return make_variable(pl.type, pl.base, line);
  return std::make_unique<ElementRead>(pl.type, Address(pl.base, std::move(pl.steps)), line);
}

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
