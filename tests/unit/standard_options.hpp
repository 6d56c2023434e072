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

/// One resource of a device on a manual clock, every block placed on it: where a test builds a
/// network of standard blocks and dispatches it by hand.
struct ManualResource {
  rt::Device device{"dev", true};
  rt::Resource& res = device.add_resource("RES");
  rt::TypeLibrary types = standard_types();
  Result<rt::BuiltNetwork> build(const rt::NetworkSpec& spec) {
    rt::Placement placement;
    placement.default_resource = &res;
    return rt::build_network(spec, types, placement);
  }
};

/// A ring of 100 standard blocks with data, for dispatch that runs on and on: E_CTU counting
/// itself (PV 3), E_SWITCH sampling its Q, both of its outputs into the next counter.
inline rt::NetworkSpec counting_ring() {
  using rt::ConnectionKind;
  rt::NetworkSpec s;
  for (int i = 0; i < 100; ++i) {
    s.blocks.push_back({"C" + std::to_string(i), "E_CTU", {{"PV", "3", {}}}, {}, {}});
    s.blocks.push_back({"S" + std::to_string(i), "E_SWITCH", {}, {}, {}});
  }
  for (int i = 0; i < 100; ++i) {
    const std::string c = "C" + std::to_string(i), sw = "S" + std::to_string(i);
    const std::string next = "C" + std::to_string((i + 1) % 100);
    s.connections.push_back({ConnectionKind::Event, c + ".CUO", sw + ".EI", {}});
    s.connections.push_back({ConnectionKind::Data, c + ".Q", sw + ".G", {}});
    s.connections.push_back({ConnectionKind::Event, sw + ".EO0", next + ".CU", {}});
    s.connections.push_back({ConnectionKind::Event, sw + ".EO1", next + ".CU", {}});
  }
  return s;
}

}  // namespace jb::test
