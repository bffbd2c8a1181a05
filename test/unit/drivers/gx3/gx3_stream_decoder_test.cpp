// The whole receive path (framing, routing, decode, time) against the real capture
// ../shared/data/microstrain/mip_data.bin (§5.1), random chunking, every single-byte corruption of the golden
// packets, truncation at every offset, and the timing rules of gx3_stream_decoder.hpp.
#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"

#include <random>
#include <string>
#include <vector>

#include "mip_test_util.hpp"
#include "shared_capture.hpp"

#include "CppUTest/TestHarness.h"

namespace gx3 = irbnav::drivers::gx3;
using irbnav::test::Bytes;
using irbnav::test::hex;
using irbnav::test::toBytes;

namespace {

// Records everything the decoder emits, as comparable text lines.
struct Recorder final : gx3::Gx3Listener {
  std::vector<Bytes> packets;
  std::vector<irbnav::hal::ImuSample> imu;
  std::vector<irbnav::hal::GnssFix> gnss;
  std::vector<irbnav::hal::AttitudeSample> att;
  std::size_t replies = 0;
  void onPacket(const gx3::MipPacketView& p) override { packets.emplace_back(p.bytes.begin(), p.bytes.end()); }
  void onImu(const irbnav::hal::ImuSample& s) override { imu.push_back(s); }
  void onGnss(const irbnav::hal::GnssFix& f) override { gnss.push_back(f); }
  void onAttitude(const irbnav::hal::AttitudeSample& a) override { att.push_back(a); }
  void onReply(const gx3::CommandReplies&, const gx3::MipPacketView&) override { ++replies; }
};

void feedChunks(gx3::Gx3StreamDecoder& d, const Bytes& data, Recorder& r, std::mt19937& rng, std::size_t max_chunk) {
  std::uniform_int_distribution<std::size_t> len(1, max_chunk);
  for (std::size_t i = 0; i < data.size();) {
    const std::size_t n = std::min(len(rng), data.size() - i);
    d.feed(std::span<const std::uint8_t>(data.data() + i, n), irbnav::hal::kTimeUnknownUs, r);
    i += n;
  }
  d.finish(r);
}

// Golden packets of §8.2 that frame (commands, replies, data), used for the corruption sweep.
std::vector<Bytes> goldenPackets() {
  const char* v[] = {
      "75 65 01 02 02 01 E0 C6", "75 65 01 04 04 F1 01 00 D5 6A", "75 65 01 00 DB 05",
      "75 65 01 0A 04 F1 05 00 06 83 00 00 00 00 68 7D",
      "75 65 80 0E 0E 04 3F 80 00 00 40 00 00 00 C0 40 00 00 79 ED",
      "75 65 0C 0D 0D 08 01 03 04 00 0A 05 00 0A 0E 00 0A 41 95",
      "75 65 0C 08 04 F1 06 00 04 83 03 E8 5B F5",
      "75 65 80 14 06 0E 00 00 F4 24 0E 04 00 00 00 00 00 00 00 00 BF 80 00 00 EB 01",
      "75 65 80 19 0E 12 41 15 18 01 00 00 00 00 07 08 00 07 0B 0F 01 00 00 00 0C 1D CD 65 00 8E 3C",
      "75 65 81 2C 2C 03 40 47 C0 00 00 00 00 00 C0 5E 90 00 00 00 00 00 40 59 20 00 00 00 00 00 40 5E 10 00 00 00"
      " 00 00 40 20 00 00 40 80 00 00 00 1F 51 A1",
      "75 65 0C 04 04 F1 55 01 35 55"};
  std::vector<Bytes> out;
  for (const char* s : v) out.push_back(hex(s));
  return out;
}

}  // namespace

TEST_GROUP(Gx3StreamDecoder){};

TEST(Gx3StreamDecoder, TheRealCaptureDecodesCompletely) {
  Bytes data;
  if (!irbnav::test::readSharedCapture("microstrain/mip_data.bin", "Gx3StreamDecoder.TheRealCaptureDecodesCompletely",
                                       data)) {
    return;
  }
  gx3::Gx3StreamDecoder d;
  Recorder r;
  d.feed(std::span<const std::uint8_t>(data), irbnav::hal::kTimeUnknownUs, r);
  d.finish(r);
  // §5.1: 8,384 packets, 0 checksum failures, 0 skipped; 1 reply (Resume ACK), 7,157 AHRS, 714 + 512 of sets
  // the GX3-35 lacks (0x82, 0xA0), ignored and counted.
  CHECK_EQUAL(8'384u, d.framing().packets);
  CHECK_EQUAL(0u, d.framing().checksum_failures);
  CHECK_EQUAL(0u, d.framing().bytes_skipped);
  CHECK_EQUAL(0u, d.framing().truncated);
  CHECK_EQUAL(1u, d.counters().reply_packets);
  CHECK_EQUAL(1u, r.replies);
  CHECK_EQUAL(7'157u, d.counters().ahrs_packets);
  CHECK_EQUAL(714u + 512u, d.counters().unknown_sets);
  CHECK_EQUAL(0u, d.counters().malformed + d.counters().non_finite + d.counters().out_of_range);
  CHECK_EQUAL(2u * 4'473u, d.counters().unknown_fields);  // D5 and D6 in 4,473 AHRS packets, skipped by length
  CHECK_EQUAL(4'473u, d.counters().imu_samples);
  CHECK_EQUAL(7'157u, d.counters().untimed_ahrs);  // no 0x0E in this newer device's packets
  // First data packet (§5.1), in SI.
  DOUBLES_EQUAL(0.017417643 * 9.80665, r.imu.front().f_b_mps2[0], 1e-7);
  DOUBLES_EQUAL(-0.0042687873, r.imu.front().omega_b_radps[2], 1e-9);
  CHECK(r.imu.front().flags & irbnav::hal::kImuFlagTimeFromRx);
}

TEST(Gx3StreamDecoder, RandomChunkingGivesIdenticalResults) {
  Bytes data;
  if (!irbnav::test::readSharedCapture("microstrain/mip_data.bin", "Gx3StreamDecoder.RandomChunkingGivesIdenticalResults",
                                       data)) {
    return;
  }
  gx3::Gx3StreamDecoder whole;
  Recorder ref;
  whole.feed(std::span<const std::uint8_t>(data), irbnav::hal::kTimeUnknownUs, ref);
  whole.finish(ref);
  std::mt19937 rng(20261213);
  for (std::size_t max_chunk : {1u, 7u, 64u, 4096u}) {
    gx3::Gx3StreamDecoder d;
    Recorder r;
    feedChunks(d, data, r, rng, max_chunk);
    CHECK_EQUAL(ref.packets.size(), r.packets.size());
    CHECK(ref.packets == r.packets);
    CHECK_EQUAL(ref.imu.size(), r.imu.size());
    for (std::size_t i = 0; i < r.imu.size(); ++i) CHECK(ref.imu[i].f_b_mps2 == r.imu[i].f_b_mps2);
    CHECK_EQUAL(whole.counters().unknown_fields, d.counters().unknown_fields);
  }
}

TEST(Gx3StreamDecoder, EverySingleByteCorruptionIsRejectedOrCaught) {
  // Each golden packet, every byte, every other value, followed by a valid trailer packet: the corrupted packet
  // is never delivered (the parser rejects it: no sync, checksum, field lengths; or the decoder rejects it),
  // and the trailer is always recovered once the stream ends.
  const std::vector<Bytes> packets = goldenPackets();
  const Bytes trailer = hex("75 65 01 04 04 F1 02 00 D6 6C");
  std::size_t cases = 0, caught_by_checksum = 0;
  for (const Bytes& good : packets) {
    for (std::size_t i = 0; i < good.size(); ++i) {
      for (int x = 1; x < 256; ++x) {
        Bytes bad = good;
        bad[i] = static_cast<std::uint8_t>(bad[i] ^ x);
        gx3::Gx3StreamDecoder d;
        Recorder r;
        const Bytes stream = irbnav::test::concat({bad, trailer});
        d.feed(std::span<const std::uint8_t>(stream), 0, r);
        d.finish(r);
        ++cases;
        caught_by_checksum += d.framing().checksum_failures > 0 ? 1 : 0;
        // Whatever framed must be the trailer only (a corruption that frames as another packet is a failure).
        if (r.packets.size() != 1 || r.packets.back() != trailer) {
          FAIL(("corruption accepted: " + irbnav::test::toHex(bad)).c_str());
        }
      }
    }
  }
  CHECK(cases > 10'000u);
  CHECK(caught_by_checksum > cases / 2);
}

TEST(Gx3StreamDecoder, TruncationAtEveryOffsetEndsCleanlyWithACount) {
  const std::vector<Bytes> packets = goldenPackets();
  Bytes stream;
  std::vector<std::size_t> ends;
  for (const Bytes& p : packets) {
    stream.insert(stream.end(), p.begin(), p.end());
    ends.push_back(stream.size());
  }
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    gx3::Gx3StreamDecoder d;
    Recorder r;
    d.feed(std::span<const std::uint8_t>(stream.data(), cut), 0, r);
    d.finish(r);
    std::size_t complete = 0;
    while (complete < ends.size() && ends[complete] <= cut) ++complete;
    CHECK_EQUAL(complete, r.packets.size());
    const bool partial = complete < ends.size() && cut > (complete == 0 ? 0 : ends[complete - 1]);
    CHECK_EQUAL(partial ? 1u : 0u, d.framing().truncated);
    CHECK_EQUAL(0u, d.buffered());
    if (partial) CHECK(d.framing().bytes_skipped > 0);
  }
}

namespace {
Bytes timedAccelGyro(std::uint32_t ticks, float ax) {
  gx3::MipPacketBuilder b(gx3::kDataSetAhrs);
  gx3::BeWriter& a = b.beginField(gx3::kFieldScaledAccel);
  a.f32(ax);
  a.f32(0.0f);
  a.f32(-1.0f);
  gx3::BeWriter& g = b.beginField(gx3::kFieldScaledGyro);
  for (int i = 0; i < 3; ++i) g.f32(0.0f);
  b.beginField(gx3::kFieldInternalTimestamp).u32(ticks);
  b.finish();
  return toBytes(b.packet());
}
}  // namespace

TEST(Gx3StreamDecoder, DeviceTimeIsMappedOntoTheHostByTheSmallestDelay) {
  // 100 Hz device time across a counter wrap; host receive times with a 3 ms minimum delay plus jitter.
  gx3::Gx3StreamDecoder d;
  Recorder r;
  const std::uint32_t t0 = 0xFFFFFFFFu - 300;  // wraps after 301 ticks (~19 ms)
  const irbnav::hal::TimeUs host0 = 1'000'000;
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> jitter(0, 4000);
  for (int k = 0; k < 200; ++k) {
    const std::uint32_t ticks = t0 + static_cast<std::uint32_t>(625 * k);  // 10 ms = 625 ticks
    const irbnav::hal::TimeUs rx = host0 + 10'000 * k + 3'000 + (k == 50 ? 0 : jitter(rng) + 1);
    const Bytes p = timedAccelGyro(ticks, 0.0f);
    d.feed(std::span<const std::uint8_t>(p), rx, r);
  }
  CHECK_EQUAL(200u, r.imu.size());
  CHECK_EQUAL(1u, d.ticks().wraps());
  // Packet 50 has the minimum delay: from it on, t_meas = its device time + (host0 + 3 ms), the transport
  // delay's floor (which no host can observe). Afterwards the estimate may creep up by the allowed drift,
  // 200 ppm × 10 ms = 2 µs a packet, until a low-delay packet pulls it down again.
  CHECK_EQUAL(host0 + 3'000 + 10'000 * 50, r.imu[50].t_meas_us);
  for (int k = 50; k < 200; ++k) {
    const irbnav::hal::DurationUs err = r.imu[static_cast<std::size_t>(k)].t_meas_us - (host0 + 3'000 + 10'000 * k);
    CHECK(err >= 0);
    CHECK(err <= 2 * (k - 50));
  }
  CHECK_EQUAL(0u, d.counters().ahrs_gaps);
}

TEST(Gx3StreamDecoder, ADroppedPacketIsCountedAndFlagged) {
  gx3::Gx3StreamDecoder d;
  Recorder r;
  for (std::uint32_t k : {0u, 1u, 2u, 4u, 5u}) {  // packet 3 lost
    const Bytes p = timedAccelGyro(625 * k, 0.0f);
    d.feed(std::span<const std::uint8_t>(p), irbnav::hal::kTimeUnknownUs, r);
  }
  CHECK_EQUAL(1u, d.counters().ahrs_gaps);
  CHECK_EQUAL(5u, r.imu.size());
  CHECK(r.imu[3].flags & irbnav::hal::kImuFlagAfterGap);
  CHECK_FALSE(r.imu[4].flags & irbnav::hal::kImuFlagAfterGap);
  CHECK_EQUAL(40'000, r.imu[3].t_meas_us - r.imu[0].t_meas_us);
}

TEST(Gx3StreamDecoder, GpsFixesAreTimedThroughTheCorrelationTimestamp) {
  gx3::Gx3StreamDecoder d;
  Recorder r;
  // A GPS packet before any correlation: timed by its receive time, counted.
  gx3::MipPacketBuilder g(gx3::kDataSetGps);
  gx3::BeWriter& llh = g.beginField(gx3::kFieldGpsLlh);
  for (double v : {45.0, 7.0, 300.0, 250.0}) llh.f64(v);
  llh.f32(1.0f);
  llh.f32(2.0f);
  llh.u16(0x1F);
  gx3::BeWriter& t = g.beginField(gx3::kFieldGpsTime);
  t.f64(1000.5);
  t.u16(2000);
  t.u16(0x03);
  g.finish();
  const Bytes gps = toBytes(g.packet());
  d.feed(std::span<const std::uint8_t>(gps), 5'000'000, r);
  CHECK_EQUAL(1u, r.gnss.size());
  CHECK_EQUAL(5'000'000, r.gnss[0].t_meas_us);
  CHECK_EQUAL(1u, d.counters().gnss_time_from_rx);
  // An AHRS packet with 0x0E and 0x12 (time of week 1000.0 at host 6 s), then the same GPS packet again.
  gx3::MipPacketBuilder a(gx3::kDataSetAhrs);
  a.beginField(gx3::kFieldInternalTimestamp).u32(62'500);
  gx3::BeWriter& c = a.beginField(gx3::kFieldGpsCorrelationTimestamp);
  c.f64(1000.0);
  c.u16(2000);
  c.u16(0x07);
  a.finish();
  const Bytes ahrs = toBytes(a.packet());
  d.feed(std::span<const std::uint8_t>(ahrs), 6'000'000, r);
  d.feed(std::span<const std::uint8_t>(gps), 6'900'000, r);
  CHECK_EQUAL(2u, r.gnss.size());
  CHECK_EQUAL(6'500'000, r.gnss[1].t_meas_us);  // 0.5 s of GPS time after the correlation point
  CHECK_EQUAL(6'900'000, r.gnss[1].t_rx_us);
  CHECK_EQUAL(1u, d.counters().gnss_time_from_rx);
}

TEST(Gx3StreamDecoder, RejectedPacketsNeverReachTheListener) {
  gx3::Gx3StreamDecoder d;
  Recorder r;
  const Bytes nan_accel = hex("75 65 80 0E 0E 04 3E 7A 63 A0 BB 8E 3B 29 7F E5 BF 7F 84 EE");  // G34 (E2)
  d.feed(std::span<const std::uint8_t>(nan_accel), 0, r);
  CHECK_EQUAL(1u, d.counters().non_finite);
  CHECK_EQUAL(0u, r.imu.size());
  CHECK_EQUAL(0u, d.counters().ahrs_packets);
}

TEST(Gx3StreamDecoder, ANewPacketTimeoutKeepsTheCountsAndThePartialPacket) {
  gx3::Gx3StreamDecoder d;
  Recorder r;
  const Bytes ping_ack = hex("75 65 01 04 04 F1 01 00 D5 6A");
  d.feed(ping_ack, 0, r);
  d.feed(std::span<const std::uint8_t>(ping_ack.data(), 4), 10, r);  // half of a second packet
  d.setPacketTimeout(gx3::mipPacketTimeoutUs(921600));           // after a baud change
  CHECK_EQUAL(1u, d.framing().packets);
  CHECK_EQUAL(4u, d.buffered());
  d.feed(std::span<const std::uint8_t>(ping_ack.data() + 4, ping_ack.size() - 4), 20, r);
  CHECK_EQUAL(2u, d.framing().packets);
}

TEST(Gx3StreamDecoder, PacketsBeyondTheSensorsRangeAreDroppedWholeAndCounted) {
  // Valid checksums and finite values a GX3-35 cannot produce (±3e38 g, 50 rad/s): corrupt all the same.
  gx3::Gx3StreamDecoder d;
  Recorder r;
  const auto feed = [&](const Bytes& p) { d.feed(std::span<const std::uint8_t>(p), irbnav::hal::kTimeUnknownUs, r); };
  feed(timedAccelGyro(0, 0.0f));
  feed(timedAccelGyro(625, 3e38f));
  feed(timedAccelGyro(1250, -3e38f));
  feed(timedAccelGyro(1875, 19.0f));  // within ±18 g × 1.1 = 19.8 g: a reading
  feed(timedAccelGyro(2500, 20.0f));  // beyond it
  gx3::MipPacketBuilder b(gx3::kDataSetAhrs);
  gx3::BeWriter& a = b.beginField(gx3::kFieldScaledAccel);
  for (float x : {0.0f, 0.0f, -1.0f}) a.f32(x);
  gx3::BeWriter& g = b.beginField(gx3::kFieldScaledGyro);
  for (float x : {0.0f, 50.0f, 0.0f}) g.f32(x);
  b.beginField(gx3::kFieldInternalTimestamp).u32(3125);
  b.finish();
  feed(toBytes(b.packet()));
  CHECK_EQUAL(3u, d.counters().accel_beyond_range);
  CHECK_EQUAL(1u, d.counters().gyro_beyond_range);
  CHECK_EQUAL(2u, d.counters().ahrs_packets);
  CHECK_EQUAL(2u, r.imu.size());
  for (const auto& s : r.imu) CHECK(std::fabs(s.f_b_mps2[0]) < 20.0 * 9.80665);
}

TEST(Gx3StreamDecoder, ACounterThatStepsBackIsReanchoredSoDeviceTimeNeverGoesBackwards) {
  // A jump of exactly 2^31 ticks reads as a step back (tick_unwrapper.hpp): the samples after it continue one
  // period after the last one, counted and flagged, never 9.5 h in the past.
  gx3::Gx3StreamDecoder d;
  Recorder r;
  for (std::uint32_t ticks : {0u, 625u, 1250u, 1250u + 0x80000000u, 1875u + 0x80000000u, 2500u + 0x80000000u}) {
    const Bytes p = timedAccelGyro(ticks, 0.0f);
    d.feed(std::span<const std::uint8_t>(p), irbnav::hal::kTimeUnknownUs, r);
  }
  CHECK_EQUAL(6u, r.imu.size());
  CHECK_EQUAL(1u, d.counters().clock_steps_back);
  for (std::size_t i = 1; i < r.imu.size(); ++i) CHECK_EQUAL(10'000, r.imu[i].t_meas_us - r.imu[i - 1].t_meas_us);
  CHECK(r.imu[3].flags & irbnav::hal::kImuFlagAfterGap);
  CHECK_FALSE(r.imu[4].flags & irbnav::hal::kImuFlagAfterGap);
}
