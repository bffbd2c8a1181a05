// Zero heap use inside the strapdown's step and the self-check, float and double.
// Meaningful in host-nomalloc only, where the heap guard counts (test/support/heap_guard.hpp); ignored
// elsewhere, and shown as such in the summary.
#include "irbnav/core/strapdown.hpp"

#include "irbnav/core/strapdown_check.hpp"
#include "irbnav/core/synthetic_motion.hpp"

#include "heap_guard.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::Strapdown;
using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;
using irbnav::test::HeapGuard;

namespace {

template <typename S>
std::size_t heapUseOfSteps(irbnav::hal::ImuKind kind) {
  const SyntheticImu imu(SyntheticMotion::handheldWalk(), 10'000, kind, 9.80665);
  std::vector<irbnav::hal::ImuSample> samples;  // made before the guard: the test's own heap use
  for (std::int64_t k = 1; k <= 500; ++k) samples.push_back(imu.sample(k));
  Strapdown<S> sd;
  HeapGuard guard;
  for (const auto& s : samples) sd.step(s);
  sd.stepTo(samples.back(), samples.back().t_meas_us);
  guard.disarm();
  return guard.allocations() + guard.releases();
}

}  // namespace

TEST_GROUP(StrapdownHeap){};

IRBNAV_HEAP_TEST(StrapdownHeap, StepNeverAllocatesDouble) {
  CHECK_EQUAL(0u, heapUseOfSteps<double>(irbnav::hal::ImuKind::kRate));
  CHECK_EQUAL(0u, heapUseOfSteps<double>(irbnav::hal::ImuKind::kIncrement));
}

IRBNAV_HEAP_TEST(StrapdownHeap, StepNeverAllocatesFloat) {
  CHECK_EQUAL(0u, heapUseOfSteps<float>(irbnav::hal::ImuKind::kRate));
  CHECK_EQUAL(0u, heapUseOfSteps<float>(irbnav::hal::ImuKind::kIncrement));
}

IRBNAV_HEAP_TEST(StrapdownHeap, SelfCheckNeverAllocates) {
  const SyntheticImu imu(SyntheticMotion::coning(0.1, 6.0), 10'000, irbnav::hal::ImuKind::kRate, 9.80665);
  HeapGuard guard;
  const auto e = irbnav::core::runStrapdownCheck<float>(imu, 2.0, irbnav::core::StrapdownConfig{});
  guard.disarm();
  CHECK_EQUAL(0u, guard.allocations());
  CHECK_EQUAL(200, e.steps);
}
