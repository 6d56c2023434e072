// Type files written for the 4diac IDE (`jb types --export`): a .fbt of a block type's interface,
// a .dtp of an array type. The reader is xml_loader.hpp; the two meet in the IDE's formats.
#pragma once

#include <string>

#include "jointblocks/runtime/block.hpp"
#include "jointblocks/runtime/data_type.hpp"

namespace jb::rt {

/// An FBType of `name`: its interface (adapter ports as Plugs and Sockets, not flattened), then
/// `service` (a <Service> element, as text, or empty).
std::string fbt_text(const std::string& name, const std::string& comment,
                     const BlockInterface& iface, const std::string& service);

/// A DataType of the array type `t` (its element and bounds).
std::string array_dtp_text(const DataType& t, const std::string& comment);

}  // namespace jb::rt
