// The operations of compiled Structured Text: constants, conversions, operators, standard
// functions and statements (nodes.hpp has the base classes). One class per kind of operation,
// typed at compile time: the run-time work is the arithmetic itself.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "nodes.hpp"

namespace jb::st {

class IntConst final : public Node {
 public:
  IntConst(TypeKind t, std::int64_t v, int at) : Node(t, at), v_(wrap(t, v)) {}
  std::int64_t i(Ctx&) const override { return v_; }
  double d(Ctx&) const override { return static_cast<double>(v_); }
  bool constant() const override { return true; }
  std::int64_t value() const { return v_; }

 private:
  std::int64_t v_;
};

class RealConst final : public Node {
 public:
  RealConst(TypeKind t, double v, int at)
      : Node(t, at), v_(t == TypeKind::Real ? static_cast<float>(v) : v) {}
  double d(Ctx&) const override { return v_; }
  bool constant() const override { return true; }
  double value() const { return v_; }

 private:
  double v_;
};

class StrConst final : public Node {
 public:
  StrConst(TypeKind t, std::string v, int at) : Node(t, at), v_(std::move(v)) {}
  const std::string& s(Ctx&) const override { return v_; }
  bool constant() const override { return true; }

 private:
  std::string v_;
};

/// An integral real made a value of integer type `t`: NaN is 0, out of the 64-bit range the
/// nearest end (then wrapped): never undefined behaviour.
inline std::int64_t real_to_int(TypeKind t, double integral) {
  if (!std::isfinite(integral)) return 0;
  if (integral >= 9.2233720368547758e18) return wrap(t, std::numeric_limits<std::int64_t>::max());
  if (integral <= -9.2233720368547758e18) return wrap(t, std::numeric_limits<std::int64_t>::min());
  return wrap(t, static_cast<std::int64_t>(integral));
}

/// A value of one type made a value of another (implicitly where the standard allows, or by
/// X_TO_Y): integers wrap, reals round to the nearest integer (half away from zero) and then
/// wrap, BOOL is 0 or 1, REAL rounds LREAL to float.
class Convert final : public Node {
 public:
  Convert(TypeKind to, NodePtr from, int at) : Node(to, at), from_(std::move(from)) {}
  std::int64_t i(Ctx& c) const override {
    if (is_real(from_->type)) {
      const double v = from_->d(c);
      if (type == TypeKind::Bool) return std::isfinite(v) && v != 0.0;
      return real_to_int(type, std::round(v));
    }
    return wrap(type, from_->i(c));
  }
  double d(Ctx& c) const override {
    double v = 0.0;
    if (is_real(from_->type))
      v = from_->d(c);
    else if (from_->type == TypeKind::Ulint || from_->type == TypeKind::Lword)
      v = static_cast<double>(static_cast<std::uint64_t>(from_->i(c)));
    else
      v = static_cast<double>(from_->i(c));
    return type == TypeKind::Real ? static_cast<double>(static_cast<float>(v)) : v;
  }

 private:
  NodePtr from_;
};

/// 4diac's TIME_IN_MS_TO_LINT and its kind: a duration counted in a unit (1 for ns, 1000 for
/// us, ...), towards zero, as an integer of the result's type (wrapping as it does) or an LREAL.
class TimeIn final : public Node {
 public:
  TimeIn(TypeKind to, std::int64_t unit, NodePtr from, int at)
      : Node(to, at), unit_(unit), from_(std::move(from)) {}
  std::int64_t i(Ctx& c) const override { return wrap(type, from_->i(c) / unit_); }
  double d(Ctx& c) const override {
    return static_cast<double>(from_->i(c)) / static_cast<double>(unit_);
  }

 private:
  std::int64_t unit_;
  NodePtr from_;
};

/// DT_TO_DATE (the midnight that starts its day) and DT_TO_TOD (the time since then), of a
/// DATE_AND_TIME counted in ns since 1970-01-01 (unsigned, as the runtime holds it).
class DateTimePart final : public Node {
 public:
  static constexpr std::uint64_t kNsPerDay = 86'400'000'000'000ULL;
  DateTimePart(TypeKind to, bool date, NodePtr from, int at)
      : Node(to, at), date_(date), from_(std::move(from)) {}
  std::int64_t i(Ctx& c) const override {
    const auto v = static_cast<std::uint64_t>(from_->i(c));
    return static_cast<std::int64_t>(date_ ? v - v % kNsPerDay : v % kNsPerDay);
  }

 private:
  bool date_;
  NodePtr from_;
};

/// CONCAT_DATE_TOD: a DATE and a TIME_OF_DAY as one DATE_AND_TIME.
class ConcatDateTod final : public Node {
 public:
  ConcatDateTod(TypeKind to, NodePtr date, NodePtr tod, int at)
      : Node(to, at), date_(std::move(date)), tod_(std::move(tod)) {}
  std::int64_t i(Ctx& c) const override {
    const auto d = static_cast<std::uint64_t>(date_->i(c));
    return static_cast<std::int64_t>(d + static_cast<std::uint64_t>(tod_->i(c)));
  }

 private:
  NodePtr date_, tod_;
};

/// TRUNC: a real to an integer type, towards zero.
class Truncate final : public Node {
 public:
  Truncate(TypeKind to, NodePtr from, int at) : Node(to, at), from_(std::move(from)) {}
  std::int64_t i(Ctx& c) const override { return real_to_int(type, std::trunc(from_->d(c))); }

 private:
  NodePtr from_;
};

enum class Op : std::uint8_t {
  Add,
  Sub,
  Mul,
  Div,
  Mod,
  Pow,
  And,
  Or,
  Xor,
  Eq,
  Ne,
  Lt,
  Le,
  Gt,
  Ge,
};

/// + - * / MOD on integers of one type: two's complement, wrapped to the type; a division or
/// MOD by zero is a fault (the result 0).
class IntArith final : public Node {
 public:
  IntArith(Op op, NodePtr a, NodePtr b, int at)
      : Node(a->type, at), op_(op), a_(std::move(a)), b_(std::move(b)) {}
  std::int64_t i(Ctx& c) const override {
    const std::int64_t x = a_->i(c), y = b_->i(c);
    const auto ux = static_cast<std::uint64_t>(x), uy = static_cast<std::uint64_t>(y);
    switch (op_) {
      case Op::Add:
        return wrap(type, static_cast<std::int64_t>(ux + uy));
      case Op::Sub:
        return wrap(type, static_cast<std::int64_t>(ux - uy));
      case Op::Mul:
        return wrap(type, static_cast<std::int64_t>(ux * uy));
      case Op::Div:
      case Op::Mod: {
        if (y == 0) {
          c.fail(op_ == Op::Div ? "division by zero" : "MOD by zero", line);
          return 0;
        }
        if (is_signed_int(type)) {
          if (x == std::numeric_limits<std::int64_t>::min() && y == -1)
            return op_ == Op::Div ? x : 0;  // LINT's one overflow: wraps
          return wrap(type, op_ == Op::Div ? x / y : x % y);
        }
        return wrap(type, static_cast<std::int64_t>(op_ == Op::Div ? ux / uy : ux % uy));
      }
      default:
        return 0;
    }
  }

 private:
  Op op_;
  NodePtr a_, b_;
};

/// + - * / ** on reals (REAL rounds each result to float). Division by zero gives IEEE's
/// infinity or NaN, as FORTE's does; a NaN cannot reach a drive (SET_TORQUE holds on one).
class RealArith final : public Node {
 public:
  RealArith(Op op, TypeKind t, NodePtr a, NodePtr b, int at)
      : Node(t, at), op_(op), a_(std::move(a)), b_(std::move(b)) {}
  double d(Ctx& c) const override {
    const double x = a_->d(c), y = b_->d(c);
    double r = 0.0;
    switch (op_) {
      case Op::Add:
        r = x + y;
        break;
      case Op::Sub:
        r = x - y;
        break;
      case Op::Mul:
        r = x * y;
        break;
      case Op::Div:
        r = x / y;
        break;
      case Op::Pow:
        r = std::pow(x, y);
        break;
      default:
        break;
    }
    return type == TypeKind::Real ? static_cast<double>(static_cast<float>(r)) : r;
  }

 private:
  Op op_;
  NodePtr a_, b_;
};

/// AND OR XOR on BOOL (logical) or bit strings (bitwise); both sides are evaluated.
class Logic final : public Node {
 public:
  Logic(Op op, NodePtr a, NodePtr b, int at)
      : Node(a->type, at), op_(op), a_(std::move(a)), b_(std::move(b)) {}
  std::int64_t i(Ctx& c) const override {
    const std::int64_t x = a_->i(c), y = b_->i(c);
    switch (op_) {
      case Op::And:
        return x & y;
      case Op::Or:
        return x | y;
      default:
        return x ^ y;
    }
  }

 private:
  Op op_;
  NodePtr a_, b_;
};

/// = <> < <= > >= of two values of one type: BOOL.
class Compare final : public Node {
 public:
  Compare(Op op, NodePtr a, NodePtr b, int at)
      : Node(TypeKind::Bool, at), op_(op), a_(std::move(a)), b_(std::move(b)) {}
  std::int64_t i(Ctx& c) const override { return compare(op_, *a_, *b_, c); }

  /// `a op b` for two nodes of one type (strings byte by byte, as FORTE compares them).
  static std::int64_t compare(Op op, const Node& a, const Node& b, Ctx& c) {
    const TypeKind t = a.type;
    if (is_real(t)) return cmp(op, a.d(c), b.d(c));
    if (is_unsigned64(t))
      return cmp(op, static_cast<std::uint64_t>(a.i(c)), static_cast<std::uint64_t>(b.i(c)));
    if (is_string(t)) return cmp(op, a.s(c).compare(b.s(c)), 0);
    return cmp(op, a.i(c), b.i(c));
  }

 private:
  template <class T>
  static std::int64_t cmp(Op op, T x, T y) {
    switch (op) {
      case Op::Eq:
        return x == y;
      case Op::Ne:
        return x != y;
      case Op::Lt:
        return x < y;
      case Op::Le:
        return x <= y;
      case Op::Gt:
        return x > y;
      default:
        return x >= y;
    }
  }
  Op op_;
  NodePtr a_, b_;
};

/// The standard's arithmetic of durations and dates, in nanoseconds (two's complement, as the
/// 64-bit values wrap): TIME + TIME, TIME - TIME, TOD/DT + TIME, TOD/DT - TIME, DATE/TOD/DT
/// minus one of its own type (a TIME), TIME * or / a number (a real factor rounds to the
/// nearest nanosecond; a division by zero is a fault).
class TimeArith final : public Node {
 public:
  TimeArith(Op op, TypeKind result, NodePtr a, NodePtr b, int at)
      : Node(result, at), op_(op), a_(std::move(a)), b_(std::move(b)) {}
  std::int64_t i(Ctx& c) const override {
    const std::int64_t x = a_->i(c);
    if (op_ == Op::Add || op_ == Op::Sub) {
      const auto ux = static_cast<std::uint64_t>(x), uy = static_cast<std::uint64_t>(b_->i(c));
      if (type != kTimeOfDay) return static_cast<std::int64_t>(op_ == Op::Add ? ux + uy : ux - uy);
      // A time of day stays within its day: TOD#23:00:00 + T#2h is TOD#01:00:00, and
      // TOD#00:30:00 - T#1h is TOD#23:30:00 (reduced modulo 24 h, into [0, 24 h)). Each term is
      // reduced first, so nothing overflows.
      constexpr std::int64_t kDay = 86'400'000'000'000;
      const std::int64_t d = static_cast<std::int64_t>(uy) % kDay;
      const std::int64_t m = (x % kDay + (op_ == Op::Add ? d : -d)) % kDay;
      return m < 0 ? m + kDay : m;
    }
    if (is_real(b_->type)) {
      const double y = b_->d(c);
      const double r = op_ == Op::Mul ? static_cast<double>(x) * y : static_cast<double>(x) / y;
      if (op_ == Op::Div && y == 0.0) {
        c.fail("division by zero", line);
        return 0;
      }
      return real_to_int(TypeKind::Lint, std::round(r));
    }
    const std::int64_t y = b_->i(c);
    const bool u = is_unsigned64(b_->type);
    if (op_ == Op::Mul)
      return static_cast<std::int64_t>(static_cast<std::uint64_t>(x) *
                                       static_cast<std::uint64_t>(y));
    if (y == 0) {
      c.fail("division by zero", line);
      return 0;
    }
    // A ULINT divisor past LINT's range is larger than any duration: the quotient is 0.
    if (u && y < 0) return 0;
    if (x == std::numeric_limits<std::int64_t>::min() && y == -1) return x;
    return x / y;
  }

 private:
  Op op_;
  NodePtr a_, b_;
};

/// Partial access to a bit string: `x.3` or `x.%X3` (a BOOL), `x.%B1`, `x.%W0`, `x.%D1` (a BYTE,
/// WORD or DWORD of it), the place counted from the least significant end.
class PartRead final : public Node {
 public:
  PartRead(TypeKind part, NodePtr whole, int index, int at)
      : Node(part, at),
        whole_(std::move(whole)),
        shift_(index * width(part)),
        mask_(width(part) == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << width(part)) - 1) {}
  std::int64_t i(Ctx& c) const override {
    return static_cast<std::int64_t>((static_cast<std::uint64_t>(whole_->i(c)) >> shift_) & mask_);
  }

 private:
  NodePtr whole_;
  int shift_;
  std::uint64_t mask_;
};

/// GT(a, b, c, ...) and the like: each neighbouring pair compared, left to right, to the first
/// that is not in order (expressions have no side effects: a middle argument is evaluated for
/// both of its pairs).
class CompareChain final : public Node {
 public:
  CompareChain(Op op, std::vector<NodePtr> args, int at)
      : Node(TypeKind::Bool, at), op_(op), args_(std::move(args)) {}
  std::int64_t i(Ctx& c) const override {
    for (std::size_t k = 0; k + 1 < args_.size(); ++k)
      if (!Compare::compare(op_, *args_[k], *args_[k + 1], c)) return 0;
    return 1;
  }

 private:
  Op op_;
  std::vector<NodePtr> args_;
};

class Negate final : public Node {
 public:
  Negate(NodePtr a, int at) : Node(a->type, at), a_(std::move(a)) {}
  std::int64_t i(Ctx& c) const override {
    return wrap(type, static_cast<std::int64_t>(0u - static_cast<std::uint64_t>(a_->i(c))));
  }
  double d(Ctx& c) const override { return -a_->d(c); }

 private:
  NodePtr a_;
};

/// NOT: logical on BOOL, bitwise on bit strings.
class Complement final : public Node {
 public:
  Complement(NodePtr a, int at) : Node(a->type, at), a_(std::move(a)) {}
  std::int64_t i(Ctx& c) const override {
    return type == TypeKind::Bool ? !a_->i(c) : wrap(type, ~a_->i(c));
  }

 private:
  NodePtr a_;
};

enum class Fn : std::uint8_t {
  Abs,
  Sqrt,
  Ln,
  Log,
  Exp,
  Sin,
  Cos,
  Tan,
  Asin,
  Acos,
  Atan,
  Expt,
  Min,
  Max,
  Limit,
  Sel,
  Mux,
  Shl,
  Shr,
  Rol,
  Ror,
};

/// A standard function of the arguments, all converted to the call's type first (SEL's and
/// MUX's selector and the shifts' count excepted).
class Call final : public Node {
 public:
  Call(Fn fn, TypeKind t, std::vector<NodePtr> args, int at)
      : Node(t, at), fn_(fn), args_(std::move(args)) {}
  std::int64_t i(Ctx& c) const override {
    switch (fn_) {
      case Fn::Abs: {
        const std::int64_t v = args_[0]->i(c);
        return is_signed_int(type) || type == TypeKind::Time
                   ? wrap(type,
                          v < 0 ? static_cast<std::int64_t>(0u - static_cast<std::uint64_t>(v)) : v)
                   : v;
      }
      case Fn::Min:
      case Fn::Max: {
        std::int64_t best = args_[0]->i(c);
        for (std::size_t k = 1; k < args_.size(); ++k) {
          const std::int64_t v = args_[k]->i(c);
          if (fn_ == Fn::Min ? less(v, best) : less(best, v)) best = v;
        }
        return best;
      }
      case Fn::Limit: {
        const std::int64_t lo = args_[0]->i(c), v = args_[1]->i(c), hi = args_[2]->i(c);
        return less(v, lo) ? lo : less(hi, v) ? hi : v;
      }
      case Fn::Sel:
        return args_[0]->i(c) ? args_[2]->i(c) : args_[1]->i(c);
      case Fn::Mux: {
        const std::int64_t k = args_[0]->i(c);
        if (k < 0 || k >= static_cast<std::int64_t>(args_.size()) - 1) {
          c.fail("MUX: the selector is out of range", line);
          return 0;
        }
        return args_[static_cast<std::size_t>(k) + 1]->i(c);
      }
      case Fn::Shl:
      case Fn::Shr:
      case Fn::Rol:
      case Fn::Ror: {
        const int w = width(type);
        const auto mask = w == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << w) - 1;
        const auto v = static_cast<std::uint64_t>(args_[0]->i(c)) & mask;
        const std::int64_t n = args_[1]->i(c);
        if (n < 0) return wrap(type, static_cast<std::int64_t>(v));
        const auto s = static_cast<unsigned>(n);
        std::uint64_t r = 0;
        if (fn_ == Fn::Shl) r = s >= static_cast<unsigned>(w) ? 0 : v << s;
        if (fn_ == Fn::Shr) r = s >= static_cast<unsigned>(w) ? 0 : v >> s;
        if (fn_ == Fn::Rol || fn_ == Fn::Ror) {
          const unsigned k = s % static_cast<unsigned>(w);
          const unsigned l = fn_ == Fn::Rol ? k : (static_cast<unsigned>(w) - k) % w;
          r = l == 0 ? v : ((v << l) | (v >> (static_cast<unsigned>(w) - l)));
        }
        return wrap(type, static_cast<std::int64_t>(r & mask));
      }
      default:
        return 0;
    }
  }
  double d(Ctx& c) const override {
    double r = 0.0;
    switch (fn_) {
      case Fn::Abs:
        r = std::fabs(args_[0]->d(c));
        break;
      case Fn::Sqrt:
        r = std::sqrt(args_[0]->d(c));
        break;
      case Fn::Ln:
        r = std::log(args_[0]->d(c));
        break;
      case Fn::Log:
        r = std::log10(args_[0]->d(c));
        break;
      case Fn::Exp:
        r = std::exp(args_[0]->d(c));
        break;
      case Fn::Sin:
        r = std::sin(args_[0]->d(c));
        break;
      case Fn::Cos:
        r = std::cos(args_[0]->d(c));
        break;
      case Fn::Tan:
        r = std::tan(args_[0]->d(c));
        break;
      case Fn::Asin:
        r = std::asin(args_[0]->d(c));
        break;
      case Fn::Acos:
        r = std::acos(args_[0]->d(c));
        break;
      case Fn::Atan:
        r = std::atan(args_[0]->d(c));
        break;
      case Fn::Expt:
        r = std::pow(args_[0]->d(c), args_[1]->d(c));
        break;
      case Fn::Min:
      case Fn::Max: {
        r = args_[0]->d(c);
        for (std::size_t k = 1; k < args_.size(); ++k) {
          const double v = args_[k]->d(c);
          r = fn_ == Fn::Min ? std::min(r, v) : std::max(r, v);
        }
        break;
      }
      case Fn::Limit:
        r = std::clamp(args_[1]->d(c), args_[0]->d(c), args_[2]->d(c));
        break;
      case Fn::Sel:
        r = args_[0]->i(c) ? args_[2]->d(c) : args_[1]->d(c);
        break;
      case Fn::Mux: {
        const std::int64_t k = args_[0]->i(c);
        if (k < 0 || k >= static_cast<std::int64_t>(args_.size()) - 1) {
          c.fail("MUX: the selector is out of range", line);
          return 0.0;
        }
        r = args_[static_cast<std::size_t>(k) + 1]->d(c);
        break;
      }
      default:
        break;
    }
    return type == TypeKind::Real ? static_cast<double>(static_cast<float>(r)) : r;
  }
  const std::string& s(Ctx& c) const override {
    if (fn_ == Fn::Sel) return args_[0]->i(c) ? args_[2]->s(c) : args_[1]->s(c);
    if (fn_ == Fn::Mux) {
      const std::int64_t k = args_[0]->i(c);
      if (k >= 0 && k < static_cast<std::int64_t>(args_.size()) - 1)
        return args_[static_cast<std::size_t>(k) + 1]->s(c);
      c.fail("MUX: the selector is out of range", line);
    }
    return Node::s(c);
  }

 private:
  bool less(std::int64_t a, std::int64_t b) const {
    if (is_unsigned64(type)) return static_cast<std::uint64_t>(a) < static_cast<std::uint64_t>(b);
    return a < b;
  }
  Fn fn_;
  std::vector<NodePtr> args_;
};

// ---- statements -----------------------------------------------------------------------------

class Assign final : public Statement {
 public:
  Assign(TypeKind t, void* target, NodePtr value, int at)
      : Statement(at), type_(t), target_(target), value_(std::move(value)) {}
  Flow exec(Ctx& c) const override {
    if (type_ == TypeKind::Real) {
      *static_cast<float*>(target_) = static_cast<float>(value_->d(c));
    } else if (type_ == TypeKind::Lreal) {
      *static_cast<double*>(target_) = value_->d(c);
    } else {
      store_int(type_, target_, value_->i(c));
    }
    return Flow::Normal;
  }

 private:
  TypeKind type_;
  void* target_;
  NodePtr value_;
};

/// A string assigned: the variable's own buffer keeps its capacity (it allocates only to grow).
class AssignString final : public Statement {
 public:
  AssignString(void* target, NodePtr value, int at)
      : Statement(at), target_(static_cast<std::string*>(target)), value_(std::move(value)) {}
  Flow exec(Ctx& c) const override {
    const std::string& v = value_->s(c);
    if (&v != target_) target_->assign(v);
    return Flow::Normal;
  }

 private:
  std::string* target_;
  NodePtr value_;
};

/// `x.3 := b` and the like: the part of the variable replaced, the rest kept.
class PartAssign final : public Statement {
 public:
  PartAssign(TypeKind whole, void* target, TypeKind part, int index, NodePtr value, int at)
      : Statement(at),
        whole_(whole),
        target_(target),
        shift_(index * width(part)),
        mask_(width(part) == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << width(part)) - 1),
        value_(std::move(value)) {}
  Flow exec(Ctx& c) const override {
    store_part(whole_, target_, shift_, mask_, value_->i(c));
    return Flow::Normal;
  }

 private:
  TypeKind whole_;
  void* target_;
  int shift_;
  std::uint64_t mask_;
  NodePtr value_;
};

class If final : public Statement {
 public:
  explicit If(int at) : Statement(at) {}
  std::vector<std::pair<NodePtr, Statements>> branches;
  Statements otherwise;
  Flow exec(Ctx& c) const override {
    for (const auto& [cond, body] : branches) {
      const bool take = cond->i(c) != 0;
      if (c.failed) return Flow::Return;
      if (take) return run_block(body, c);
    }
    return run_block(otherwise, c);
  }
};

class Case final : public Statement {
 public:
  explicit Case(int at) : Statement(at) {}
  struct Branch {
    std::vector<std::pair<std::int64_t, std::int64_t>> ranges;  ///< inclusive; a value: [v, v]
    Statements body;
  };
  NodePtr selector;
  bool is_unsigned = false;
  std::vector<Branch> branches;
  Statements otherwise;
  Flow exec(Ctx& c) const override {
    const std::int64_t v = selector->i(c);
    if (c.failed) return Flow::Return;
    for (const auto& b : branches) {
      for (const auto& [lo, hi] : b.ranges) {
        const bool in = is_unsigned
                            ? (static_cast<std::uint64_t>(v) >= static_cast<std::uint64_t>(lo) &&
                               static_cast<std::uint64_t>(v) <= static_cast<std::uint64_t>(hi))
                            : (v >= lo && v <= hi);
        if (in) return run_block(b.body, c);
      }
    }
    return run_block(otherwise, c);
  }
};

/// The loops count their iterations against the run's budget: an endless one is a fault.
inline bool spend(Ctx& c, int line) {
  if (c.loops == 0) {
    c.fail("a loop ran past its budget of iterations (it does not end?)", line);
    return false;
  }
  --c.loops;
  return true;
}

/// FOR v := a TO b BY s: the bounds and the step are evaluated once; the loop runs while v has
/// not passed b in the step's direction (a step of 0 is a fault), with no overflow of v.
class For final : public Statement {
 public:
  explicit For(int at) : Statement(at) {}
  TypeKind type = TypeKind::Int;
  void* var = nullptr;
  NodePtr from, to, by;
  Statements body;
  Flow exec(Ctx& c) const override {
    const std::int64_t a = from->i(c), b = to->i(c), s = by ? by->i(c) : 1;
    if (c.failed) return Flow::Return;
    if (s == 0) {
      c.fail("FOR with a step of 0", line);
      return Flow::Return;
    }
    const bool u = is_unsigned_int(type) || is_bits(type);
    auto passed = [&](std::int64_t v) {
      if (u)
        return s > 0 ? static_cast<std::uint64_t>(v) > static_cast<std::uint64_t>(b)
                     : static_cast<std::uint64_t>(v) < static_cast<std::uint64_t>(b);
      return s > 0 ? v > b : v < b;
    };
    std::int64_t v = a;
    store_int(type, var, v);
    while (!passed(v)) {
      if (!spend(c, line)) return Flow::Return;
      const Flow f = run_block(body, c);
      if (c.failed || f == Flow::Return) return Flow::Return;
      if (f == Flow::Exit) break;
      // The next value, from what the body left in v; it must not wrap past the end.
      const std::int64_t now = load_int(type, var);
      const std::int64_t next =
          wrap(type, static_cast<std::int64_t>(static_cast<std::uint64_t>(now) +
                                               static_cast<std::uint64_t>(s)));
      const bool wrapped =
          u ? (s > 0 ? static_cast<std::uint64_t>(next) < static_cast<std::uint64_t>(now)
                     : static_cast<std::uint64_t>(next) > static_cast<std::uint64_t>(now))
            : (s > 0 ? next < now : next > now);
      if (wrapped) break;
      v = next;
      store_int(type, var, v);
    }
    return Flow::Normal;
  }
};

class While final : public Statement {
 public:
  explicit While(int at) : Statement(at) {}
  NodePtr cond;
  Statements body;
  Flow exec(Ctx& c) const override {
    for (;;) {
      const bool go = cond->i(c) != 0;
      if (c.failed) return Flow::Return;
      if (!go) break;
      if (!spend(c, line)) return Flow::Return;
      const Flow f = run_block(body, c);
      if (c.failed || f == Flow::Return) return Flow::Return;
      if (f == Flow::Exit) break;
    }
    return Flow::Normal;
  }
};

class Repeat final : public Statement {
 public:
  explicit Repeat(int at) : Statement(at) {}
  NodePtr until;
  Statements body;
  Flow exec(Ctx& c) const override {
    for (;;) {
      if (!spend(c, line)) return Flow::Return;
      const Flow f = run_block(body, c);
      if (c.failed || f == Flow::Return) return Flow::Return;
      if (f == Flow::Exit) break;
      const bool done = until->i(c) != 0;
      if (c.failed) return Flow::Return;
      if (done) break;
    }
    return Flow::Normal;
  }
};

class Jump final : public Statement {
 public:
  Jump(Flow f, int at) : Statement(at), flow_(f) {}
  Flow exec(Ctx&) const override { return flow_; }

 private:
  Flow flow_;
};

}  // namespace jb::st
