// The heap guard is a test double: these tests prove it sees every kind of heap use it claims to, so that
// a zero from it means something (host-nomalloc; ignored in the other presets).
#include "heap_guard.hpp"

#include "eigen_assert_hook.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::test::HeapGuard;

TEST_GROUP(HeapGuard){};

IRBNAV_HEAP_TEST(HeapGuard, IsAvailableInThisPreset) { CHECK(HeapGuard::available()); }

IRBNAV_HEAP_TEST(HeapGuard, CountsMallocAndFree) {
  HeapGuard g;
  void* volatile p = std::malloc(16);
  std::free(p);
  g.disarm();
  CHECK(g.allocations() >= 1u);
  CHECK(g.releases() >= 1u);
}

IRBNAV_HEAP_TEST(HeapGuard, CountsOperatorNew) {
  HeapGuard g;
  int* p = new int(7);
  delete p;
  g.disarm();
  CHECK(g.allocations() >= 1u);
}

IRBNAV_HEAP_TEST(HeapGuard, CountsStandardContainers) {
  HeapGuard g;
  std::vector<double> v(100, 1.0);
  g.disarm();
  CHECK(g.allocations() >= 1u);
  CHECK_EQUAL(100u, v.size());
}

IRBNAV_HEAP_TEST(HeapGuard, EigenDynamicMatrixTripsEigensSwitch) {
  // With EIGEN_RUNTIME_NO_MALLOC, Eigen asserts before allocating; the capture counts it instead of
  // failing this test, and the allocation itself is still counted by the interposer.
  irbnav::test::EigenAssertCapture capture;
  HeapGuard g;
  Eigen::MatrixXd m(8, 8);
  g.disarm();
  m.setZero();
  CHECK(capture.failures() >= 1);
  CHECK(g.allocations() >= 1u);
}

IRBNAV_HEAP_TEST(HeapGuard, CountsNothingWhenDisarmed) {
  HeapGuard g;
  g.disarm();
  std::vector<int> v(10);
  CHECK_EQUAL(0u, g.allocations());
  CHECK_EQUAL(10u, v.size());
}

IRBNAV_HEAP_TEST(HeapGuard, FixedSizeEigenDoesNotAllocate) {
  HeapGuard g;
  Eigen::Matrix<double, 15, 15> p = Eigen::Matrix<double, 15, 15>::Identity();
  p = p * p.transpose();
  g.disarm();
  CHECK_EQUAL(0u, g.allocations());
  DOUBLES_EQUAL(15.0, p.trace(), 0.0);
}
