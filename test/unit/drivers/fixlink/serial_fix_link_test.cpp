// The fix link on a serial line as the firmware runs it: datagrams signed on the host (nettle), framed, and
// verified by the portable HMAC; accepted at their closing byte's arrival, and every hostile or spoilt frame
// refused and counted: forged, replayed, cut on the line, run together, and noise between frames.
#include "irbnav/drivers/fixlink/serial_fix_link.hpp"

#include <vector>

#include "CppUTest/TestHarness.h"
#include "irbnav/drivers/fixlink/hmac_sha256.hpp"
#include "irbnav/platform/posix/hmac_sha256_authenticator.hpp"
#include "test_fix_key.hpp"

using namespace irbnav::drivers::fixlink;
using irbnav::hal::AbsoluteFix;
using irbnav::hal::TimeUs;

namespace {

constexpr TimeUs kS = irbnav::hal::kUsPerS;

std::vector<std::uint8_t> frame(const irbnav::hal::MessageAuthenticator& auth, std::uint64_t seq, TimeUs t_capture_us,
                                bool forge = false) {
  FixDatagram f;
  f.sequence = seq;
  f.t_capture_us = t_capture_us;
  f.t_send_us = t_capture_us;
  f.p_n_m = {1.0, 2.0, 0.0};  // zeros in the doubles: COBS blocks of every size
  f.has_attitude = true;
  f.sigma_pos_m = 0.3f;
  f.sigma_att_rad = 0.02f;
  std::array<std::uint8_t, kFixDatagramBytes> d{};
  encodeFixDatagram(f, auth, d);
  if (forge) d[40] ^= 0x01;  // the position changed after signing
  std::vector<std::uint8_t> out(kFixFrameBytes);
  out.resize(encodeCobsFrame(d, out));
  return out;
}

struct Line {
  std::vector<std::uint8_t> bytes;
  void add(const std::vector<std::uint8_t>& b) { bytes.insert(bytes.end(), b.begin(), b.end()); }
};

}  // namespace

TEST_GROUP(SerialFixLink){};

TEST(SerialFixLink, TakesTheHostsSignedFramesAndCountsEveryHostileOrSpoiltOne) {
  const irbnav::platform::posix::FixKey key = irbnav::test::testFixKey(2);
  const irbnav::platform::posix::HmacSha256Authenticator host(key);  // the sender: nettle
  const HmacSha256 mcu(std::span<const std::uint8_t>(key.bytes.data(), key.size));  // the firmware's
  FixIngestConfig config;
  config.clock = SenderClock::kFixed;  // the sender on the board's clock
  SerialFixLink link(mcu, config);

  Line line;
  line.add({0x13, 0x37, 0x00, 0x00});                  // noise before the first frame, then idle
  line.add(frame(host, 1, 10 * kS));                   // accepted
  line.add(frame(host, 2, 11 * kS, /*forge=*/true));   // bad tag
  line.add(frame(host, 1, 10 * kS));                   // replayed
  std::vector<std::uint8_t> cut = frame(host, 3, 12 * kS);
  cut.erase(cut.begin() + 30);                         // a byte lost on the line
  line.add(cut);
  std::vector<std::uint8_t> joined = frame(host, 4, 13 * kS);
  joined.pop_back();                                   // its 0x00 lost: it runs into the next frame
  line.add(joined);
  line.add(frame(host, 5, 14 * kS));
  line.add(frame(host, 6, 15 * kS));                   // accepted

  // Byte i arrives at 15 s + i × 87 µs (115200 baud); a frame is judged at its 0x00's arrival.
  std::vector<AbsoluteFix> fixes;
  std::vector<TimeUs> closing_times;
  for (std::size_t i = 0; i < line.bytes.size(); ++i) {
    const TimeUs t = 15 * kS + static_cast<TimeUs>(i) * 87;
    AbsoluteFix f;
    if (link.onByte(line.bytes[i], t, f)) {
      fixes.push_back(f);
      closing_times.push_back(t);
    }
  }
  LONGS_EQUAL(2, fixes.size());
  CHECK_EQUAL(10 * kS, fixes[0].t_meas_us);
  CHECK_EQUAL(15 * kS, fixes[1].t_meas_us);
  CHECK_EQUAL(closing_times[0], fixes[0].t_rx_us);
  CHECK_EQUAL(closing_times[1], fixes[1].t_rx_us);
  DOUBLES_EQUAL(2.0, fixes[1].p_n_m[1], 0.0);

  const FixIngest& in = link.ingest();
  LONGS_EQUAL(2, in.count(IngestVerdict::kAccepted));
  LONGS_EQUAL(1, in.count(IngestVerdict::kBadTag));
  LONGS_EQUAL(1, in.count(IngestVerdict::kReplayed));
  // The noise and the cut frame decode short (bad length) or not at all (malformed); the joined pair is too long.
  LONGS_EQUAL(1, link.frames().oversize);
  CHECK_EQUAL(link.frames().frames, in.received());
  LONGS_EQUAL(in.received(), in.count(IngestVerdict::kAccepted) + in.count(IngestVerdict::kBadTag) +
                                 in.count(IngestVerdict::kReplayed) + in.count(IngestVerdict::kBadLength));
  LONGS_EQUAL(2, in.count(IngestVerdict::kBadLength) + link.frames().malformed);
  LONGS_EQUAL(line.bytes.size(), link.frames().bytes);
}
