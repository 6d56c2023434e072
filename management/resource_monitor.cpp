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

void ResourceMonitor::count_output(rt::Block* b, std::uint32_t event) {
  for (const auto& e : emissions_) {
    if (e->block == b && e->event == event) return;
  }
  emissions_.push_back(std::make_unique<Emissions>(b, event));
  b->attach_emission_sink(static_cast<int>(event), emissions_.back().get());
}

void ResourceMonitor::stop_counting_output(rt::Block* b, std::uint32_t event) {
  std::erase_if(emissions_, [&](const std::unique_ptr<Emissions>& e) {
    if (e->block != b || e->event != event) return false;
    b->detach_emission_sink(static_cast<int>(event), e.get());
    return true;
  });
}

std::uint32_t ResourceMonitor::counted_output(const rt::Block* b, std::uint32_t event) const {
  for (const auto& e : emissions_) {
    if (e->block == b && e->event == event) return e->n;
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

void ResourceMonitor::OutputForce::apply() {
  const rt::DataType& t = block->data_output_type(output);
  void* storage = block->data_output_storage(output);
  t.copy(storage, value.data());
  // What its connections sample, unless that is the storage itself (an output in place).
  if (rt::DataChannel* ch = block->output_channel(output); ch && ch->data() != storage)
    t.copy(ch->data(), value.data());
}

bool ResourceMonitor::force_output(rt::Block* b, int output, rt::Value value) {
  if (const rt::DataChannel* ch = b->output_channel(output); ch && ch->has_mirrors()) return false;
  release_output(b, output);
  auto f = std::make_unique<OutputForce>(b, output, std::move(value));
  // The events that publish it: those WITH it, or every one if none is (Block::finish_wiring).
  const auto& outs = b->interface().event_outputs;
  const bool associated = std::any_of(outs.begin(), outs.end(), [&](const auto& eo) {
    return std::find(eo.with.begin(), eo.with.end(), output) != eo.with.end();
  });
  for (std::size_t e = 0; e < outs.size(); ++e) {
    if (!associated ||
        std::find(outs[e].with.begin(), outs[e].with.end(), output) != outs[e].with.end())
      f->events.push_back(static_cast<int>(e));
  }
  f->apply();
  for (int e : f->events) b->attach_emission_sink(e, f.get());
  output_forces_.push_back(std::move(f));
  return true;
}

void ResourceMonitor::release_output(rt::Block* b, int output) {
  std::erase_if(output_forces_, [&](const std::unique_ptr<OutputForce>& f) {
    if (f->block != b || f->output != output) return false;
    for (int e : f->events) b->detach_emission_sink(e, f.get());
    return true;
  });
}

bool ResourceMonitor::forced_output(const rt::Block* b, int output) const {
  return std::any_of(output_forces_.begin(), output_forces_.end(),
                     [&](const auto& f) { return f->block == b && f->output == output; });
}

}  // namespace jb::management
