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

  bool empty() const { return head_ == tail_; }
  std::size_t size() const { return tail_ - head_; }
  std::size_t capacity() const { return slots_.size(); }
  /// How often the queue had to grow: a network that floods its resource. It never drops.
  std::size_t growths() const { return growths_; }

  void push(const EventTarget& t) {
    if (tail_ - head_ == capacity_) grow();
    slots_[tail_ & mask_] = t;
    ++tail_;
  }
  bool pop(EventTarget& t) {
    if (head_ == tail_) return false;
    t = slots_[head_ & mask_];
    ++head_;
    return true;
  }
  /// The oldest entry; the queue must not be empty.
  EventTarget pop_front() { return slots_[head_++ & mask_]; }
  void clear() { head_ = tail_ = 0; }

 private:
  static std::size_t round_up(std::size_t n) {
    std::size_t c = 1;
    while (c < n) c <<= 1;
    return c;
  }
  // Out of line and cold: inlined, its registers would cost every emit a longer prologue.
  [[gnu::noinline, gnu::cold]] void grow() {
    // Outside the steady state: a queue that overflows doubles rather than drops (FORTE drops).
    std::vector<EventTarget> bigger(slots_.size() * 2);
    for (std::size_t i = 0; i < size(); ++i) bigger[i] = slots_[(head_ + i) & mask_];
    tail_ = size();
    head_ = 0;
    slots_.swap(bigger);
    mask_ = slots_.size() - 1;
    capacity_ = slots_.size();
    ++growths_;
  }

  std::vector<EventTarget> slots_;
  std::size_t mask_;
  std::size_t capacity_;
  std::size_t head_ = 0;
  std::size_t tail_ = 0;
  std::size_t growths_ = 0;
};

}  // namespace jb::rt
