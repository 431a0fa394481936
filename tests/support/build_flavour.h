// Which tree a test binary was built in, for the statistical tests that run
// many seeds (docs/testing.md "Sanitizers").
//
// The sanitized tree (scripts/test-sanitized.sh) is there to find memory
// errors and undefined behaviour. Every seed of a statistical test runs the
// same code, so there a few seeds check what the sanitizers check, and the
// assertions over the whole seed set (RMS error / RMS sigma near 1, a mean
// reduction over seeds) are left to the normal tree, which runs every seed.
// Assertions that hold seed by seed (sigma0 near the injected noise in each
// seed) stay on in both trees.
#pragma once

namespace robocal::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitizedBuild = true;  // GCC's macro for -fsanitize=address
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitizedBuild = true;  // clang's
#else
inline constexpr bool kSanitizedBuild = false;
#endif
#else
inline constexpr bool kSanitizedBuild = false;
#endif

// `full` seeds in the normal tree, `sanitized` in the sanitized one.
constexpr int SeedsForThisBuild(int full, int sanitized) { return kSanitizedBuild ? sanitized : full; }

// Whether assertions over the whole seed set are checked in this tree.
constexpr bool ChecksStatisticsOverSeeds() { return !kSanitizedBuild; }

}  // namespace robocal::testing
