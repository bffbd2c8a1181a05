// The fix link's admission: an accepted datagram becomes a fix on the IMU's time base; a
// replayed one, one older than the window, a capture time out of bounds, a flood beyond the rate and
// every forgery are rejected and counted by reason, and none of them moves the replay window.
#include "irbnav/drivers/fixlink/fix_ingest.hpp"

#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"
#include "test_fix_key.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::drivers::fixlink::encodeFixDatagram;
using irbnav::drivers::fixlink::FixDatagram;
using irbnav::drivers::fixlink::FixIngest;
using irbnav::drivers::fixlink::FixIngestConfig;
using irbnav::drivers::fixlink::IngestVerdict;
using irbnav::drivers::fixlink::kFixDatagramBytes;
using irbnav::hal::AbsoluteFix;
using irbnav::hal::TimeUs;
using irbnav::test::testFixKey;
using irbnav::platform::posix::HmacSha256Authenticator;

namespace {

using Datagram = std::array<std::uint8_t, kFixDatagramBytes>;

Datagram make(const irbnav::hal::MessageAuthenticator& auth, std::uint64_t seq, TimeUs t_capture_us,
              TimeUs t_send_us) {
  FixDatagram f;
  f.sequence = seq;
  f.t_capture_us = t_capture_us;
  f.t_send_us = t_send_us;
  f.p_n_m = {1.0, 2.0, 0.5};
  f.has_attitude = true;
  f.q_nb = {1.0f, 0.0f, 0.0f, 0.0f};
  f.sigma_pos_m = 0.3f;
  f.sigma_att_rad = 0.02f;
  Datagram d{};
  encodeFixDatagram(f, auth, d);
  return d;
}

// The sender on the local clock (a fixed offset of 0) unless the test says otherwise; sent at capture time.
FixIngestConfig sameClock() {
  FixIngestConfig c;
  c.clock = irbnav::drivers::fixlink::SenderClock::kFixed;
  return c;
}

Datagram make(const irbnav::hal::MessageAuthenticator& auth, std::uint64_t seq, TimeUs t_capture_us) {
  return make(auth, seq, t_capture_us, t_capture_us);
}

struct Link {
  HmacSha256Authenticator auth{testFixKey(1)};
  FixIngest ingest;
  explicit Link(const FixIngestConfig& c = sameClock()) : ingest(auth, c) {}
  IngestVerdict send(std::uint64_t seq, TimeUs t_capture_us, TimeUs t_rx_us, AbsoluteFix* out = nullptr,
                     TimeUs t_send_us = INT64_MIN) {
    AbsoluteFix f;
    const TimeUs sent = t_send_us == INT64_MIN ? t_capture_us : t_send_us;
    const IngestVerdict v = ingest.onDatagram(make(auth, seq, t_capture_us, sent), t_rx_us, f);
    if (out != nullptr) *out = f;
    return v;
  }
};

constexpr TimeUs kS = irbnav::hal::kUsPerS;

}  // namespace

TEST_GROUP(FixIngest){};

TEST(FixIngest, AnAcceptedDatagramIsAFixOnTheLocalClock) {
  FixIngestConfig c = sameClock();
  c.clock_offset_us = -5 * kS;  // the sender's clock runs 5 s ahead of the local one
  Link link(c);
  AbsoluteFix f;
  CHECK(IngestVerdict::kAccepted == link.send(9, 105 * kS, 101 * kS, &f));
  CHECK_EQUAL(100 * kS, f.t_meas_us);
  CHECK_EQUAL(101 * kS, f.t_rx_us);
  CHECK_EQUAL(2.0, f.p_n_m[1]);
  CHECK(f.has_attitude);
  CHECK_EQUAL(1.0, f.q_nb[0]);
  DOUBLES_EQUAL(0.3, f.sigma_pos_m, 1e-7);
  CHECK_EQUAL(9u, f.sequence);
  CHECK_EQUAL(1u, link.ingest.count(IngestVerdict::kAccepted));
}

TEST(FixIngest, ReplaysAndSequencesBeforeTheWindowAreRejected) {
  Link link;
  CHECK(IngestVerdict::kAccepted == link.send(100, 10 * kS, 11 * kS));
  CHECK(IngestVerdict::kReplayed == link.send(100, 10 * kS, 12 * kS));
  CHECK(IngestVerdict::kAccepted == link.send(103, 11 * kS, 12 * kS));
  CHECK(IngestVerdict::kAccepted == link.send(101, 10 * kS + 500'000, 12 * kS));  // late, within the window
  CHECK(IngestVerdict::kReplayed == link.send(101, 10 * kS + 500'000, 13 * kS));
  CHECK(IngestVerdict::kAccepted == link.send(103 + 63, 12 * kS, 13 * kS));        // 103 is now 63 back
  CHECK(IngestVerdict::kReplayed == link.send(103, 11 * kS, 13 * kS));
  CHECK(IngestVerdict::kBeforeWindow == link.send(102, 11 * kS, 13 * kS));          // 64 back: outside
  CHECK_EQUAL(3u, link.ingest.count(IngestVerdict::kReplayed));
  CHECK_EQUAL(1u, link.ingest.count(IngestVerdict::kBeforeWindow));
}

TEST(FixIngest, CaptureTimesOutOfBoundsAreRejectedWithoutOverflow) {
  Link link;
  CHECK(IngestVerdict::kCaptureOutOfBounds == link.send(1, 89 * kS, 100 * kS));               // 11 s old
  CHECK(IngestVerdict::kCaptureOutOfBounds == link.send(2, 100 * kS + 300'000, 100 * kS));    // 0.3 s ahead
  CHECK(IngestVerdict::kCaptureOutOfBounds == link.send(3, INT64_MAX, 100 * kS));
  CHECK(IngestVerdict::kCaptureOutOfBounds == link.send(4, INT64_MIN + 1, 100 * kS));
  CHECK(IngestVerdict::kCaptureOutOfBounds == link.send(4, 100 * kS, 100 * kS, nullptr, INT64_MAX));  // send time
  CHECK(IngestVerdict::kAccepted == link.send(5, 91 * kS, 100 * kS));                        // 9 s old
  CHECK(IngestVerdict::kAccepted == link.send(6, 100 * kS + 100'000, 100 * kS));             // 0.1 s ahead
  // Rejected fixes did not move the window: sequence 1 may come again, with a good time.
  CHECK(IngestVerdict::kAccepted == link.send(1, 99 * kS, 100 * kS));
  CHECK_EQUAL(5u, link.ingest.count(IngestVerdict::kCaptureOutOfBounds));
}

TEST(FixIngest, AFloodBeyondTheRateIsLimitedAndTheBucketRefills) {
  Link link;  // 20 fixes/s, burst 5
  std::uint64_t seq = 1;
  int accepted = 0;
  for (int i = 0; i < 8; ++i) accepted += link.send(seq++, 10 * kS, 10 * kS) == IngestVerdict::kAccepted;
  CHECK_EQUAL(5, accepted);
  CHECK_EQUAL(3u, link.ingest.count(IngestVerdict::kRateLimited));
  CHECK(IngestVerdict::kRateLimited == link.send(seq, 10 * kS, 10 * kS + 40'000));  // 0.8 of a token
  CHECK(IngestVerdict::kAccepted == link.send(seq, 10 * kS, 10 * kS + 50'000));     // one token, same seq
  // A long quiet spell refills to the burst, not beyond.
  accepted = 0;
  for (int i = 0; i < 8; ++i) accepted += link.send(++seq, 20 * kS, 20 * kS) == IngestVerdict::kAccepted;
  CHECK_EQUAL(5, accepted);
}

TEST(FixIngest, ForgeriesAreCountedByReasonAndChangeNothing) {
  Link link;
  const HmacSha256Authenticator attacker(testFixKey(2));
  AbsoluteFix f;
  f.sequence = 4242;
  CHECK(IngestVerdict::kBadTag == link.ingest.onDatagram(make(attacker, 50, 10 * kS), 10 * kS, f));
  Datagram d = make(link.auth, 50, 10 * kS);
  d[30] ^= 0x40;
  CHECK(IngestVerdict::kBadTag == link.ingest.onDatagram(d, 10 * kS, f));
  d = make(link.auth, 50, 10 * kS);
  d[0] = 'X';
  CHECK(IngestVerdict::kBadMagic == link.ingest.onDatagram(d, 10 * kS, f));
  CHECK(IngestVerdict::kBadLength == link.ingest.onDatagram(std::span(d.data(), 40), 10 * kS, f));
  CHECK_EQUAL(4242u, f.sequence);  // nothing written
  CHECK(IngestVerdict::kAccepted == link.send(50, 10 * kS, 10 * kS));  // the window never saw 50
  CHECK_EQUAL(5u, link.ingest.received());
  CHECK_EQUAL(4u, link.ingest.rejected());
  CHECK_EQUAL(2u, link.ingest.count(IngestVerdict::kBadTag));
  std::uint64_t sum = 0;
  for (int v = 0; v < static_cast<int>(IngestVerdict::kCount); ++v) sum += link.ingest.count(static_cast<IngestVerdict>(v));
  CHECK_EQUAL(link.ingest.received(), sum);
  STRCMP_EQUAL("bad-tag", irbnav::drivers::fixlink::ingestVerdictName(IngestVerdict::kBadTag));
}

TEST(FixIngest, SignedButImplausibleFixesAreRefusedAndLeaveTheWindowAlone) {
  // A datagram with a valid tag may still carry what no IRB service produces: 1e300 m, a σ of 1e30 m.
  Link link;
  FixDatagram far;
  far.sequence = 7;
  far.t_capture_us = far.t_send_us = 10 * kS;
  far.p_n_m = {1e300, 0.0, 0.0};
  far.sigma_pos_m = 0.3f;
  Datagram d{};
  encodeFixDatagram(far, link.auth, d);
  AbsoluteFix f;
  f.sequence = 4242;
  CHECK(IngestVerdict::kImplausible == link.ingest.onDatagram(d, 10 * kS, f));
  far.p_n_m = {1.0, 2.0, 0.0};
  far.sigma_pos_m = 1e30f;
  encodeFixDatagram(far, link.auth, d);
  CHECK(IngestVerdict::kImplausible == link.ingest.onDatagram(d, 10 * kS, f));
  CHECK_EQUAL(4242u, f.sequence);  // nothing written
  CHECK_EQUAL(2u, link.ingest.count(IngestVerdict::kImplausible));
  CHECK(IngestVerdict::kAccepted == link.send(7, 10 * kS, 10 * kS));  // the window never saw 7
  STRCMP_EQUAL("implausible", irbnav::drivers::fixlink::ingestVerdictName(IngestVerdict::kImplausible));
}
