// The standard blocks (blocks/iec61499, blocks/iec61131; the library jb_standard_blocks): the
// IEC 61499 event blocks and service interfaces, 4diac's event, utils and system-test blocks,
// and the IEC 61131-3 functions and function blocks under both generations of the 4diac
// library's names (docs/compatibility.md). The runtime core knows none of them: a system is
// loaded with a registry, and this is the one a 4diac project needs.
#pragma once

#include "jointblocks/runtime/type_registry.hpp"

namespace jb::blocks {

/// Adds every standard block type to `registry`.
void register_standard_blocks(rt::TypeRegistry& registry);

/// A registry of the standard blocks alone, made once and constant after.
const rt::TypeRegistry& standard_registry();

}  // namespace jb::blocks
