// Calls of the standard functions (conversions, numerical, selection, shifts, strings, BCD, TIME):
// what the IEC 61131-3 function blocks run (blocks/iec61131: each block is one such call).
#include "compiler.hpp"

namespace jb::st {

auto Compiler::char_conversion(const Token& name, TypeKind from, TypeKind to, NodePtr x)
    -> Result<Expr> {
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

auto Compiler::typed_literal() -> Result<Expr> {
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
      return error_at(t,
                      t.text + "#" + m.text + " is not a " + name_of(*type) +
                          (*type == TypeKind::Time ? " (e.g. T#1h2m3s, T#-5ms, T#1.5s)"
                           : *type == kDate        ? " (e.g. D#2024-01-31)"
                           : *type == kTimeOfDay ? " (e.g. TOD#12:30:15.25; 0-23 h, 0-59 min and s)"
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
  if (*type == TypeKind::Bool && v.kind == Tok::Ident && (v.text == "TRUE" || v.text == "FALSE")) {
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

auto Compiler::call() -> Result<Expr> {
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
    // An integer of the type its use asks for (IEC 61131-3's TRUNC is ANY_REAL to ANY_INT),
    // DINT where nothing asks.
    auto shared = std::make_shared<NodePtr>(std::move(*x));
    const int line = name.line;
    Expr e;
    e.lit = Expr::Lit::Deferred;
    e.deferred_type = TypeKind::Dint;
    e.build = [shared, line, name, this](TypeKind to) -> Result<NodePtr> {
      if (!is_int(to))
        return error_at(name, std::string("TRUNC gives an integer, not ") + name_of(to));
      if (!*shared) return error_at(name, "TRUNC used twice");
      return NodePtr(std::make_unique<Truncate>(to, std::move(*shared), line));
    };
    e.line = name.line;
    e.column = name.column;
    return e;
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

auto Compiler::as_or_to(const std::string& n) -> std::size_t {
  if (const auto sep = n.find("_TO_"); sep != std::string::npos) return sep;
  const auto sep = n.find("_AS_");
  if (sep == std::string::npos) return sep;
  const std::string a = n.substr(0, sep), b = n.substr(sep + 4);
  return a == "STRING" || a == "WSTRING" || b == "STRING" || b == "WSTRING" ? sep
                                                                            : std::string::npos;
}

auto Compiler::bcd_call(const Token& name, std::vector<Expr>& args) -> std::optional<Result<Expr>> {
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
    return Result<Expr>(
        typed(std::make_unique<Bcd>(encode ? p.b : p.n, encode, p.width, std::move(*x), name.line),
              name));
  }
  return std::nullopt;
}

auto Compiler::string_argument(Expr e, const std::string& what) -> Result<NodePtr> {
  if (e.lit != Expr::Lit::None || !is_string(e.node->type))
    return error_at(e, what + " is not a STRING or WSTRING");
  return std::move(e.node);
}

auto Compiler::integer_argument(Expr e, const std::string& what) -> Result<NodePtr> {
  if (e.lit == Expr::Lit::None && is_int(e.node->type)) return std::move(e.node);
  if (e.lit == Expr::Lit::AnyInt || e.lit == Expr::Lit::Deferred)
    return coerce(std::move(e), TypeKind::Lint, what);
  return error_at(e, what + " is not an integer");
}

auto Compiler::string_call(const Token& name, std::vector<Expr>& args)
    -> std::optional<Result<Expr>> {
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

auto Compiler::operator_call(const Token& name, std::vector<Expr>& args)
    -> std::optional<Result<Expr>> {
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

}  // namespace jb::st
