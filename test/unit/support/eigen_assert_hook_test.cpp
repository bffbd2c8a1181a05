// The eigen_assert hook turns Eigen's own checks into test failures (host-debug, host-asan, host-nomalloc).
#include "eigen_assert_hook.hpp"

#include "CppUTest/TestHarness.h"

TEST_GROUP(EigenAssertHook){};

TEST(EigenAssertHook, ResizePastTheFixedCapacityIsCaught) {
  if (!irbnav::test::eigenAssertHookActive()) {
    // Release and cross presets compile Eigen's asserts out (NDEBUG): nothing to catch there.
    return;
  }
  // A bounded dynamic vector (capacity 4, never on the heap) resized to 5: Eigen asserts its size check
  // before touching memory (its size check), so the capture can count it safely.
  irbnav::test::EigenAssertCapture capture;
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> m;
  m.resize(3);
  CHECK_EQUAL(0, capture.failures());
  volatile Eigen::Index too_big = 5;
  m.resize(too_big);
  CHECK(capture.failures() >= 1);
  STRCMP_CONTAINS("MaxSizeAtCompileTime", capture.lastExpression());
}
