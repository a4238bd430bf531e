#pragma once
/// \file
/// Whether this test program is built with the sanitizers (CMake option GALE_SANITIZE: a Debug
/// build under AddressSanitizer and UBSan; tests/CMakeLists.txt then defines GALE_SANITIZED on
/// every test program), and what a test may do about it. The rule (docs/reliability.md,
/// "Sanitizers"): a test whose assertion holds for any workload (bitwise equality over steps, a
/// bound on every step of a sweep, no allocation per sample) may run a smaller workload there;
/// a statistical test keeps its sample size and tolerance, or is skipped there (GTEST_SKIP) with
/// a reason naming the shorter tests that run the same code.

namespace gale::testing {

#ifdef GALE_SANITIZED
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

/// `full` in a normal build, `sanitized` in a sanitizer build.
template <class T>
constexpr T unlessSanitized(T full, T sanitized) {
  return kSanitized ? sanitized : full;
}

}  // namespace gale::testing
