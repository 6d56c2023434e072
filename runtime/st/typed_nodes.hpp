// The common shapes of Structured Text compiled to nodes specialised at compile time by type
// and operator: a variable of a plain integer, BOOL or LREAL type read as its own C++ type, `+`
// `-` `*` on one integer type, `v op k` with v a variable and k a constant, comparisons of a
// variable with a constant, and assignments of such types. Each saves the type switches and
// operator switch of the general nodes (operations.hpp), and the fused ones a virtual call
// per operand. The general nodes stay for everything else; the results are the same, wrapped
// to the type as the general nodes wrap them (test_structured_text's wrap-around of every
// type, and the FORTE blocks run against our C++ ones in test_st_blocks, now go through these).
#pragma once

#include <cstdint>
#include <type_traits>

#include "operations.hpp"

namespace jb::st {

/// The C++ type an integer, bit-string or BOOL value of kind `t` is stored as (the runtime's
/// layout), for the kinds specialised here; `f` is called with a value of it, `fallback` if
/// there is none.
template <class F, class G>
auto with_storage_type(TypeKind t, F&& f, G&& fallback) {
  switch (t) {
    case TypeKind::Bool:
      return f(bool{});
    case TypeKind::Sint:
      return f(std::int8_t{});
    case TypeKind::Int:
      return f(std::int16_t{});
    case TypeKind::Dint:
      return f(std::int32_t{});
    case TypeKind::Lint:
      return f(std::int64_t{});
    case TypeKind::Usint:
    case TypeKind::Byte:
      return f(std::uint8_t{});
    case TypeKind::Uint:
    case TypeKind::Word:
      return f(std::uint16_t{});
    case TypeKind::Udint:
    case TypeKind::Dword:
      return f(std::uint32_t{});
    default:
      return fallback();
  }
}

/// `x op y` for + - * in 64 bits, made a value of T (two's complement: unsigned arithmetic, no
/// undefined overflow).
template <Op kOp, class T>
std::int64_t int_op(std::int64_t x, std::int64_t y) {
  const auto ux = static_cast<std::uint64_t>(x), uy = static_cast<std::uint64_t>(y);
  std::uint64_t r = 0;
  if constexpr (kOp == Op::Add) r = ux + uy;
  if constexpr (kOp == Op::Sub) r = ux - uy;
  if constexpr (kOp == Op::Mul) r = ux * uy;
  if constexpr (std::is_same_v<T, std::int64_t>) return static_cast<std::int64_t>(r);
  return static_cast<std::int64_t>(static_cast<T>(r));
}

template <class T>
class TypedVar final : public Node {
 public:
  TypedVar(TypeKind t, void* p, int at) : Node(t, at), p_(static_cast<const T*>(p)) {}
  std::int64_t i(Ctx&) const override { return static_cast<std::int64_t>(*p_); }
  double d(Ctx&) const override { return static_cast<double>(*p_); }
  const T* place() const { return p_; }

 private:
  const T* p_;
};

class LrealVar final : public Node {
 public:
  LrealVar(void* p, int at) : Node(TypeKind::Lreal, at), p_(static_cast<const double*>(p)) {}
  double d(Ctx&) const override { return *p_; }

 private:
  const double* p_;
};

template <Op kOp, class T>
class TypedIntOp final : public Node {
 public:
  TypedIntOp(TypeKind t, NodePtr a, NodePtr b, int at)
      : Node(t, at), a_(std::move(a)), b_(std::move(b)) {}
  std::int64_t i(Ctx& c) const override {
    const std::int64_t x = a_->i(c);
    return int_op<kOp, T>(x, b_->i(c));
  }

 private:
  NodePtr a_, b_;
};

/// `v op k`, v a variable of T, k a constant (`CV := CV + 1`).
template <Op kOp, class T>
class VarOpConst final : public Node {
 public:
  VarOpConst(TypeKind t, const T* v, std::int64_t k, int at) : Node(t, at), v_(v), k_(k) {}
  std::int64_t i(Ctx&) const override { return int_op<kOp, T>(static_cast<std::int64_t>(*v_), k_); }
  const T* variable() const { return v_; }
  std::int64_t operand() const { return k_; }

 private:
  const T* v_;
  std::int64_t k_;
};

/// `v op w`, both variables of T (`c := a + b`).
template <Op kOp, class T>
class VarOpVar final : public Node {
 public:
  VarOpVar(TypeKind t, const T* v, const T* w, int at) : Node(t, at), v_(v), w_(w) {}
  std::int64_t i(Ctx&) const override {
    return int_op<kOp, T>(static_cast<std::int64_t>(*v_), static_cast<std::int64_t>(*w_));
  }
  const T* first() const { return v_; }
  const T* second() const { return w_; }

 private:
  const T* v_;
  const T* w_;
};

template <Op kOp>
class LrealOp final : public Node {
 public:
  LrealOp(NodePtr a, NodePtr b, int at)
      : Node(TypeKind::Lreal, at), a_(std::move(a)), b_(std::move(b)) {}
  double d(Ctx& c) const override {
    const double x = a_->d(c);
    const double y = b_->d(c);
    if constexpr (kOp == Op::Add) return x + y;
    if constexpr (kOp == Op::Sub) return x - y;
    if constexpr (kOp == Op::Mul) return x * y;
    return x / y;  // IEEE: infinity or NaN for a zero divisor, as the general node
  }

 private:
  NodePtr a_, b_;
};

/// `v op k` compared, v a variable of T (`IF a > 1000 THEN`).
template <Op kOp, class T>
class VarCmpConst final : public Node {
 public:
  VarCmpConst(const T* v, std::int64_t k, int at) : Node(TypeKind::Bool, at), v_(v), k_(k) {}
  std::int64_t i(Ctx&) const override {
    const auto x = static_cast<std::int64_t>(*v_);
    if constexpr (kOp == Op::Eq) return x == k_;
    if constexpr (kOp == Op::Ne) return x != k_;
    if constexpr (kOp == Op::Lt) return x < k_;
    if constexpr (kOp == Op::Le) return x <= k_;
    if constexpr (kOp == Op::Gt) return x > k_;
    return x >= k_;
  }

 private:
  const T* v_;
  std::int64_t k_;
};

template <class T>
class TypedAssign final : public Statement {
 public:
  TypedAssign(void* target, NodePtr value, int at)
      : Statement(at), target_(static_cast<T*>(target)), value_(std::move(value)) {}
  Flow exec(Ctx& c) const override {
    *target_ = static_cast<T>(value_->i(c));
    return Flow::Normal;
  }

 private:
  T* target_;
  NodePtr value_;
};

/// `t := v op k` and `t := v op w` in one statement, all of T (`CV := CV + 1`, `c := a + b`): the
/// statement does the operation itself, one virtual call fewer.
template <Op kOp, class T>
class AssignVarOpConst final : public Statement {
 public:
  AssignVarOpConst(void* target, const T* v, std::int64_t k, int at)
      : Statement(at), target_(static_cast<T*>(target)), v_(v), k_(k) {}
  static void assign(T* t, T v, std::int64_t k) {
    *t = static_cast<T>(int_op<kOp, T>(static_cast<std::int64_t>(v), k));
  }
  static void run(const Kernel& k) {
    assign(static_cast<T*>(k.target), *static_cast<const T*>(k.a), k.k);
  }
  Flow exec(Ctx&) const override {
    assign(target_, *v_, k_);
    return Flow::Normal;
  }
  bool infallible() const override { return true; }
  bool kernel(Kernel& k) const override {
    k.run = &run;
    k.target = target_;
    k.a = v_;
    k.k = k_;
    return true;
  }

 private:
  T* target_;
  const T* v_;
  std::int64_t k_;
};

template <Op kOp, class T>
class AssignVarOpVar final : public Statement {
 public:
  AssignVarOpVar(void* target, const T* v, const T* w, int at)
      : Statement(at), target_(static_cast<T*>(target)), v_(v), w_(w) {}
  static void assign(T* t, T v, T w) {
    *t = static_cast<T>(int_op<kOp, T>(static_cast<std::int64_t>(v), static_cast<std::int64_t>(w)));
  }
  static void run(const Kernel& k) {
    assign(static_cast<T*>(k.target), *static_cast<const T*>(k.a), *static_cast<const T*>(k.b));
  }
  Flow exec(Ctx&) const override {
    assign(target_, *v_, *w_);
    return Flow::Normal;
  }
  bool infallible() const override { return true; }
  bool kernel(Kernel& k) const override {
    k.run = &run;
    k.target = target_;
    k.a = v_;
    k.b = w_;
    return true;
  }

 private:
  T* target_;
  const T* v_;
  const T* w_;
};

class LrealAssign final : public Statement {
 public:
  LrealAssign(void* target, NodePtr value, int at)
      : Statement(at), target_(static_cast<double*>(target)), value_(std::move(value)) {}
  Flow exec(Ctx& c) const override {
    *target_ = value_->d(c);
    return Flow::Normal;
  }

 private:
  double* target_;
  NodePtr value_;
};

// ---- what the compiler calls ---------------------------------------------------------------

inline NodePtr make_variable(TypeKind t, void* p, int line) {
  if (t == TypeKind::Lreal) return std::make_unique<LrealVar>(p, line);
  return with_storage_type(
      t, [&](auto v) -> NodePtr { return std::make_unique<TypedVar<decltype(v)>>(t, p, line); },
      [&]() -> NodePtr { return std::make_unique<VarNode>(t, p, line); });
}

/// `t := v op k` or `t := v op w` fused into one statement where `value` is such a node of T.
template <Op kOp, class T>
Statement* make_fused_assignment_as(void* p, const Node& value, int line) {
  if (const auto* n = dynamic_cast<const VarOpConst<kOp, T>*>(&value))
    return new AssignVarOpConst<kOp, T>(p, n->variable(), n->operand(), line);
  if (const auto* n = dynamic_cast<const VarOpVar<kOp, T>*>(&value))
    return new AssignVarOpVar<kOp, T>(p, n->first(), n->second(), line);
  return nullptr;
}

inline Statement* make_assignment(TypeKind t, void* p, NodePtr& value, int line) {
  if (t == TypeKind::Lreal) return new LrealAssign(p, std::move(value), line);
  return with_storage_type(
      t,
      [&](auto v) -> Statement* {
        using T = decltype(v);
        if constexpr (!std::is_same_v<T, bool>) {
          // Only where the value is of the target's own type (the node wraps as it does).
          if (value->type == t) {
            if (auto* s = make_fused_assignment_as<Op::Add, T>(p, *value, line)) return s;
            if (auto* s = make_fused_assignment_as<Op::Sub, T>(p, *value, line)) return s;
            if (auto* s = make_fused_assignment_as<Op::Mul, T>(p, *value, line)) return s;
          }
        }
        return new TypedAssign<T>(p, std::move(value), line);
      },
      [&]() -> Statement* { return new Assign(t, p, std::move(value), line); });
}

/// The variable a node reads, if it is one of T's.
template <class T>
const T* variable_of(const Node& n) {
  const auto* v = dynamic_cast<const TypedVar<T>*>(&n);
  return v ? v->place() : nullptr;
}

inline const IntConst* constant_of(const Node& n) {
  return dynamic_cast<const IntConst*>(&n);
}

template <Op kOp>
NodePtr make_int_op_as(TypeKind t, NodePtr& a, NodePtr& b, int line) {
  return with_storage_type(
      t,
      [&](auto v) -> NodePtr {
        using T = decltype(v);
        if constexpr (std::is_same_v<T, bool>) {
          return nullptr;  // no arithmetic on BOOL
        } else {
          if (const T* x = variable_of<T>(*a)) {
            if (const IntConst* k = constant_of(*b))
              return std::make_unique<VarOpConst<kOp, T>>(t, x, k->value(), line);
            if (const T* y = variable_of<T>(*b))
              return std::make_unique<VarOpVar<kOp, T>>(t, x, y, line);
          }
          return std::make_unique<TypedIntOp<kOp, T>>(t, std::move(a), std::move(b), line);
        }
      },
      []() -> NodePtr { return nullptr; });
}

/// + - * of one integer type, specialised; null where the general node is needed.
inline NodePtr make_int_op(Op op, TypeKind t, NodePtr& a, NodePtr& b, int line) {
  switch (op) {
    case Op::Add:
      return make_int_op_as<Op::Add>(t, a, b, line);
    case Op::Sub:
      return make_int_op_as<Op::Sub>(t, a, b, line);
    case Op::Mul:
      return make_int_op_as<Op::Mul>(t, a, b, line);
    default:
      return nullptr;
  }
}

/// + - * / of LREAL, specialised; null for any other.
inline NodePtr make_lreal_op(Op op, TypeKind t, NodePtr& a, NodePtr& b, int line) {
  if (t != TypeKind::Lreal) return nullptr;
  switch (op) {
    case Op::Add:
      return std::make_unique<LrealOp<Op::Add>>(std::move(a), std::move(b), line);
    case Op::Sub:
      return std::make_unique<LrealOp<Op::Sub>>(std::move(a), std::move(b), line);
    case Op::Mul:
      return std::make_unique<LrealOp<Op::Mul>>(std::move(a), std::move(b), line);
    case Op::Div:
      return std::make_unique<LrealOp<Op::Div>>(std::move(a), std::move(b), line);
    default:
      return nullptr;
  }
}

template <Op kOp>
NodePtr make_compare_as(const Node& a, const Node& b, int line) {
  return with_storage_type(
      a.type,
      [&](auto v) -> NodePtr {
        using T = decltype(v);
        const T* x = variable_of<T>(a);
        const IntConst* k = constant_of(b);
        if (!x || !k) return nullptr;
        return std::make_unique<VarCmpConst<kOp, T>>(x, k->value(), line);
      },
      []() -> NodePtr { return nullptr; });
}

/// `v op k` of an integer variable and constant (signed 64-bit order: every type specialised
/// here fits), specialised; null for any other comparison.
inline NodePtr make_compare(Op op, const Node& a, const Node& b, int line) {
  switch (op) {
    case Op::Eq:
      return make_compare_as<Op::Eq>(a, b, line);
    case Op::Ne:
      return make_compare_as<Op::Ne>(a, b, line);
    case Op::Lt:
      return make_compare_as<Op::Lt>(a, b, line);
    case Op::Le:
      return make_compare_as<Op::Le>(a, b, line);
    case Op::Gt:
      return make_compare_as<Op::Gt>(a, b, line);
    case Op::Ge:
      return make_compare_as<Op::Ge>(a, b, line);
    default:
      return nullptr;
  }
}

}  // namespace jb::st
