// Structured Text (IEC 61131-3) as basic and simple function blocks carry it in their .fbt:
// algorithms compiled once, at load time, into a tree of typed operations whose variables are
// resolved to their storage (no name lookup, no allocation and no string work when they run).
//
// What the engine takes (docs/structured-text.md): the elementary types (BOOL, the integers, the
// bit strings, REAL, LREAL, TIME, the dates, STRING, WSTRING); their literals; `:=`,
// IF/ELSIF/ELSE, CASE with lists and ranges, FOR (BY, negative steps), WHILE, REPEAT, EXIT,
// CONTINUE, RETURN; every operator with the standard's precedence; partial access (x.3, x.%X3);
// VAR_TEMP; the conversions, the numeric, selection, shift, string and TIME functions, and the
// operators as functions; comments (* *), /* */ and //. Types are checked as the 4diac IDE does
// (no narrowing without a conversion) and integer arithmetic wraps as the declared type does. A
// fault while running (division by zero, a loop past its budget) stops the code and is returned
// as a value, never thrown.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt {
class Value;
}

namespace jb::st {

using rt::TypeKind;

/// Whether this engine computes with values of `t`.
bool supported(TypeKind t);
/// The kind the engine gives a value of runtime type `t` (a Scope's variables are of it): the
/// runtime's kind, but kinds of the engine's own for the calendar types, which the runtime keeps
/// as ULINT (DATE, TIME_OF_DAY and DATE_AND_TIME compute and check as their own types).
TypeKind engine_kind(const rt::DataType& t);

/// IEC 61131-3's implicit conversions (Ed. 3, table 11), the rule the compiler applies in
/// expressions and assignments: whether a value of `from` goes where a `to` is wanted with no
/// conversion function (INT to DINT, UINT to DINT or REAL, REAL to LREAL, BYTE to WORD), never
/// narrowing and never across kinds (BOOL to INT, STRING to REAL).
bool converts_implicitly(const rt::DataType& from, const rt::DataType& to);
/// The common type of `a` and `b` under that rule (the one the other converts to); null if
/// neither converts to the other.
const rt::DataType* wider_of(const rt::DataType& a, const rt::DataType& b);

/// The variables a piece of code may name (case-insensitively, as IEC identifiers are), each
/// with its storage: the runtime's layout of its type (bool, std::int16_t, float, rt::Word...).
class Scope {
 public:
  struct Variable {
    std::string name;
    TypeKind type;
    void* storage;
    /// Its whole type, for arrays and structs (their elements and fields are named in the code:
    /// a[i], s.x); may be null for an elementary one.
    const rt::DataType* data_type = nullptr;
    /// The code may read it and never write it (an input read in place from its connection):
    /// an assignment to it, or a FOR over it, is an error.
    bool read_only = false;
  };
  void add(std::string name, TypeKind type, void* storage, const rt::DataType* data_type = nullptr,
           bool read_only = false) {
    vars_.push_back({std::move(name), type, storage, data_type, read_only});
  }
  const Variable* find(std::string_view name) const;
  const std::vector<Variable>& variables() const { return vars_; }

 private:
  std::vector<Variable> vars_;
};

/// A run-time fault: what and where (the line inside the algorithm's text).
struct Fault {
  std::string message;
  int line = 0;
};

/// The budget of loop iterations of one run: past it the code stops with a fault.
inline constexpr std::uint64_t kLoopBudget = 1'000'000;

class Node;
class Statement;

/// A compiled algorithm.
class Code {
 public:
  ~Code();
  Code(Code&&) noexcept;
  /// Runs it; false on a fault (then `fault` says what and where; what it assigned before
  /// stays assigned: the caller keeps its outputs unchanged by not publishing them).
  bool run(Fault& fault) const;
  /// Its statements, for a caller that runs them itself, inlined (runtime/st/st_block.cpp).
  const std::vector<std::unique_ptr<Statement>>& statements() const { return body_; }

 private:
  friend class Compiler;
  Code();
  std::vector<std::unique_ptr<Statement>> body_;
  std::vector<std::unique_ptr<std::uint64_t[]>> temps_;     ///< VAR_TEMP storage, 8 bytes each
  std::vector<std::unique_ptr<std::string>> string_temps_;  ///< VAR_TEMP of STRING, WSTRING
  /// VAR_TEMP arrays: their types, and per array its storage and its initial value (copied in
  /// at the start of every run).
  std::vector<std::shared_ptr<const rt::DataType>> array_types_;
  std::vector<std::unique_ptr<rt::Value>> array_temps_;
};

/// A compiled BOOL expression (an ECC transition's guard).
class Condition {
 public:
  ~Condition();
  Condition(Condition&&) noexcept;
  /// Its value; false also on a fault (then `fault` says what).
  bool eval(Fault& fault) const;

 private:
  friend class Compiler;
  Condition();
  std::unique_ptr<Node> node_;
};

/// Compiles an algorithm's text (with or without its `ALGORITHM name ... END_ALGORITHM`
/// frame). An error names the line and column inside `text`: "line 2, column 7: ...".
Result<Code> compile_algorithm(std::string_view text, const Scope& scope);
/// Compiles a BOOL expression.
Result<Condition> compile_condition(std::string_view text, const Scope& scope);

}  // namespace jb::st
