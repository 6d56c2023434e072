// The options and type library a test of the standard blocks loads with: the runtime core has no
// block type of its own, so each load names the registry (here the standard blocks alone).
#pragma once

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/system.hpp"

namespace jb::test {

inline rt::SystemOptions standard_options() {
  rt::SystemOptions o;
  o.registry = &blocks::standard_registry();
  return o;
}

/// A type library whose C++ types are the standard blocks.
inline rt::TypeLibrary standard_types() {
  rt::TypeLibrary t;
  t.registry = &blocks::standard_registry();
  return t;
}

}  // namespace jb::test
