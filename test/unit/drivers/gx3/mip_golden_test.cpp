// Every verified golden vector of docs/mip-protocol.md §8.2 (G1-G38, the errata's corrected packets
// and the constructed vectors) must frame as exactly one packet with no checksum failure, and the receive path
// must accept or reject each as docs/mip-protocol.md says (G34-G36 carry the DCP's NaN, erratum E2).
#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"

#include <string>

#include "mip_test_util.hpp"

#include "CppUTest/TestHarness.h"

namespace gx3 = irbnav::drivers::gx3;
using irbnav::test::Bytes;
using irbnav::test::hex;

namespace {

struct Golden {
  const char* name;
  const char* hex;
  bool rejected;  // accepted by the framing but rejected by decode (non-finite)
};

// The 12-byte payload of G34/G35 (three floats, the third a NaN pattern: E2).
const char* kNanPayload = "3E 7A 63 A0 BB 8E 3B 29 7F E5 BF 7F";

const Golden kGolden[] = {
    {"G1", "75 65 01 02 02 01 E0 C6", false},
    {"G2", "75 65 01 04 04 F1 01 00 D5 6A", false},
    {"G3", "75 65 01 02 02 02 E1 C7", false},
    {"G3 ack", "75 65 01 04 04 F1 02 00 D6 6C", false},
    {"G4", "75 65 01 02 02 06 E5 CB", false},
    {"G4 ack", "75 65 01 04 04 F1 06 00 DA 74", false},
    {"G5", "75 65 01 02 02 03 E2 C8", false},
    {"G6", "75 65 01 02 02 04 E3 C9", false},
    {"G7", "75 65 01 02 02 05 E4 CA", false},
    {"G7 reply", "75 65 01 0A 04 F1 05 00 06 83 00 00 00 00 68 7D", false},
    {"G8", "75 65 01 02 02 7E 5D 43", false},
    {"G8 ack", "75 65 01 04 04 F1 7E 00 52 64", false},
    {"G9", "75 65 01 0C 08 09 01 01 00 01 C2 00 04 09 03 01 CE 80", false},
    {"G10", "75 65 80 0E 0E 04 3F 80 00 00 40 00 00 00 C0 40 00 00 79 ED", false},
    {"G11", "75 65 01 00 DB 05", false},
    {"G12", "75 65 0C 0A 05 11 01 01 00 05 11 01 02 00 21 C3", false},
    {"G12 reply", "75 65 0C 08 04 F1 11 00 04 F1 11 00 FA B5", false},
    {"G13", "75 65 0C 0A 05 11 01 01 01 05 11 01 02 01 23 CA", false},
    {"G14 a", "75 65 0C 05 05 11 01 01 01 04 1A", false},
    {"G14 b", "75 65 0C 05 05 11 01 01 00 03 19", false},
    {"G14 c", "75 65 0C 05 05 11 01 02 01 05 1C", false},
    {"G14 d", "75 65 0C 05 05 11 01 02 00 04 1B", false},
    {"G14 ack", "75 65 0C 04 04 F1 11 00 F0 CC", false},
    {"G15", "75 65 0C 0D 0D 08 01 03 04 00 0A 05 00 0A 0E 00 0A 41 95", false},
    {"G15 ack", "75 65 0C 04 04 F1 08 00 E7 BA", false},
    {"G16", "75 65 0C 0A 0A 08 01 02 04 00 0A 05 00 0A 22 A0", false},
    {"G17", "75 65 0C 04 04 08 02 00 F8 F3", false},
    {"G18", "75 65 0C 0A 0A 09 01 02 04 00 04 06 00 04 18 8E", false},
    {"G18 ack", "75 65 0C 04 04 F1 09 00 E8 BC", false},
    {"G19", "75 65 0C 0A 0A 09 01 02 03 00 04 05 00 04 16 85", false},
    {"G20", "75 65 0C 03 03 09 02 F7 F6", false},
    {"G21", "75 65 0C 08 04 08 03 00 04 09 03 00 0D 2E", false},
    {"G21 reply (E3)", "75 65 0C 08 04 F1 08 00 04 F1 09 00 E9 6F", false},
    {"G22 a", "75 65 0C 04 04 01 00 00 EF DA", false},
    {"G22 b", "75 65 0C 0A 0A 01 00 02 02 00 00 01 00 00 00 0F", false},
    {"G22 ack", "75 65 0C 04 04 F1 01 00 E0 AC", false},
    {"G23 a", "75 65 0C 04 04 02 00 00 F0 DD", false},
    {"G23 b", "75 65 0C 0A 0A 02 00 02 03 00 00 04 00 00 05 27", false},
    {"G23 ack", "75 65 0C 04 04 F1 02 00 E1 AE", false},
    {"G24", "75 65 0C 02 02 06 F0 F7", false},
    {"G24 reply", "75 65 0C 08 04 F1 06 00 04 83 03 E8 5B F5", false},
    {"G25", "75 65 0C 02 02 07 F1 F8", false},
    {"G25 reply", "75 65 0C 08 04 F1 07 00 04 84 00 04 76 14", false},
    {"G26", "75 65 0C 03 03 30 03 1F 45", false},
    {"G26 ack", "75 65 0C 04 04 F1 30 00 0F 0A", false},
    {"G27", "75 65 0C 07 07 40 01 00 01 C2 00 F8 DA", false},
    {"G27 ack", "75 65 0C 04 04 F1 40 00 1F 2A", false},
    {"G28", "75 65 7F 04 04 10 01 02 74 BD", false},
    {"G28 ack", "75 65 7F 04 04 F1 10 00 62 7C", false},
    {"G29", "75 65 0C 05 05 64 18 51 01 BE 4B", false},
    {"G30", "75 65 0C 04 04 34 01 00 23 75", false},
    {"G30 ack", "75 65 0C 04 04 F1 34 00 13 12", false},
    {"G31", "75 65 0C 10 10 35 01 00 0A 00 03 0E 11 00 0A 00 0A 01 00 00 7D B7", false},
    {"G31 ack", "75 65 0C 04 04 F1 35 00 14 14", false},
    {"G32", "75 65 0C 08 08 36 01 01 00 00 00 00 2E 58", false},
    {"G32 ack", "75 65 0C 04 04 F1 36 00 15 16", false},
    {"G33", "75 65 0C 04 04 39 27 10 5E E0", false},
    {"G34", "75 65 80 0E 0E 04 3E 7A 63 A0 BB 8E 3B 29 7F E5 BF 7F 84 EE", true},
    {"G35", "75 65 80 0E 0E 06 3E 7A 63 A0 BB 8E 3B 29 7F E5 BF 7F 86 08", true},
    {"G37", "75 65 0C 14 0A 08 00 02 03 00 0A 04 00 0A 0A 09 00 02 04 00 04 06 00 04 50 98", false},
    {"G38", "75 65 80 30 0A D5 00 00 00 41 D8 BA E0 40 0A D6 00 00 00 00 00 7A 12 00 0E 04 3C 8E AF 72 BB DA 68 18"
            " BF 7C 52 E8 0E 05 BB 46 9C CF 39 A3 4C 8B BB 8B E1 2F D7 71",
     false},
    {"E4 AHRS", "75 65 0C 0D 04 F1 08 00 09 80 02 03 00 0A 04 00 0A 96 06", false},
    {"E4 GPS", "75 65 0C 0D 04 F1 09 00 09 81 02 03 00 04 05 00 04 8D FE", false},
    {"timestamp + accel", "75 65 80 14 06 0E 00 00 F4 24 0E 04 00 00 00 00 00 00 00 00 BF 80 00 00 EB 01", false},
    {"GPS correlation + beaconed",
     "75 65 80 19 0E 12 41 15 18 01 00 00 00 00 07 08 00 07 0B 0F 01 00 00 00 0C 1D CD 65 00 8E 3C", false},
    {"GPS LLH",
     "75 65 81 2C 2C 03 40 47 C0 00 00 00 00 00 C0 5E 90 00 00 00 00 00 40 59 20 00 00 00 00 00 40 5E 10 00 00 00"
     " 00 00 40 20 00 00 40 80 00 00 00 1F 51 A1",
     false},
    {"NACK", "75 65 0C 04 04 F1 55 01 35 55", false},
};

void checkOne(const std::string& name, const Bytes& b, bool rejected) {
  struct Count final : gx3::Gx3Listener {
    std::size_t n = 0;
    void onPacket(const gx3::MipPacketView&) override { ++n; }
  } c;
  gx3::Gx3StreamDecoder d;
  d.feed(b, 0, c);
  d.finish(c);
  CHECK_EQUAL_TEXT(1u, c.n, name.c_str());
  CHECK_EQUAL_TEXT(0u, d.framing().checksum_failures, name.c_str());
  CHECK_EQUAL_TEXT(0u, d.framing().bytes_skipped, name.c_str());
  const auto& k = d.counters();
  const std::uint64_t bad = k.malformed + k.non_finite + k.out_of_range;
  CHECK_EQUAL_TEXT(rejected ? 1u : 0u, bad, name.c_str());
  if (rejected) CHECK_EQUAL_TEXT(1u, k.non_finite, name.c_str());
}

}  // namespace

TEST_GROUP(MipGolden){};

TEST(MipGolden, EveryVectorOfSection8FramesAndDecodesAsTheDocSays) {
  for (const Golden& g : kGolden) checkOne(g.name, hex(g.hex), g.rejected);
  // G36: gyro + mag, each with G34's payload, one packet (p. 12).
  const Bytes g36 = irbnav::test::concat({hex("75 65 80 1C 0E 05"), hex(kNanPayload), hex("0E 06"), hex(kNanPayload),
                                          hex("B1 1E")});
  checkOne("G36", g36, true);
}

TEST(MipGolden, TheDcpsPrintedMistakesAreRejected) {
  // E1: the p. 14 table's checksum 0x92C0 for the accel packet; E3: the p. 19 reply checksum 0x0F0A;
  // E4: the format read-backs as printed (field length 0x0A, 9 bytes carried).
  const char* wrong[] = {"75 65 80 0E 0E 04 3E 7A 63 A0 BB 8E 3B 29 7F E5 BF 7F 92 C0",
                         "75 65 0C 08 04 F1 08 00 04 F1 09 00 0F 0A"};
  for (const char* w : wrong) {
    gx3::Gx3StreamDecoder d;
    struct None final : gx3::Gx3Listener {} n;
    d.feed(hex(w), 0, n);
    d.finish(n);
    CHECK_EQUAL(0u, d.framing().packets);
    CHECK(d.framing().checksum_failures >= 1u);
  }
}
