#pragma once
/// @file
/// Eigen configuration of the core. Every core header includes Eigen only through irbnav/core/types.hpp,
/// which includes this first.
///
/// With IRBNAV_EIGEN_ASSERT_HOOK (test presets), a failed eigen_assert calls eigenAssertFailed(), defined
/// by whoever links the core (the test support turns it into a test failure). Without it Eigen's own
/// assert is used, which NDEBUG removes (release and firmware builds).

#if defined(IRBNAV_EIGEN_ASSERT_HOOK)
#if defined(EIGEN_CORE_H)
#error "Eigen was included before irbnav/core/eigen_config.hpp: include irbnav/core/types.hpp first"
#endif
namespace irbnav::core {
/// Called on a failed eigen_assert in hook builds. Defined outside the core (tests).
void eigenAssertFailed(const char* expression, const char* file, int line);
}  // namespace irbnav::core
#define eigen_assert(x)                                                     \
  do {                                                                      \
    if (!static_cast<bool>(x)) {                                            \
      ::irbnav::core::eigenAssertFailed(#x, __FILE__, __LINE__);            \
    }                                                                       \
  } while (false)
#endif
