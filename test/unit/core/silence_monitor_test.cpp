// A sample stream's silences: none before the first sample, one begun when the last sample is older than
// the threshold (not at it), ended by the next sample with its gap measured; every silence counted once.
#include "irbnav/core/silence_monitor.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::core::SilenceMonitor;

TEST_GROUP(SilenceMonitor){};

TEST(SilenceMonitor, NothingIsSilentBeforeTheFirstSample) {
  SilenceMonitor m(500'000);
  CHECK_FALSE(m.check(10'000'000));
  CHECK_EQUAL(0u, m.counters().silences);
}

TEST(SilenceMonitor, ASilenceBeginsPastTheThresholdAndTheNextSampleEndsIt) {
  SilenceMonitor m(500'000);
  m.onSample(1'000'000);
  CHECK_FALSE(m.check(1'500'000));  // exactly the threshold: not yet
  CHECK_TRUE(m.check(1'500'001));
  CHECK_TRUE(m.check(2'900'000));   // still the same silence
  CHECK_EQUAL(1u, m.counters().silences);
  CHECK_EQUAL(0u, m.counters().recoveries);
  m.onSample(3'000'000);
  CHECK_FALSE(m.silent());
  CHECK_FALSE(m.check(3'010'000));
  CHECK_EQUAL(1u, m.counters().recoveries);
  CHECK_EQUAL(2'000'000, m.counters().longest_us);
  // A second, shorter silence: counted, the longest kept.
  m.onSample(3'020'000);
  CHECK_TRUE(m.check(3'600'000));
  m.onSample(3'700'000);
  CHECK_EQUAL(2u, m.counters().silences);
  CHECK_EQUAL(2u, m.counters().recoveries);
  CHECK_EQUAL(2'000'000, m.counters().longest_us);
}

TEST(SilenceMonitor, SamplesCloserThanTheThresholdAreNeverASilence) {
  SilenceMonitor m(500'000);
  for (std::int64_t t = 0; t < 10'000'000; t += 400'000) {
    m.onSample(t);
    CHECK_FALSE(m.check(t + 450'000));
  }
  CHECK_EQUAL(0u, m.counters().silences);
  CHECK_EQUAL(0, m.counters().longest_us);
}
