// A basic or simple function block run from its .fbt, with no C++ of its own: its ports as the
// interface declares them, its internal variables, its algorithms compiled by the ST engine for
// this instance, and (basic FBs) its ECC. Semantics (docs/structured-text.md):
//  - simple FB: an input event runs the algorithm of the same name, then emits the output event
//    at the same position of the interface (REQ -> CNF);
//  - basic FB: on an input event the transitions of the active state are tried in file order
//    ("EI", "EI[guard]", a guard alone, "1"); the first that holds is taken and the new state's
//    actions run in order (algorithm, then output event); then again from there, without the
//    event (it is consumed by the first transition), until none holds. A cycle of transitions
//    that are always true is refused at load time; past kMaxTransitions in one event the block
//    faults.
// A fault (a division by zero, a loop past its budget, too many transitions) stops the block for
// good: it is reported once, with the block, algorithm and line, and emits nothing more; the
// rest of the resource goes on.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/block.hpp"
#include "jointblocks/st/fb_body.hpp"

namespace jb::rt {
struct AdapterType;
}

namespace jb::st {

/// What a loaded basic or simple FB type is: enough to make instances.
struct StType {
  std::string name;
  std::string file;
  rt::BlockInterface interface;
  std::shared_ptr<const FbBody> body;
  /// The array types its ports and variables use (ArraySize): the blocks made keep them.
  std::vector<std::shared_ptr<const rt::DataType>> arrays;
  /// The adapter types of its plugs, then of its sockets, in the interface's order (the
  /// TypeLoader finds them; see TypeLoader::st_type).
  std::vector<std::shared_ptr<const rt::AdapterType>> adapters = {};
  /// The algorithms name their ports' types, filled in once wiring has typed them: `${T:IN1}`
  /// is IN1's type (INT), `${STRING:IN1}` IN1 made a STRING (IN1 itself, WSTRING_TO_STRING(IN1),
  /// INT_TO_STRING(IN1)). Only the built-in function library's types are written so.
  bool typed_template = false;
  /// Generic inputs of one class take one common type, as IEC 61131-3's functions have them
  /// (F_EQ's IN1 and IN2, F_SEL's IN0 and IN1): a BOOL with an INT is an error naming both.
  bool one_type_per_class = false;
  /// The type a generic input takes when nothing types it, instead of its class's default
  /// (APPEND_STRING's: STRING, so that an open input appends '', not a 0).
  const rt::DataType* open_inputs = nullptr;
};

inline constexpr int kMaxTransitions = 1000;  ///< per input event

/// Checks the type once (states, transitions, actions, a loop of always-true transitions):
/// an error names the file and line.
Result<bool> check_type(const StType& type);

/// A new instance, its algorithms compiled against its own variables: an error names the file,
/// the algorithm and the line and column inside it.
Result<std::unique_ptr<rt::Block>> make_block(const StType& type);

/// The type a generic port of class `cls` (ANY_NUM, ANY_BIT...) takes when nothing types it:
/// LINT for the classes of numbers, LREAL for ANY_REAL, LWORD for ANY_BIT, STRING for
/// ANY_STRING, TIME for ANY_DURATION, DATE_AND_TIME for ANY_DATE (docs/runtime.md).
const rt::DataType& generic_default(const rt::DataType& cls);
/// The type an untyped literal on a generic port of class `cls` has by its form: TRUE a BOOL,
/// 2.5 an LREAL, 'a' a STRING, "a" a WSTRING, T#1s a TIME, 7 the class's default; null if the
/// class takes no such value, or (`integers` false) if it is an integer, whose type its siblings
/// may give.
const rt::DataType* literal_type(const std::string& literal, const rt::DataType& cls,
                                 bool integers = true);

/// Whether `block` is one of these, and if it has faulted, why (empty: running).
const std::string* st_fault(const rt::Block& block);

}  // namespace jb::st
