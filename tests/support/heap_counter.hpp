#pragma once
/// Counts the program's heap allocations (operator new and Eigen both end in malloc), for tests
/// that the real-time paths allocate nothing. Linking a test that calls heapAllocations() puts
/// counting malloc, calloc and realloc in front of glibc's. Sanitizer builds keep their own
/// allocator: there heapCounting() is false and such tests skip.

namespace hg::test {

/// Allocations so far (any thread).
long heapAllocations();
/// False in sanitizer builds, where the allocator is the sanitizer's and nothing is counted.
bool heapCounting();

}  // namespace hg::test
