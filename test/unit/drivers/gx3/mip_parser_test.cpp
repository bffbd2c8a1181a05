// MIP framing against the verified golden vectors of docs/mip-protocol.md §8.2 and the real capture
// ../shared/data/microstrain/mip_data.bin (§5.1: 8,384 packets, 0 checksum failures, 0 bytes skipped).
#include "irbnav/drivers/gx3/mip_parser.hpp"

#include <cstdio>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "shared_capture.hpp"

#include "CppUTest/TestHarness.h"

using irbnav::drivers::gx3::MipField;
using irbnav::drivers::gx3::MipFieldIterator;
using irbnav::drivers::gx3::MipPacketView;
using irbnav::drivers::gx3::MipParser;
using Bytes = std::vector<std::uint8_t>;

namespace {

const Bytes kPing = {0x75, 0x65, 0x01, 0x02, 0x02, 0x01, 0xE0, 0xC6};                    // G1
const Bytes kPingAck = {0x75, 0x65, 0x01, 0x04, 0x04, 0xF1, 0x01, 0x00, 0xD5, 0x6A};      // G2
const Bytes kEmpty = {0x75, 0x65, 0x01, 0x00, 0xDB, 0x05};                                // G11
const Bytes kAccel = {0x75, 0x65, 0x80, 0x0E, 0x0E, 0x04, 0x3F, 0x80, 0x00, 0x00, 0x40, 0x00,
                      0x00, 0x00, 0xC0, 0x40, 0x00, 0x00, 0x79, 0xED};                    // G10
const Bytes kAhrsFormat = {0x75, 0x65, 0x0C, 0x0D, 0x0D, 0x08, 0x01, 0x03, 0x04, 0x00, 0x0A,
                           0x05, 0x00, 0x0A, 0x0E, 0x00, 0x0A, 0x41, 0x95};               // G15
const Bytes kTwoStreams = {0x75, 0x65, 0x0C, 0x0A, 0x05, 0x11, 0x01, 0x01, 0x00, 0x05,
                           0x11, 0x01, 0x02, 0x00, 0x21, 0xC3};                           // G12

struct Collected {
  std::vector<Bytes> packets;
  std::vector<std::uint8_t> sets;
  std::vector<irbnav::hal::TimeUs> times;
  void operator()(const MipPacketView& p) {
    packets.emplace_back(p.bytes.begin(), p.bytes.end());
    sets.push_back(p.descriptor_set);
    times.push_back(p.t_rx_us);
  }
};

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

Collected feedAll(MipParser& parser, const Bytes& stream, std::size_t chunk, irbnav::hal::TimeUs t0 = 0) {
  Collected c;
  for (std::size_t i = 0; i < stream.size(); i += chunk) {
    const std::size_t n = std::min(chunk, stream.size() - i);
    parser.feed(std::span<const std::uint8_t>(stream.data() + i, n), t0, c);
  }
  return c;
}

}  // namespace

TEST_GROUP(MipParser){};

TEST(MipParser, ChecksumOfTheGoldenVectors) {
  // The empty Base packet 75 65 01 00 checksums to DB 05 (DCP p. 95; mip_sdk check file).
  CHECK_EQUAL(0xDB05, irbnav::drivers::gx3::mipChecksum(std::span<const std::uint8_t>(kEmpty.data(), 4)));
  for (const Bytes& p : {kPing, kPingAck, kAccel, kAhrsFormat, kTwoStreams}) {
    const std::uint16_t sum = irbnav::drivers::gx3::mipChecksum(std::span<const std::uint8_t>(p.data(), p.size() - 2));
    CHECK_EQUAL((p[p.size() - 2] << 8) | p[p.size() - 1], sum);
  }
}

TEST(MipParser, EveryGoldenPacketIsFoundByteByByteAndInChunks) {
  const Bytes stream = concat({kPing, kPingAck, kEmpty, kAccel, kAhrsFormat, kTwoStreams});
  for (std::size_t chunk : {std::size_t{1}, std::size_t{3}, std::size_t{7}, std::size_t{64}, stream.size()}) {
    MipParser parser;
    const Collected c = feedAll(parser, stream, chunk);
    CHECK_EQUAL(6u, c.packets.size());
    CHECK(c.packets[0] == kPing);
    CHECK(c.packets[3] == kAccel);
    CHECK_EQUAL(0x80, c.sets[3]);
    CHECK_EQUAL(0u, parser.counters().bytes_skipped);
    CHECK_EQUAL(0u, parser.counters().checksum_failures);
  }
}

TEST(MipParser, RandomChunkingFromAFixedSeed) {
  Bytes stream;
  for (int i = 0; i < 200; ++i) stream = concat({stream, kAccel, kPingAck, kTwoStreams});
  std::mt19937 rng(42);
  std::uniform_int_distribution<std::size_t> len(1, 40);
  MipParser parser;
  Collected c;
  for (std::size_t i = 0; i < stream.size();) {
    const std::size_t n = std::min(len(rng), stream.size() - i);
    parser.feed(std::span<const std::uint8_t>(stream.data() + i, n), static_cast<irbnav::hal::TimeUs>(i), c);
    i += n;
  }
  CHECK_EQUAL(600u, c.packets.size());
  CHECK_EQUAL(600u, parser.counters().packets);
}

TEST(MipParser, FieldsAreWalkedByLength) {
  MipParser parser;
  const Collected c = feedAll(parser, kTwoStreams, 1);
  const Bytes& p = c.packets.at(0);
  MipFieldIterator it(std::span<const std::uint8_t>(p.data() + 4, p[3]));
  MipField f;
  CHECK(it.next(f));
  CHECK_EQUAL(0x11, f.descriptor);
  CHECK_EQUAL(3u, f.data.size());
  CHECK(it.next(f));
  CHECK_EQUAL(0x02, f.data[1]);
  CHECK(!it.next(f));
}

TEST(MipParser, ABadChecksumIsCountedAndTheNextPacketStillFound) {
  Bytes bad = kAccel;
  bad[10] ^= 0x01;
  MipParser parser;
  const Collected c = feedAll(parser, concat({bad, kPing}), 1);
  CHECK_EQUAL(1u, c.packets.size());
  CHECK(c.packets[0] == kPing);
  CHECK_EQUAL(1u, parser.counters().checksum_failures);
  CHECK_EQUAL(bad.size(), parser.counters().bytes_skipped);
}

TEST(MipParser, AGhostSyncDoesNotSwallowThePacketsBehindIt) {
  // §5.3: "75 65" then a valid AHRS-format command then a valid accel packet. The ghost header reads as
  // set 0x75, length 0x65 = 101: nothing can come out before 107 bytes; after 120 bytes of zero padding
  // the ghost fails its checksum and both real packets are recovered.
  const Bytes ghost = {0x75, 0x65};
  MipParser parser;
  Collected c = feedAll(parser, concat({ghost, kAhrsFormat, kAccel}), 1);
  CHECK_EQUAL(0u, c.packets.size());  // a stream ending inside the ghost's length yields nothing yet
  const Bytes pad(120, 0x00);
  c = feedAll(parser, pad, 1);
  CHECK_EQUAL(2u, c.packets.size());
  CHECK(c.packets[0] == kAhrsFormat);
  CHECK(c.packets[1] == kAccel);
  CHECK_EQUAL(1u, parser.counters().checksum_failures);
}

TEST(MipParser, APartialPacketTimesOutAndTheRestIsRescanned) {
  // The same ghost, but no padding: after the packet timeout (34 ms at 115200) the partial ghost is
  // abandoned and the two packets inside it come out.
  const Bytes ghost = {0x75, 0x65};
  MipParser parser;
  CHECK_EQUAL(33'984, irbnav::drivers::gx3::mipPacketTimeoutUs(115200));
  Collected c = feedAll(parser, concat({ghost, kAhrsFormat, kAccel}), 4, 1'000'000);
  CHECK_EQUAL(0u, c.packets.size());
  parser.checkTimeout(1'000'000 + 30'000, c);
  CHECK_EQUAL(0u, c.packets.size());  // not yet
  parser.checkTimeout(1'000'000 + 40'000, c);
  CHECK_EQUAL(2u, c.packets.size());
  CHECK_EQUAL(1u, parser.counters().timeouts);
  CHECK_EQUAL(1'000'000, c.times[0]);  // each packet keeps the receive time of its first byte's chunk
}

TEST(MipParser, FieldLengthsMustAddUpToThePayloadLength) {
  // Checksum right, but one field claims 3 bytes of a 4-byte payload: rejected and counted.
  Bytes p = {0x75, 0x65, 0x80, 0x04, 0x03, 0x0E, 0x00, 0x00};
  const std::uint16_t sum = irbnav::drivers::gx3::mipChecksum(std::span<const std::uint8_t>(p.data(), p.size()));
  p.push_back(static_cast<std::uint8_t>(sum >> 8));
  p.push_back(static_cast<std::uint8_t>(sum & 0xFF));
  MipParser parser;
  const Collected c = feedAll(parser, concat({p, kPing}), 1);
  CHECK_EQUAL(1u, c.packets.size());
  CHECK_EQUAL(1u, parser.counters().bad_field_lengths);
  CHECK(!irbnav::drivers::gx3::mipFieldLengthsValid(std::span<const std::uint8_t>(p.data() + 4, 4)));
}

TEST(MipParser, TheRealCaptureParsesCompletely) {
  Bytes data;
  if (!irbnav::test::readSharedCapture("microstrain/mip_data.bin", "MipParser.TheRealCaptureParsesCompletely", data)) return;
  CHECK_EQUAL(368'940u, data.size());
  MipParser parser;
  std::size_t packets = 0;
  std::size_t set80 = 0;
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::size_t> len(1, 300);
  for (std::size_t i = 0; i < data.size();) {
    const std::size_t n = std::min(len(rng), data.size() - i);
    parser.feed(std::span<const std::uint8_t>(data.data() + i, n), 0, [&](const MipPacketView& p) {
      ++packets;
      set80 += p.descriptor_set == 0x80 ? 1 : 0;
    });
    i += n;
  }
  CHECK_EQUAL(8'384u, packets);
  CHECK_EQUAL(7'157u, set80);
  CHECK_EQUAL(0u, parser.counters().checksum_failures);
  CHECK_EQUAL(0u, parser.counters().bytes_skipped);
}

// The checksum's eight-bytes-at-once path against the definition (a += x, b += a, modulo 256), over every
// length up to 600 and long inputs that cross its 4,096-byte reduction.
TEST(MipParser, TheChecksumIsTheDefinitionAtEveryLength) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  Bytes data(20'000);
  for (std::uint8_t& b : data) b = static_cast<std::uint8_t>(byte(rng));
  const auto reference = [&](std::size_t off, std::size_t n) {
    std::uint8_t a = 0, b = 0;
    for (std::size_t i = off; i < off + n; ++i) {
      a = static_cast<std::uint8_t>(a + data[i]);
      b = static_cast<std::uint8_t>(b + a);
    }
    return static_cast<std::uint16_t>((a << 8) | b);
  };
  for (std::size_t n = 0; n <= 600; ++n) {
    const std::size_t off = n % 7;  // unaligned starts too
    CHECK_EQUAL(reference(off, n), irbnav::drivers::gx3::mipChecksum(std::span<const std::uint8_t>(data.data() + off, n)));
  }
  for (const std::size_t n : {4095u, 4096u, 4097u, 8200u, 19'990u}) {
    CHECK_EQUAL(reference(3, n), irbnav::drivers::gx3::mipChecksum(std::span<const std::uint8_t>(data.data() + 3, n)));
  }
  Bytes all_ff(9000, 0xFF);  // the largest sums
  std::uint8_t a = 0, b = 0;
  for (std::uint8_t x : all_ff) {
    a = static_cast<std::uint8_t>(a + x);
    b = static_cast<std::uint8_t>(b + a);
  }
  CHECK_EQUAL(static_cast<std::uint16_t>((a << 8) | b), irbnav::drivers::gx3::mipChecksum(all_ff));
}

// Packets found whole in a chunk are validated in place, the others through the buffer: every chunking of a
// hostile stream (junk, lone 0x75s, ghost syncs, a bad checksum, bad field lengths, a packet cut at the end)
// gives the same packets and the same counters as feeding it byte by byte.
TEST(MipParser, EveryChunkingGivesThePacketsAndCountersOfTheByteByByteMachine) {
  Bytes bad_sum = kAccel;
  bad_sum[9] ^= 0x10;
  Bytes bad_fields = {0x75, 0x65, 0x80, 0x04, 0x03, 0x0E, 0x00, 0x00};
  const std::uint16_t s = irbnav::drivers::gx3::mipChecksum(std::span<const std::uint8_t>(bad_fields.data(), 8));
  bad_fields.push_back(static_cast<std::uint8_t>(s >> 8));
  bad_fields.push_back(static_cast<std::uint8_t>(s & 0xFF));
  const Bytes junk = {0x00, 0x75, 0x75, 0x13, 0x75, 0x65};  // a lone sync, a double one, a ghost pair
  Bytes stream;
  std::mt19937 rng(5);
  for (int round = 0; round < 40; ++round) {
    for (const Bytes* p : std::initializer_list<const Bytes*>{&kAccel, &junk, &kPing, &bad_sum, &kTwoStreams,
                                                              &bad_fields, &kAhrsFormat, &kEmpty}) {
      if (rng() % 3 != 0) stream = concat({stream, *p});
    }
    if (round % 9 == 4) stream.insert(stream.end(), 130, 0x00);  // lets a ghost's claimed length run out
  }
  stream = concat({stream, Bytes(kAccel.begin(), kAccel.end() - 3)});  // cut at the end
  const auto run = [&](std::size_t chunk) {
    MipParser parser(irbnav::drivers::gx3::mipPacketTimeoutUs(115200) * 1000);  // no timeout in this test
    const Collected c = feedAll(parser, stream, chunk);
    return std::make_pair(c.packets, parser.counters());
  };
  const auto [want, want_n] = run(1);
  CHECK(want.size() > 100);
  CHECK(want_n.checksum_failures > 10 && want_n.bad_field_lengths > 10 && want_n.resyncs > 20);
  for (const std::size_t chunk : {2u, 3u, 5u, 7u, 13u, 44u, 64u, 256u, 4096u, 100'000u}) {
    const auto [got, got_n] = run(chunk);
    CHECK_TEXT(got == want, ("packets differ at chunk " + std::to_string(chunk)).c_str());
    CHECK_EQUAL(want_n.packets, got_n.packets);
    CHECK_EQUAL(want_n.checksum_failures, got_n.checksum_failures);
    CHECK_EQUAL(want_n.bad_field_lengths, got_n.bad_field_lengths);
    CHECK_EQUAL(want_n.resyncs, got_n.resyncs);
    CHECK_EQUAL(want_n.bytes_skipped, got_n.bytes_skipped);
    CHECK_EQUAL(want_n.timeouts, got_n.timeouts);
  }
}
