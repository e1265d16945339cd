#pragma once
// VKINTERP_TEST_ASAN is defined when the tests are built with AddressSanitizer: GCC's macro,
// clang's feature test.

#if defined(__SANITIZE_ADDRESS__)
#define VKINTERP_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define VKINTERP_TEST_ASAN 1
#endif
#endif

namespace vkinterp::test {
// Under AddressSanitizer (the sanitize preset) the largest conformance sweeps take a rotating part
// of their configurations, each method, space and path still among them: the default preset runs
// every one, and the sanitizers look for memory errors, which the code paths of a configuration
// show whatever its numbers. It keeps the README's test command well within CI's time.
#if defined(VKINTERP_TEST_ASAN)
inline constexpr bool reduced_sweeps = true;
#else
inline constexpr bool reduced_sweeps = false;
#endif
}  // namespace vkinterp::test
