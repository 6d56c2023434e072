// Expressions: the operators by precedence, literals, typing and the implicit conversions.
#include "compiler.hpp"

namespace jb::st {

auto Compiler::text_among_chars(const Expr& a, const std::vector<Expr>& args) -> bool {
  if (a.lit != Expr::Lit::None || !is_string(a.node->type) || !a.node->constant()) return false;
  return std::any_of(args.begin(), args.end(), [](const Expr& x) {
    return x.lit == Expr::Lit::None && is_char(x.node->type);
  });
}

auto Compiler::char_of_literal(const Node& text, TypeKind to) -> std::optional<std::int64_t> {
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

auto Compiler::coerce(Expr e, TypeKind to, const std::string& what) -> Result<NodePtr> {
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
  if (implicit(from, to)) return NodePtr(std::make_unique<Convert>(to, std::move(e.node), e.line));
  return error_at(e, what + " is " + name_of(to) + ", the value is " + name_of(from) +
                         " (convert it: " + name_of(from) + "_TO_" + name_of(to) + ")");
}

auto Compiler::common(const Expr& a, const Expr& b, const Token& op) -> Result<TypeKind> {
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

auto Compiler::typed(NodePtr n, const Token& at) -> Expr {
  Expr e;
  e.node = std::move(n);
  e.line = at.line;
  e.column = at.column;
  return e;
}

auto Compiler::nest_ok() const -> Result<bool> {
  if (depth_ > kMaxNesting)
    return error_at(peek(), "nested more than " + std::to_string(kMaxNesting) +
                                " levels deep (parentheses, unary operators or statements)");
  return true;
}

auto Compiler::expression() -> Result<Expr> {
  Nest n(depth_);
  if (auto ok = nest_ok(); !ok) return ok.error();
  return or_expr();
}

auto Compiler::and_expr() -> Result<Expr> {
  return left_assoc(&Compiler::eq_expr, {{Tok::Amp, Op::And}}, {{"AND", Op::And}});
}

auto Compiler::eq_expr() -> Result<Expr> {
  return left_assoc(&Compiler::rel_expr, {{Tok::Eq, Op::Eq}, {Tok::Ne, Op::Ne}}, {});
}

auto Compiler::rel_expr() -> Result<Expr> {
  return left_assoc(&Compiler::add_expr,
                    {{Tok::Lt, Op::Lt}, {Tok::Le, Op::Le}, {Tok::Gt, Op::Gt}, {Tok::Ge, Op::Ge}},
                    {});
}

auto Compiler::add_expr() -> Result<Expr> {
  return left_assoc(&Compiler::mul_expr, {{Tok::Plus, Op::Add}, {Tok::Minus, Op::Sub}}, {});
}

auto Compiler::mul_expr() -> Result<Expr> {
  return left_assoc(&Compiler::unary, {{Tok::Star, Op::Mul}, {Tok::Slash, Op::Div}},
                    {{"MOD", Op::Mod}});
}

auto Compiler::unary() -> Result<Expr> {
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

auto Compiler::power() -> Result<Expr> {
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

auto Compiler::binary(Op op, Expr a, Expr b, const Token& at) -> Result<Expr> {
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

auto Compiler::moment_arith(Op op, Expr& a, Expr& b, const Token& at)
    -> std::optional<Result<Expr>> {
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

auto Compiler::primary() -> Result<Expr> {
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

auto Compiler::partial(TypeKind whole, const Token& var) -> Result<std::pair<TypeKind, int>> {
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

}  // namespace jb::st
