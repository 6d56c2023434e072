// Counting watched events and holding forced inputs (resource_monitor.hpp).
#include "jointblocks/management/resource_monitor.hpp"

#include <algorithm>

namespace jb::management {

void ResourceMonitor::dispatched(const rt::Resource&, const rt::EventTarget& t) {
  for (Count& c : counts_) {
    if (c.block == t.block && c.event == t.event) ++c.n;
  }
}

void ResourceMonitor::sampled(const rt::Resource&, const rt::EventTarget& t) {
  // What the event's sampling brought into a forced input is replaced by the forced value.
  for (Force& f : forces_) {
    if (f.block == t.block)
      f.block->data_input_type(f.input).copy(f.block->data_input_storage(f.input), f.value.data());
  }
}

void ResourceMonitor::count(const rt::Block* b, std::uint32_t event) {
  for (const Count& c : counts_) {
    if (c.block == b && c.event == event) return;
  }
  counts_.push_back({b, event, 0});
}

void ResourceMonitor::stop_counting(const rt::Block* b, std::uint32_t event) {
  std::erase_if(counts_, [&](const Count& c) { return c.block == b && c.event == event; });
}

std::uint32_t ResourceMonitor::counted(const rt::Block* b, std::uint32_t event) const {
  for (const Count& c : counts_) {
    if (c.block == b && c.event == event) return c.n;
  }
  return 0;
}

void ResourceMonitor::force(rt::Block* b, int input, rt::Value value) {
  release(b, input);
  b->data_input_type(input).copy(b->data_input_storage(input), value.data());
  forces_.push_back({b, input, std::move(value)});
}

void ResourceMonitor::release(const rt::Block* b, int input) {
  std::erase_if(forces_, [&](const Force& f) { return f.block == b && f.input == input; });
}

bool ResourceMonitor::forced(const rt::Block* b, int input) const {
  return std::any_of(forces_.begin(), forces_.end(),
                     [&](const Force& f) { return f.block == b && f.input == input; });
}

}  // namespace jb::management
