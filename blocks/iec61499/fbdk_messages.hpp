// A communication block's values as a message of FORTE's IP layer (fbdk_ip.hpp): SD_1..SD_n as
// fbdk ASN.1 data points, one after another (none: ASN.1 NULL), or for raw[] one STRING's bytes.
// Encoding writes into a buffer sized at INIT and allocates nothing.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "fbdk_ip.hpp"
#include "jointblocks/common/result.hpp"
#include "jointblocks/runtime/value.hpp"

namespace jb::rt::fbdk {

/// Empty if ports of these types can travel this way; else why not, naming the port
/// (`prefix` "SD" or "RD"): an untyped port, a type without encoding, raw[] with other than one
/// STRING.
std::string check_ports(std::span<const DataType* const> types, bool raw, const char* prefix);
/// The most bytes a message of these types takes.
std::size_t message_capacity(std::span<const DataType* const> types, bool raw);
/// The values' message at the front of `out`: its length, or 0 if a value does not fit (a string
/// longer than kMaxMessageString).
std::size_t encode_message(std::span<const Value* const> values, bool raw,
                           std::span<std::byte> out);
/// A message into the values (typed: a block's RD ports); the error names the port and what came.
Result<bool> decode_message(std::span<const std::byte> message, std::span<Value* const> out,
                            bool raw);
/// Where one message of these types ends in a TCP stream (its own scratch values).
Framer framer_for(std::vector<const DataType*> types, bool raw);

}  // namespace jb::rt::fbdk
