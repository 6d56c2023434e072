// A management request of IEC 61499-1 (the 4diac IDE's and a FORTE boot file's
// `<Request ID=".." Action="..">...</Request>`) read into a value, and the responses and reasons
// FORTE gives. One grammar for `jb run FILE.fboot` and `jb serve` (docs/ide.md).
//
// The IDE escapes `"`, `'`, `<` and `>` in a WRITE's value but not `&`: a `&` that starts no
// entity is taken as itself, as FORTE takes it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace jb::rt {

enum class MgmAction : std::uint8_t {
  Create,
  Delete,
  Start,
  Stop,
  Kill,
  Reset,
  Read,
  Write,
  Query
};

/// What a request acts on: its child element (None: the destination itself, START/STOP/...).
enum class MgmObject : std::uint8_t {
  None,
  FB,           ///< `<FB Name=".." Type=".."/>`: a resource (at the device) or a block
  Connection,   ///< `<Connection Source=".." Destination=".." [force=".."]/>`
  Watch,        ///< `<Watch Source="FB.PORT" Destination="*"/>`
  Watches,      ///< `<Watches/>`: READ of every watch
  FBType,       ///< `<FBType Name=".."/>`
  AdapterType,  ///< `<AdapterType Name=".."/>`
  DataType,     ///< `<DataType Name=".."/>`
};

/// FORTE's EMGMResponse, as its DEV_MGR spells each in a Reason.
enum class MgmReason : std::uint8_t {
  Ready,  ///< success: a response without Reason
  BadParams,
  LocalTermination,
  SystemTermination,
  NotReady,
  UnsupportedCmd,
  UnsupportedType,
  NoSuchObject,
  InvalidObject,
  InvalidOperation,
  InvalidState,
  Overflow,
  InvalidDst,
};
const char* reason_text(MgmReason reason);

struct MgmRequest {
  std::string id;  ///< as sent (an opaque string: the IDE 3 writes "1,000")
  MgmAction action = MgmAction::Create;
  MgmObject object = MgmObject::None;
  std::string name, type;           ///< FB, FBType, AdapterType, DataType
  std::string source, destination;  ///< Connection, Watch (entities decoded)
  std::optional<bool> force;        ///< WRITE with force="true" / "false"
};

struct ParsedRequest {
  MgmRequest request;
  MgmReason error = MgmReason::Ready;  ///< not Ready: the request is refused with this reason
  std::string message;                 ///< why, for the log
};

/// Reads one request. A text that is no `<Request ID=..>` is UNSUPPORTED_CMD with an empty ID;
/// an unknown Action UNSUPPORTED_CMD; a child element the Action does not take INVALID_OBJECT.
ParsedRequest parse_request(std::string_view xml);

/// `<Response ID="id" />` or `<Response ID="id" Reason="..." />`.
std::string short_response(std::string_view id, MgmReason reason = MgmReason::Ready);
/// A response with a body (FBList, Watches, ...), laid out as FORTE's DEV_MGR lays it out.
std::string long_response(std::string_view id, std::string_view body);

}  // namespace jb::rt
