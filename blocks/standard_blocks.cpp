// The standard blocks' registry: each file of blocks/iec61499 and blocks/iec61131 registers its
// own blocks, and this puts them together.
#include "jointblocks/blocks/standard_blocks.hpp"

namespace jb::rt {

// Each defined beside the blocks it registers.
void register_event_routing_blocks(TypeRegistry& r);
void register_event_state_blocks(TypeRegistry& r);
void register_event_timing_blocks(TypeRegistry& r);
void register_console_blocks(TypeRegistry& r);
void register_system_test_blocks(TypeRegistry& r);
void register_conversion_blocks(TypeRegistry& r);
void register_function_library(TypeRegistry& r);
void register_utility_blocks(TypeRegistry& r);
void register_local_publish_subscribe(TypeRegistry& r);
void register_local_comm_blocks(TypeRegistry& r);
void register_csv_writer(TypeRegistry& r);
void register_configured_blocks(TypeRegistry& r);
void register_instance_path_blocks(TypeRegistry& r);

}  // namespace jb::rt

namespace jb::blocks {

void register_standard_blocks(rt::TypeRegistry& r) {
  rt::register_event_routing_blocks(r);
  rt::register_event_state_blocks(r);
  rt::register_event_timing_blocks(r);
  rt::register_console_blocks(r);
  rt::register_system_test_blocks(r);
  rt::register_conversion_blocks(r);
  rt::register_function_library(r);
  rt::register_utility_blocks(r);
  rt::register_local_publish_subscribe(r);
  rt::register_local_comm_blocks(r);
  rt::register_csv_writer(r);
  rt::register_configured_blocks(r);
  rt::register_instance_path_blocks(r);
}

const rt::TypeRegistry& standard_registry() {
  static const rt::TypeRegistry* r = [] {
    auto* reg = new rt::TypeRegistry();
    register_standard_blocks(*reg);
    return reg;
  }();
  return *r;
}

}  // namespace jb::blocks
