// Counting allocations and locks around a piece of code (the no-allocation tests): every form of
// the global operator new, always; malloc and its family (Bullet's, Eigen's, the C library's)
// and pthread_mutex_lock/trylock (std::mutex, the logger's sinks) outside the sanitizer build,
// where AddressSanitizer owns malloc. allocation_counter.cpp holds the replacements.
#pragma once

#include <atomic>

namespace jb::test {

extern std::atomic<long> g_allocations;
extern std::atomic<long> g_locks;

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kCountsMalloc = false;
#else
inline constexpr bool kCountsMalloc = true;
#endif

class AllocationCounter {
 public:
  AllocationCounter() : start_(g_allocations.load()), locks_(g_locks.load()) {}
  long count() const { return g_allocations.load() - start_; }
  long locks() const { return g_locks.load() - locks_; }

 private:
  long start_;
  long locks_;
};

}  // namespace jb::test
