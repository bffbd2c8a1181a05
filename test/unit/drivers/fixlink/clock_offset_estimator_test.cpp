// The sender clock's offset (docs/live.md, "Clock domains"): a sender clock an hour off and drifting by
// tens to hundreds of ppm, seen through a network with random delays and late outliers, is mapped onto the
// local clock within a few milliseconds; a clock set back is followed after three datagrams; one late
// datagram moves nothing. The same sender through FixIngest gives fixes whose capture times land where the
// images were taken, and a receiver that assumed a shared clock would have refused every one.
#include "irbnav/drivers/fixlink/clock_offset_estimator.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "irbnav/drivers/fixlink/fix_ingest.hpp"
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"
#include "test_fix_key.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::drivers::fixlink::ClockOffsetEstimator;
using irbnav::drivers::fixlink::FixDatagram;
using irbnav::drivers::fixlink::FixIngest;
using irbnav::drivers::fixlink::FixIngestConfig;
using irbnav::drivers::fixlink::IngestVerdict;
using irbnav::drivers::fixlink::SenderClock;
using irbnav::hal::TimeUs;

namespace {

constexpr TimeUs kS = irbnav::hal::kUsPerS;

// A sender clock: sender = local·(1 + skew) + offset; local times from 1,000 s.
struct SkewedClock {
  TimeUs offset_us;
  double skew_ppm;
  TimeUs senderAt(TimeUs local_us) const {
    return local_us + offset_us + static_cast<TimeUs>(std::llround(static_cast<double>(local_us) * skew_ppm * 1e-6));
  }
  TimeUs trueOffsetAt(TimeUs local_us) const { return local_us - senderAt(local_us); }
};

// Network delays: 0.3 ms + exponential (mean 2 ms), and one datagram in 20 held up by 50-400 ms.
struct Network {
  std::mt19937_64 rng{7};
  TimeUs delay() {
    std::exponential_distribution<double> jitter(1.0 / 2000.0);
    std::uniform_int_distribution<int> late(0, 19);
    std::uniform_int_distribution<TimeUs> hold(50'000, 400'000);
    TimeUs d = 300 + static_cast<TimeUs>(jitter(rng));
    if (late(rng) == 0) d += hold(rng);
    return d;
  }
};

struct Errors {
  double worst_us = 0.0, sum_us = 0.0;
  int n = 0;
  void add(double e) {
    worst_us = std::fmax(worst_us, std::fabs(e));
    sum_us += std::fabs(e);
    ++n;
  }
};

// One hour at one datagram a second; the error of the estimate against the true offset at each arrival.
Errors runHour(const SkewedClock& clock, ClockOffsetEstimator& est) {
  Network net;
  Errors e;
  for (int i = 0; i < 3600; ++i) {
    const TimeUs sent_local = 1000 * kS + i * kS;
    const TimeUs arrival = sent_local + net.delay();
    est.observe(clock.senderAt(sent_local), arrival);
    if (i >= 5) e.add(static_cast<double>(est.offset() - clock.trueOffsetAt(arrival)));
  }
  return e;
}

}  // namespace

TEST_GROUP(ClockOffsetEstimator){};

TEST(ClockOffsetEstimator, ASkewedClockIsMappedWithinTheNetworkDelay) {
  ClockOffsetEstimator est;
  const SkewedClock clock{3600 * kS + 123'456, 0.0};  // the sender's clock an hour and 0.12 s ahead
  const Errors e = runHour(clock, est);
  CHECK(est.valid());
  CHECK_EQUAL(3600u, est.observations());
  CHECK_EQUAL(0u, est.steps());
  std::printf("worst %.0f mean %.0f\n", e.worst_us, e.sum_us / e.n);
  CHECK_TRUE(e.worst_us < 6000.0);       // the estimate lies among the smallest delays, never at a late one
  CHECK_TRUE(e.sum_us / e.n < 2000.0);  // below the mean delay (2.3 ms)
}

TEST(ClockOffsetEstimator, DriftingClocksAreFollowedBothWays) {
  for (double skew : {-300.0, -50.0, 50.0, 300.0}) {
    ClockOffsetEstimator est;
    const SkewedClock clock{-7200 * kS, skew};
    const Errors e = runHour(clock, est);
    std::printf("skew %+.0f ppm: worst %.0f mean %.0f skew seen %+.1f ppm\n", skew, e.worst_us, e.sum_us / e.n, -est.skewPpm());
    CHECK_EQUAL(0u, est.steps());
    CHECK_TRUE(e.worst_us < 6000.0);
    CHECK_TRUE(e.sum_us / e.n < 2000.0);  // below the mean delay (2.3 ms)
    DOUBLES_EQUAL(-skew, est.skewPpm(), 5.0);  // local − sender falls as the sender runs fast
  }
}

TEST(ClockOffsetEstimator, AClockSetBackIsFollowedAfterThreeDatagramsAndALateOneMovesNothing) {
  ClockOffsetEstimator est;
  for (int i = 0; i < 10; ++i) est.observe(100 * kS + i * kS, 50 * kS + i * kS + 1000);
  CHECK_EQUAL(-50 * kS + 1000, est.offset());
  est.observe(110 * kS, 60 * kS + 900'000);  // held up 0.9 s: a bound far above, once
  CHECK_EQUAL(-50 * kS + 1000 + 949, est.offset());  // risen only by the drift allowance: 500 ppm of 1.899 s
  est.observe(111 * kS, 61 * kS + 1000);
  CHECK_EQUAL(-50 * kS + 1000, est.offset());
  // The sender's clock is set back by 10 s: its stamps are 10 s smaller from now on.
  est.observe(102 * kS, 62 * kS + 2000);
  est.observe(103 * kS, 63 * kS + 1500);
  CHECK_EQUAL(0u, est.steps());
  est.observe(104 * kS, 64 * kS + 1800);
  CHECK_EQUAL(1u, est.steps());
  CHECK_EQUAL(-40 * kS + 1500, est.offset());  // the smallest of the three
  est.observe(105 * kS, 65 * kS + 1000);
  CHECK_EQUAL(-40 * kS + 1000, est.offset());
}

TEST(ClockOffsetEstimator, FixIngestPutsASkewedDriftingSendersCapturesOnTheLocalClock) {
  const irbnav::platform::posix::HmacSha256Authenticator auth(irbnav::test::testFixKey(1));
  FixIngest estimating(auth, FixIngestConfig{});
  FixIngestConfig same;
  same.clock = SenderClock::kFixed;  // a receiver that assumes the sender shares its clock
  FixIngest naive(auth, same);
  const SkewedClock clock{-3 * 3600 * kS, 150.0};
  Network net;
  Errors e;
  for (int i = 0; i < 600; ++i) {
    const TimeUs captured_local = 1000 * kS + i * kS;
    const TimeUs sent_local = captured_local + 1'500'000;  // the cloud's answer, 1.5 s later
    FixDatagram f;
    f.sequence = static_cast<std::uint64_t>(i + 1);
    f.t_capture_us = clock.senderAt(captured_local);
    f.t_send_us = clock.senderAt(sent_local);
    f.p_n_m = {1.0, 2.0, 0.0};
    std::array<std::uint8_t, irbnav::drivers::fixlink::kFixDatagramBytes> d{};
    encodeFixDatagram(f, auth, d);
    const TimeUs arrival = sent_local + net.delay();
    irbnav::hal::AbsoluteFix out;
    CHECK(IngestVerdict::kAccepted == estimating.onDatagram(d, arrival, out));
    CHECK_EQUAL(arrival, out.t_rx_us);
    if (i >= 5) e.add(static_cast<double>(out.t_meas_us - captured_local));
    CHECK(IngestVerdict::kCaptureOutOfBounds == naive.onDatagram(d, arrival, out));
  }
  std::printf("ingest: worst %.0f mean %.0f\n", e.worst_us, e.sum_us / e.n);
  CHECK_TRUE(e.worst_us < 6000.0);
  CHECK_TRUE(e.sum_us / e.n < 2000.0);  // below the mean delay (2.3 ms)
  CHECK_EQUAL(600u, naive.count(IngestVerdict::kCaptureOutOfBounds));
}
