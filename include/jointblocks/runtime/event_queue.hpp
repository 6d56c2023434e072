// A resource's FIFO of pending events: a ring buffer owned by the resource thread.
#pragma once

#include <cstddef>
#include <vector>

#include "jointblocks/runtime/block.hpp"

namespace jb::rt {

class EventQueue {
 public:
  explicit EventQueue(std::size_t capacity = 1 << 16)
      : slots_(round_up(capacity)), mask_(slots_.size() - 1), capacity_(slots_.size()) {}

  bool empty() const { return front_.block == nullptr && head_ == tail_; }
  std::size_t size() const { return (front_.block != nullptr ? 1 : 0) + tail_ - head_; }
  std::size_t capacity() const { return slots_.size(); }
  /// How often the queue had to grow: a network that floods its resource. It never drops.
  std::size_t growths() const { return growths_; }

  // An event pushed into an empty queue waits in `front_`, not in the ring: a chain of events
  // (one emitted per event dispatched, the common case) never touches the ring. `front_` is
  // filled only when everything else is empty, so it is always the oldest entry: FIFO holds.
  [[gnu::always_inline]] void push(const EventTarget& t) {
    if (!push_if_empty(t)) [[unlikely]]
      push_to_ring(t);
  }
  /// push() when the queue is empty (the event goes to the front slot); false, and nothing
  /// pushed, when it is not: for a caller that keeps its other case out of line.
  [[gnu::always_inline]] bool push_if_empty(const EventTarget& t) {
    if (front_.block != nullptr || head_ != tail_) return false;
    front_ = t;
    return true;
  }
  bool pop(EventTarget& t) {
    if (empty()) return false;
    t = pop_front();
    return true;
  }
  /// The oldest entry; the queue must not be empty.
  EventTarget pop_front() {
    if (front_.block != nullptr) {
      const EventTarget t = front_;
      front_.block = nullptr;
      return t;
    }
    return slots_[head_++ & mask_];
  }
  void clear() {
    front_.block = nullptr;
    head_ = tail_ = 0;
  }

 private:
  static std::size_t round_up(std::size_t n) {
    std::size_t c = 1;
    while (c < n) c <<= 1;
    return c;
  }
  // Out of line: the ring (an event emitted while others wait) is the less common case, and
  // inlined, its registers would cost every emit a longer prologue.
  [[gnu::noinline]] void push_to_ring(EventTarget t) {  // by value: in two registers
    if (tail_ - head_ == capacity_) grow();
    slots_[tail_ & mask_] = t;
    ++tail_;
  }
  // Out of line and cold: inlined, its registers would cost every emit a longer prologue.
  [[gnu::noinline, gnu::cold]] void grow() {
    // Outside the steady state: a queue that overflows doubles rather than drops (FORTE drops).
    std::vector<EventTarget> bigger(slots_.size() * 2);
    const std::size_t in_ring = tail_ - head_;  // front_ stays where it is
    for (std::size_t i = 0; i < in_ring; ++i) bigger[i] = slots_[(head_ + i) & mask_];
    tail_ = in_ring;
    head_ = 0;
    slots_.swap(bigger);
    mask_ = slots_.size() - 1;
    capacity_ = slots_.size();
    ++growths_;
  }

  EventTarget front_;
  std::vector<EventTarget> slots_;
  std::size_t mask_;
  std::size_t capacity_;
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
  std::size_t growths_ = 0;
};

}  // namespace jb::rt
