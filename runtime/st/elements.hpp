// Arrays and structs in Structured Text: a[i], s.x, a[i].x, p.q[j]. A field, or an element at a
// constant index, is a fixed place in the block's storage and compiles to a plain variable; an
// index computed at run time makes an Address, resolved (and its bounds checked) each time the
// element is read or written. Whole arrays and structs are assigned by their type's copy.
#pragma once

#include <string>
#include <vector>

#include "jointblocks/runtime/data_type.hpp"
#include "nodes.hpp"

namespace jb::st {

/// One computed index on the way to an element: ARRAY [lower..lower+length-1] of elements
/// `stride` bytes apart, then `offset_after` bytes more (fields and constant indices after it).
struct IndexStep {
  NodePtr index;
  std::int64_t lower = 0;
  std::int64_t length = 0;
  std::size_t stride = 0;
  std::size_t offset_after = 0;
};

/// Where an element lives: `base` (the variable, and any fixed offset before the first computed
/// index) and the steps. Null, with the fault set, for an index outside its array.
class Address {
 public:
  Address(char* base, std::vector<IndexStep> steps) : base_(base), steps_(std::move(steps)) {}
  char* at(Ctx& c, int line) const {
    char* p = base_;
    for (const IndexStep& s : steps_) {
      const std::int64_t i = s.index->i(c);
      if (c.failed) return nullptr;
      // Unsigned: an index below `lower` wraps past `length` (one comparison for both ends).
      const auto k = static_cast<std::uint64_t>(i) - static_cast<std::uint64_t>(s.lower);
      if (k >= static_cast<std::uint64_t>(s.length)) {
        c.fail("index " + std::to_string(i) + " is outside the array's bounds [" +
                   std::to_string(s.lower) + ".." + std::to_string(s.lower + s.length - 1) + "]",
               line);
        return nullptr;
      }
      p += k * s.stride + s.offset_after;
    }
    return p;
  }

 private:
  char* base_;
  std::vector<IndexStep> steps_;
};

/// An element of an elementary type read through a computed index.
class ElementRead final : public Node {
 public:
  ElementRead(TypeKind t, Address a, int at) : Node(t, at), address_(std::move(a)) {}
  std::int64_t i(Ctx& c) const override {
    const char* p = address_.at(c, line);
    return p ? load_int(type, p) : 0;
  }
  double d(Ctx& c) const override {
    const char* p = address_.at(c, line);
    if (!p) return 0.0;
    return type == TypeKind::Real ? static_cast<double>(*reinterpret_cast<const float*>(p))
                                  : *reinterpret_cast<const double*>(p);
  }
  const std::string& s(Ctx& c) const override {
    static const std::string empty;
    const char* p = address_.at(c, line);
    return p ? *reinterpret_cast<const std::string*>(p) : empty;
  }

 private:
  Address address_;
};

/// An element of an elementary type assigned through a computed index. The value is computed
/// first, then the place (an index out of bounds assigns nothing).
class AssignElement final : public Statement {
 public:
  AssignElement(TypeKind t, Address a, NodePtr value, int at)
      : Statement(at), type_(t), address_(std::move(a)), value_(std::move(value)) {}
  Flow exec(Ctx& c) const override {
    if (is_string(type_)) {
      const std::string& v = value_->s(c);
      if (char* p = address_.at(c, line); p && !c.failed)
        reinterpret_cast<std::string*>(p)->assign(v);
    } else if (is_real(type_)) {
      const double v = value_->d(c);
      char* p = address_.at(c, line);
      if (!p || c.failed) return Flow::Normal;
      if (type_ == TypeKind::Real)
        *reinterpret_cast<float*>(p) = static_cast<float>(v);
      else
        *reinterpret_cast<double*>(p) = v;
    } else {
      const std::int64_t v = value_->i(c);
      if (char* p = address_.at(c, line); p && !c.failed) store_int(type_, p, v);
    }
    return Flow::Normal;
  }

 private:
  TypeKind type_;
  Address address_;
  NodePtr value_;
};

/// `a[i].3 := v` and `a[i].%B1 := v`: a part of a bit string at a computed place (the value
/// first, then the place; an index out of bounds assigns nothing).
class AssignElementPart final : public Statement {
 public:
  AssignElementPart(TypeKind whole, Address a, int shift, std::uint64_t mask, NodePtr value, int at)
      : Statement(at),
        whole_(whole),
        address_(std::move(a)),
        shift_(shift),
        mask_(mask),
        value_(std::move(value)) {}
  Flow exec(Ctx& c) const override {
    const std::int64_t v = value_->i(c);
    if (char* p = address_.at(c, line); p && !c.failed) store_part(whole_, p, shift_, mask_, v);
    return Flow::Normal;
  }

 private:
  TypeKind whole_;
  Address address_;
  int shift_;
  std::uint64_t mask_;
  NodePtr value_;
};

/// A whole array or struct assigned from another of the same type (`a := b;`, `r[i] := p;`).
class CopyValue final : public Statement {
 public:
  CopyValue(const rt::DataType& t, Address target, Address source, int at)
      : Statement(at), type_(t), target_(std::move(target)), source_(std::move(source)) {}
  Flow exec(Ctx& c) const override {
    const char* from = source_.at(c, line);
    char* to = target_.at(c, line);
    if (from && to && from != to) type_.copy(to, from);
    return Flow::Normal;
  }

 private:
  const rt::DataType& type_;
  Address target_;
  Address source_;
};

}  // namespace jb::st
