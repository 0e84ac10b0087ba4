#pragma once
/// Whether this test binary runs under a sanitizer (the asan, tsan and fuzz presets), and how much
/// slower its code runs there: bounds on the CPU time of work (cancel latency) scale by it, the
/// rest of each test stays as it is.

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HG_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define HG_SANITIZED 1
#endif
#endif

namespace hg::test {

#ifdef HG_SANITIZED
inline constexpr bool kSanitized = true;
/// ASan + UBSan at -O1 runs the registration 3–5× slower than the Release build.
inline constexpr double kSanitizerSlowdown = 5.0;
#else
inline constexpr bool kSanitized = false;
inline constexpr double kSanitizerSlowdown = 1.0;
#endif

}  // namespace hg::test
