// The IEC 61131-3 functions and standard function blocks as built-in types run by the ST engine
// (blocks/iec61131/function_library.cpp; docs/compatibility.md): F_ADD ... F_REPLACE, every
// conversion, the counters, bistables and edge detectors, under both generations of the 4diac
// library's names.
#pragma once

#include <memory>
#include <string_view>

#include "jointblocks/st/st_block.hpp"

namespace jb::rt {

class TypeRegistry;

/// Registers every one of them.
void register_function_library(TypeRegistry& r);

/// The library's type of this name (AND_5 too): its interface and its ST body, which the loader
/// puts behind the interface of a library file that has none of its own (a 2.x FB_CTU.fbt, whose
/// WITH lists differ from 3.0's); null if the name is none of them.
std::shared_ptr<const st::StType> library_function(std::string_view name);

}  // namespace jb::rt
