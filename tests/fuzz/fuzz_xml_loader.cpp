// libFuzzer target for the XML loader: arbitrary bytes as a system file (parsed, turned into a
// network and built into a resource with a virtual clock) and as a type file. It must never
// crash, hang or leak; bad input is an Error value. Run: scripts/fuzz.sh [seconds].
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "jointblocks/blocks/standard_blocks.hpp"
#include "jointblocks/runtime/network.hpp"
#include "jointblocks/runtime/xml_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace jb::rt;
  const std::string_view xml(reinterpret_cast<const char*>(data), size);
  TypeLibrary types;
  types.registry = &jb::blocks::standard_registry();
  (void)parse_type_file(xml, "fuzz.fbt", types);
  auto sys = parse_system(xml, "fuzz.sys", types);
  if (!sys) return 0;
  for (auto& [name, sub] : sys->subapps) types.composites[name] = sub;
  auto net = system_network(*sys, "", "");
  if (!net) return 0;
  Device device("fuzz", /*manual_clock=*/true);
  Placement placement;
  for (const auto& d : sys->devices) {
    for (const auto& r : d.resources) {
      const std::string key = d.name + "." + r.name;
      if (!placement.resources.count(key)) placement.resources[key] = &device.add_resource(key);
    }
  }
  auto built = build_network(*net, types, placement);
  if (built) {
    for (const auto& r : device.resources()) {
      r->start_manual();
      r->run_until_idle(10000);  // bounded: a network may loop forever
    }
  }
  return 0;
}
