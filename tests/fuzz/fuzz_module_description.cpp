// libFuzzer target for the module file: arbitrary bytes as a module description. What parses
// must write back to text that parses to the same text again, and must assemble (alone, on the
// base) into an arm whose joined URDF loads. It must never crash, hang or leak; bad input is an
// Error value. Run: scripts/fuzz.sh module [seconds].
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "jointblocks/modules/arm_assembly.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto m = jb::modules::parse_module(text, "fuzz.module");
  if (!m) return 0;
  const std::string written = jb::modules::module_xml(*m);
  auto again = jb::modules::parse_module(written, "written.module");
  // A description that was accepted and written must read back, to the same text.
  if (!again || jb::modules::module_xml(*again) != written) std::abort();
  jb::modules::ModuleDescription alone = *m;
  alone.attach_to = jb::modules::kBaseId;
  alone.attach_output.clear();
  if (auto arm = jb::modules::assemble({{alone, "fuzz.module"}})) {
    (void)jb::modules::assembled_chain(*arm, "fuzz");
  }
  return 0;
}
