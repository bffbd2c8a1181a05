// The fix link's frames on a serial line: COBS's published examples, every payload up to a datagram round
// trip, and a receiver that starts mid-frame, loses a byte or gets an overlong frame is in step again at the
// next 0x00, having counted what it dropped and never handing on a frame of a datagram's length it did not get.
#include "irbnav/drivers/fixlink/cobs_frame_decoder.hpp"

#include <vector>

#include "CppUTest/TestHarness.h"

using namespace irbnav::drivers::fixlink;

namespace {

std::vector<std::uint8_t> encode(const std::vector<std::uint8_t>& payload) {
  std::vector<std::uint8_t> out(cobsFrameBytes(payload.size()));
  out.resize(encodeCobsFrame(payload, out));
  return out;
}

// Feeds bytes; returns the frames decoded and counts the other events.
struct Fed {
  std::vector<std::vector<std::uint8_t>> frames;
  int oversize = 0, malformed = 0;
};
template <class Decoder>
Fed feed(Decoder& d, const std::vector<std::uint8_t>& bytes) {
  Fed f;
  for (const std::uint8_t b : bytes) {
    switch (d.push(b)) {
      case FrameEvent::kFrame: f.frames.emplace_back(d.frame().begin(), d.frame().end()); break;
      case FrameEvent::kOversize: ++f.oversize; break;
      case FrameEvent::kMalformed: ++f.malformed; break;
      case FrameEvent::kNone: break;
    }
  }
  return f;
}

std::vector<std::uint8_t> datagramLike(std::uint32_t seed) {
  std::vector<std::uint8_t> v(kFixDatagramBytes);
  for (std::uint8_t& x : v) {
    seed = seed * 1664525U + 1013904223U;
    x = (seed >> 29) == 0 ? 0 : static_cast<std::uint8_t>(seed >> 24);  // about one byte in eight a zero
  }
  return v;
}

}  // namespace

TEST_GROUP(CobsFrameDecoder){};

TEST(CobsFrameDecoder, EncodesThePublishedExamples) {
  // Cheshire and Baker's scheme's examples (as on the COBS literature's usual list), each closed by the 0x00.
  CHECK(encode({0x00}) == (std::vector<std::uint8_t>{0x01, 0x01, 0x00}));
  CHECK(encode({0x00, 0x00}) == (std::vector<std::uint8_t>{0x01, 0x01, 0x01, 0x00}));
  CHECK(encode({0x11, 0x22, 0x00, 0x33}) == (std::vector<std::uint8_t>{0x03, 0x11, 0x22, 0x02, 0x33, 0x00}));
  CHECK(encode({0x11, 0x22, 0x33, 0x44}) == (std::vector<std::uint8_t>{0x05, 0x11, 0x22, 0x33, 0x44, 0x00}));
  CHECK(encode({0x11, 0x00, 0x00, 0x00}) == (std::vector<std::uint8_t>{0x02, 0x11, 0x01, 0x01, 0x01, 0x00}));
  CHECK(encode({}) == (std::vector<std::uint8_t>{0x01, 0x00}));
  // 254 non-zero bytes fill one block (code 0xFF) with nothing after it; a 255th starts a second block.
  std::vector<std::uint8_t> run(254);
  for (std::size_t i = 0; i < run.size(); ++i) run[i] = static_cast<std::uint8_t>(i + 1);
  std::vector<std::uint8_t> e = encode(run);
  LONGS_EQUAL(256, e.size());
  LONGS_EQUAL(0xFF, e[0]);
  LONGS_EQUAL(0x00, e.back());
  run.push_back(0xFF);
  e = encode(run);
  LONGS_EQUAL(258, e.size());
  LONGS_EQUAL(0x02, e[255]);
  // A buffer too short is refused, not overrun.
  std::vector<std::uint8_t> small(3);
  LONGS_EQUAL(0, encodeCobsFrame(std::vector<std::uint8_t>{1, 2}, small));
  LONGS_EQUAL(98, kFixFrameBytes);
}

TEST(CobsFrameDecoder, EveryPayloadUpToADatagramsLengthRoundTripsAndNoEncodedByteIsZero) {
  CobsFrameDecoder d;
  std::size_t frames = 0;
  for (std::uint32_t seed = 0; seed < 50; ++seed) {
    for (std::size_t n = 0; n <= kMaxFrameBytes; ++n) {
      std::vector<std::uint8_t> p = datagramLike(seed);
      p.resize(n);
      if (seed == 1) p.assign(n, 0);  // all zeros
      const std::vector<std::uint8_t> e = encode(p);
      LONGS_EQUAL(cobsFrameBytes(n), e.size());
      for (std::size_t i = 0; i + 1 < e.size(); ++i) CHECK(e[i] != 0);
      const Fed f = feed(d, e);
      LONGS_EQUAL(1, f.frames.size());
      CHECK(f.frames[0] == p);
      ++frames;
    }
  }
  LONGS_EQUAL(frames, d.counters().frames);
  LONGS_EQUAL(0, d.counters().oversize + d.counters().malformed);
}

TEST(CobsFrameDecoder, AReceiverStartingAnywhereInAFrameIsInStepAtTheNextFrame) {
  const std::vector<std::uint8_t> a = datagramLike(7), b = datagramLike(8);
  const std::vector<std::uint8_t> ea = encode(a), eb = encode(b);
  for (std::size_t cut = 1; cut < ea.size(); ++cut) {
    CobsFrameDecoder d;
    std::vector<std::uint8_t> line(ea.begin() + static_cast<std::ptrdiff_t>(cut), ea.end());
    line.insert(line.end(), eb.begin(), eb.end());
    const Fed f = feed(d, line);
    CHECK(!f.frames.empty());
    CHECK(f.frames.back() == b);
    // What came of the tail is shorter than a datagram (COBS never decodes to more than its bytes less one),
    // so the datagram's length check refuses it.
    for (std::size_t i = 0; i + 1 < f.frames.size(); ++i) CHECK(f.frames[i].size() < kFixDatagramBytes);
  }
}

TEST(CobsFrameDecoder, ALostByteSpoilsOnlyItsFrameAndIsCountedOrShortened) {
  const std::vector<std::uint8_t> a = datagramLike(3), b = datagramLike(4);
  const std::vector<std::uint8_t> ea = encode(a), eb = encode(b);
  int malformed = 0;
  for (std::size_t lost = 0; lost + 1 < ea.size(); ++lost) {
    CobsFrameDecoder d;
    std::vector<std::uint8_t> line = ea;
    line.erase(line.begin() + static_cast<std::ptrdiff_t>(lost));
    line.insert(line.end(), eb.begin(), eb.end());
    const Fed f = feed(d, line);
    CHECK(f.frames.back() == b);
    for (std::size_t i = 0; i + 1 < f.frames.size(); ++i) CHECK(f.frames[i].size() < kFixDatagramBytes);
    LONGS_EQUAL(f.malformed, d.counters().malformed);
    malformed += f.malformed;
  }
  CHECK(malformed > 0);  // a lost code byte's block runs into the 0x00: malformed, not a short frame
}

TEST(CobsFrameDecoder, AnOverlongFrameIsDroppedAndCountedAndIdleZerosAreNotFrames) {
  CobsFrameDecoder d;
  std::vector<std::uint8_t> line(3, 0x00);  // idle
  const std::vector<std::uint8_t> big = encode(std::vector<std::uint8_t>(kMaxFrameBytes + 1, 0x55));
  line.insert(line.end(), big.begin(), big.end());
  line.insert(line.end(), 2, 0x00);
  const std::vector<std::uint8_t> p = datagramLike(9), e = encode(p);
  line.insert(line.end(), e.begin(), e.end());
  const Fed f = feed(d, line);
  LONGS_EQUAL(1, f.oversize);
  LONGS_EQUAL(1, d.counters().oversize);
  LONGS_EQUAL(1, f.frames.size());
  CHECK(f.frames[0] == p);
  LONGS_EQUAL(1, d.counters().frames);
  LONGS_EQUAL(line.size(), d.counters().bytes);
  LONGS_EQUAL(kFixDatagramBytes, d.frame().size());
}

TEST(CobsFrameDecoder, ALongerDecoderTakesTheSolutionStreamsRecordsTheFixLinksRefuses) {
  std::vector<std::uint8_t> record(100);
  for (std::size_t i = 0; i < record.size(); ++i) record[i] = static_cast<std::uint8_t>(i % 7 == 0 ? 0 : i);
  BasicCobsFrameDecoder<100> wide;
  const Fed got = feed(wide, encode(record));
  LONGS_EQUAL(1, got.frames.size());
  CHECK(got.frames[0] == record);
  CobsFrameDecoder fix_link;
  const Fed refused = feed(fix_link, encode(record));
  LONGS_EQUAL(0, refused.frames.size());
  LONGS_EQUAL(1, refused.oversize);
}
