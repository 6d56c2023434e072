// Reading a running resource's block data from a test's thread: the data belong to the thread
// that runs the resource's blocks, so the read is posted there and its result handed back
// (a plain read from the test's thread would race the blocks' writes).
#pragma once

#include <chrono>
#include <future>
#include <stdexcept>

#include "jointblocks/runtime/resource.hpp"

namespace jb::rt {

/// Runs `read` on `r`'s thread (after what it has queued) and returns its result; throws if the
/// resource does not run it within 5 s (a stopped or stuck resource).
template <class Read>
auto read_on(Resource& r, Read read) {
  auto done = std::make_shared<std::promise<decltype(read())>>();
  auto result = done->get_future();
  r.post([done, read] { done->set_value(read()); });
  if (result.wait_for(std::chrono::seconds(5)) != std::future_status::ready)
    throw std::runtime_error("read_on: resource " + r.name() + " did not run the read");
  return result.get();
}

}  // namespace jb::rt
