// The counters of allocation_counter.hpp: every form of the global operator new replaced, and,
// outside the sanitizer build, malloc and its family and pthread_mutex_lock/trylock, each
// counting, then forwarding to glibc's own. Linked into each no-allocation test program once.
#include "allocation_counter.hpp"

#include <dlfcn.h>
#include <pthread.h>

#include <cerrno>
#include <cstdlib>
#include <new>

namespace jb::test {
std::atomic<long> g_allocations{0};
std::atomic<long> g_locks{0};
}  // namespace jb::test
using jb::test::g_allocations;
using jb::test::g_locks;

#if !defined(__SANITIZE_ADDRESS__)
// glibc's own allocator under its internal names: the replacements below count, then forward.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* aligned_alloc(std::size_t align, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(align, size);
}
int posix_memalign(void** out, std::size_t align, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(align, size);
  return *out ? 0 : ENOMEM;
}
void free(void* p) {
  __libc_free(p);
}
}

// The C library's own pthread_mutex_lock and trylock, found once before main (one thread).
namespace {
using MutexFn = int (*)(pthread_mutex_t*);
MutexFn real_lock = nullptr;
MutexFn real_trylock = nullptr;
[[maybe_unused]] const bool g_found_locks = [] {
  real_lock = reinterpret_cast<MutexFn>(dlsym(RTLD_NEXT, "pthread_mutex_lock"));
  real_trylock = reinterpret_cast<MutexFn>(dlsym(RTLD_NEXT, "pthread_mutex_trylock"));
  return real_lock != nullptr && real_trylock != nullptr;
}();
}  // namespace

extern "C" {
int pthread_mutex_lock(pthread_mutex_t* m) {
  g_locks.fetch_add(1, std::memory_order_relaxed);
  return real_lock(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) {
  g_locks.fetch_add(1, std::memory_order_relaxed);
  return real_trylock(m);
}
}
#endif

// These replace the global allocation functions: malloc and free are their matching pair here,
// which GCC cannot see once it inlines them (-Wmismatched-new-delete under the sanitizer build).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
// The over-aligned forms (blocks are cache-line aligned, so are values of a line or more): the
// library's own versions do not go through operator new(size_t), so they are counted here too.
void* operator new(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (std::max<std::size_t>(size, 1) + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return operator new(size, align);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
#pragma GCC diagnostic pop
