// Statements: VAR_TEMP, assignments, IF, CASE, FOR, WHILE, REPEAT.
#include "compiler.hpp"

namespace jb::st {

auto Compiler::temps() -> Result<bool> {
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

auto Compiler::temp_array(const std::vector<Token>& names) -> Result<bool> {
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

auto Compiler::statements(std::initializer_list<const char*> ends) -> Result<Statements> {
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

auto Compiler::case_label_ahead() const -> bool {
  const Token& t = peek();
  return t.kind == Tok::Integer || t.kind == Tok::TypedHash ||
         (t.kind == Tok::Minus && peek(1).kind == Tok::Integer);
}

auto Compiler::statement() -> Result<StatementPtr> {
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
  if (v->read_only) return error_at(t, "'" + t.text + "' may not be written here");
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
        bits == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1, std::move(*value), line));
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

auto Compiler::whole_assignment(Place target, const Token& name, int line) -> Result<StatementPtr> {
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

auto Compiler::bool_expression(const char* what) -> Result<NodePtr> {
  auto e = expression();
  if (!e) return e.error();
  return coerce(std::move(*e), TypeKind::Bool, what);
}

auto Compiler::if_statement() -> Result<StatementPtr> {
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

auto Compiler::case_value(TypeKind selector) -> Result<std::int64_t> {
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
    return error_at(
        at, std::to_string(e->iv) + " is not a value of the selector's type " + name_of(selector));
  return e->iv;
}

auto Compiler::case_statement() -> Result<StatementPtr> {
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

auto Compiler::for_statement() -> Result<StatementPtr> {
  auto s = std::make_unique<For>(peek().line);
  ++p_;  // FOR
  const Token var = peek();
  if (var.kind != Tok::Ident) return fail("FOR's control variable");
  const auto v = variable(var.text);
  if (!v) return error_at(var, "'" + var.text + "' is not a variable of this block");
  if (v->read_only) return error_at(var, "'" + var.text + "' may not be written here");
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

auto Compiler::while_statement() -> Result<StatementPtr> {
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

auto Compiler::repeat_statement() -> Result<StatementPtr> {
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

}  // namespace jb::st
