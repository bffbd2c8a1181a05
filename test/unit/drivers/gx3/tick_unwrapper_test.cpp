#include "irbnav/drivers/gx3/tick_unwrapper.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::drivers::gx3::kGx3TicksPerSecond;
using irbnav::drivers::gx3::TickUnwrapper;

TEST_GROUP(TickUnwrapper){};

TEST(TickUnwrapper, SixteenMicrosecondsPerTick) {
  TickUnwrapper u(kGx3TicksPerSecond);
  CHECK_EQUAL(0, u.unwrap(1000));
  CHECK_EQUAL(16, u.unwrap(1001));
  CHECK_EQUAL(1'000'000 + 16, u.unwrap(1001 + 62'500));
}

TEST(TickUnwrapper, WrapIsContinuous) {
  // The counter wraps every 2^32 / 62,500 = 68,719.476736 s (mip-gx3-35.md §6).
  TickUnwrapper u(kGx3TicksPerSecond, 5'000'000);
  const std::uint32_t before = 0xFFFF'FFF0u;
  CHECK_EQUAL(5'000'000, u.unwrap(before));
  CHECK_EQUAL(5'000'000 + 0x20 * 16, u.unwrap(0x10u));  // 32 ticks later, across the wrap
  CHECK_EQUAL(1u, u.wraps());
  CHECK_EQUAL(0u, u.backwardSteps());
}

TEST(TickUnwrapper, ManyWrapsAccumulate) {
  TickUnwrapper u(kGx3TicksPerSecond);
  u.unwrap(0);
  std::uint32_t t = 0;
  // Step 2^30 ticks at a time: four steps make one wrap; 12 steps make three.
  for (int i = 0; i < 12; ++i) {
    t += 1u << 30;
    u.unwrap(t);
  }
  CHECK_EQUAL(3u, u.wraps());
  // 3 × 2^32 ticks × 16 µs = 206,158.430208 s.
  CHECK_EQUAL(INT64_C(206'158'430'208), u.unwrap(t));
}

TEST(TickUnwrapper, BackwardStepIsAppliedAndCounted) {
  TickUnwrapper u(kGx3TicksPerSecond);
  u.unwrap(100'000);
  CHECK_EQUAL(-16 * 1000, u.unwrap(99'000));
  CHECK_EQUAL(1u, u.backwardSteps());
}

TEST(TickUnwrapper, OtherRatesConvertExactly) {
  TickUnwrapper u(3);  // 1/3 s ticks: floor of exact µs
  u.unwrap(0);
  CHECK_EQUAL(333'333, u.unwrap(1));
  CHECK_EQUAL(1'000'000, u.unwrap(3));
}

TEST(TickUnwrapper, RestartTakesANewOrigin) {
  TickUnwrapper u(kGx3TicksPerSecond);
  u.unwrap(5);
  u.unwrap(62'505);
  u.restart();
  CHECK(!u.started());
  CHECK_EQUAL(0, u.unwrap(7));
}
