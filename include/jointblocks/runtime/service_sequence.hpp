// A block type's service sequences (IEC 61499-1, the `<Service>` of an .fbt): each a list of
// transactions, one input primitive (an input event, with input values `PV:=5;`) and the
// output primitives it must cause (output events in order, with output values `CV:=1;`). Run
// on a fresh instance through the harness, they are the block's own unit tests (`jb test`,
// docs/testing.md).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/harness.hpp"
#include "jointblocks/runtime/network.hpp"

namespace jb::rt {

struct ServicePrimitive {
  std::string interface;  ///< the side it happens on: the block's, an adapter's, the resource's
  std::string event;
  std::string parameters;  ///< as written: "PV:=5;" (or a bare description, "DT")
  SourceLocation where;
};

struct ServiceTransaction {
  ServicePrimitive input;  ///< its event empty: none (the block acts by itself, after time)
  std::vector<ServicePrimitive> outputs;
  SourceLocation where;
};

struct ServiceSequence {
  std::string name;
  std::vector<ServiceTransaction> transactions;
  SourceLocation where;
};

struct TypeService {
  std::string type;         ///< the FBType's name
  std::string left, right;  ///< the Service's interfaces (one is the block's)
  std::vector<ServiceSequence> sequences;
};

/// The service sequences of an .fbt file (none: an empty list); an error names the file and line.
Result<TypeService> load_service(const std::filesystem::path& file);
Result<TypeService> parse_service(std::string_view xml, const std::string& name);

/// `PV:=5; Q:=TRUE;` as (port, literal) pairs; text with no `:=` ("DT") gives an error, for the
/// caller to skip the sequence as a description rather than a test.
Result<std::vector<std::pair<std::string, std::string>>> parse_assignments(std::string_view text);

struct SequenceOutcome {
  enum class Kind : std::uint8_t { Passed, Failed, Skipped };
  Kind kind = Kind::Passed;
  std::string message;  ///< Failed: "transaction 3: expected CUO with CV:=4, got CUO with CV:=5"
};

/// Runs one sequence on `block` (fresh: its inputs and internals at their initial values).
/// A sequence whose input comes from the resource's side, or whose values are descriptions
/// rather than values, is skipped with the reason; a port or event the block does not have, or
/// a value that does not parse as its port's type, fails the case naming the file and line.
SequenceOutcome run_sequence(const TypeService& service, const ServiceSequence& sequence,
                             BlockHarness& block);

/// One row of a recording: an input event and the input values to set before it.
struct RecordedInput {
  std::string event;
  std::vector<std::pair<std::string, std::string>> values;  ///< (port, IEC literal)
  int line = 0;                                             ///< in the table, for messages
};

/// A table of inputs (CSV: a header `event,PORT,PORT...`, then a row per event; an empty cell
/// sets nothing; a cell may be quoted "..." to hold a comma) as RecordedInputs; an error names
/// the file and line.
Result<std::vector<RecordedInput>> parse_input_table(std::string_view csv, const std::string& name);

/// Fires `inputs` through `block` and writes what it did as a sequence named `name`: per row a
/// transaction of the input event with its values, and the events the block emitted, in
/// order, with the values they carried. A port or event the block does not have, or a value
/// that does not parse, is an error naming the table's line.
Result<ServiceSequence> record_sequence(const std::string& name, const std::string& interface,
                                        const std::vector<RecordedInput>& inputs,
                                        BlockHarness& block);

/// The text of an .fbt with `sequence` added to its <Service> (one is made where there is
/// none, or only an empty one): what `jb test --record` writes.
Result<std::string> with_sequence(std::string_view fbt, const ServiceSequence& sequence,
                                  const std::string& interface);

}  // namespace jb::rt
