#include "tests/support/heap_counter.hpp"

#include <atomic>
#include <cstddef>

#include "tests/support/sanitizer.hpp"

namespace {
std::atomic<long> g_heap_allocations{0};
}

#ifndef HG_SANITIZED
extern "C" void* __libc_malloc(std::size_t size);
extern "C" void* __libc_calloc(std::size_t count, std::size_t size);
extern "C" void* __libc_realloc(void* pointer, std::size_t size);
extern "C" void* malloc(std::size_t size) {
  g_heap_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t count, std::size_t size) {
  g_heap_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(count, size);
}
extern "C" void* realloc(void* pointer, std::size_t size) {
  g_heap_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(pointer, size);
}
#endif

namespace hg::test {

long heapAllocations() { return g_heap_allocations.load(std::memory_order_relaxed); }

bool heapCounting() { return !kSanitized; }

}  // namespace hg::test
