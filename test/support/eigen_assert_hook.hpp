#pragma once
/// @file
/// The test side of the core's eigen_assert hook (core/eigen_config.hpp): a failed eigen_assert fails the
/// running test, with Eigen's expression, file and line. EigenAssertCapture counts failures instead, for
/// the tests that prove the hook (and the heap guard) can fire.

namespace irbnav::test {

class EigenAssertCapture {
 public:
  EigenAssertCapture();
  ~EigenAssertCapture();
  EigenAssertCapture(const EigenAssertCapture&) = delete;
  EigenAssertCapture& operator=(const EigenAssertCapture&) = delete;
  int failures() const;
  const char* lastExpression() const;
};

/// True when the build routes eigen_assert to the hook (host-debug, host-asan, host-nomalloc).
bool eigenAssertHookActive();

}  // namespace irbnav::test
