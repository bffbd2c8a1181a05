// Writes the seed corpus of irbnav_mip_fuzz into the directory given: every command the driver encodes, the
// golden replies of docs/mip-protocol.md §8.2, and AHRS and GPS packets holding every field the
// decoders know, each prefixed with a mode byte (mip_fuzz.cpp). Seeds let the fuzzer start behind the
// checksum instead of having to find one. Exit 1 if a file cannot be written.
#include <cstdio>
#include <string>
#include <vector>

#include "irbnav/drivers/gx3/mip_commands.hpp"
#include "irbnav/drivers/gx3/mip_gps_decode.hpp"

namespace gx3 = irbnav::drivers::gx3;

namespace {

gx3::MipPacket allAhrsFields() {
  gx3::MipPacketBuilder b(gx3::kDataSetAhrs);
  for (std::uint8_t d : {0x04, 0x05, 0x06, 0x07, 0x08, 0x0C, 0x10, 0x11}) {
    gx3::BeWriter& w = b.beginField(d);
    for (int i = 0; i < 3; ++i) w.f32(0.25f * static_cast<float>(i));
  }
  gx3::BeWriter& m = b.beginField(0x09);
  for (float f : {1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f}) m.f32(f);
  gx3::BeWriter& q = b.beginField(0x0A);
  for (float f : {1.0f, 0.0f, 0.0f, 0.0f}) q.f32(f);
  b.beginField(0x0E).u32(62'500);
  b.finish();
  return b.packet();
}

gx3::MipPacket timesAhrs() {
  gx3::MipPacketBuilder b(gx3::kDataSetAhrs);
  b.beginField(0x0E).u32(125'000);
  gx3::BeWriter& beacon = b.beginField(0x0F);
  beacon.u8(1);
  beacon.u32(12);
  beacon.u32(500'000'000u);
  gx3::BeWriter& corr = b.beginField(0x12);
  corr.f64(345600.25);
  corr.u16(1800);
  corr.u16(7);
  b.finish();
  return b.packet();
}

gx3::MipPacket allGpsFields() {
  gx3::MipPacketBuilder b(gx3::kDataSetGps);
  const std::size_t data_len[] = {0, 0, 0, 42, 30, 34, 18, 30, 13, 12, 26, 6};
  for (std::uint8_t d = 0x03; d <= 0x0B; ++d) {
    gx3::BeWriter& w = b.beginField(d);
    for (std::size_t i = 0; i + 2 < data_len[d]; ++i) w.u8(0);
    w.u16(0xFFFF);  // every valid flag set
  }
  b.finish();
  return b.packet();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_DIR\n", argv[0]);
    return 2;
  }
  const gx3::FormatEntry format[] = {{0x04, 10}, {0x05, 10}, {0x0E, 10}};
  const gx3::Gx3Stream both[] = {gx3::Gx3Stream::kAhrs, gx3::Gx3Stream::kGps};
  std::vector<gx3::MipPacket> packets = {
      gx3::encodePing(), gx3::encodeGetDeviceInfo(), gx3::encodeResume(),
      gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, format),
      gx3::encodeStreamControl(gx3::MipFunction::kApply, both, true), gx3::encodeUartBaud(gx3::MipFunction::kApply, 921600),
      gx3::encodeCommunicationMode(gx3::MipFunction::kApply, 1), allAhrsFields(), timesAhrs(), allGpsFields()};
  // Replies: ACK + each reply field the decoder knows, with the length its layout needs.
  const struct {
    std::uint8_t set, command, field;
    std::size_t len;
  } replies[] = {{0x01, 0x03, 0x81, 82}, {0x01, 0x04, 0x82, 8},  {0x01, 0x05, 0x83, 4},  {0x0C, 0x08, 0x80, 7},
                 {0x0C, 0x09, 0x81, 7},  {0x0C, 0x06, 0x83, 2},  {0x0C, 0x11, 0x85, 2},  {0x0C, 0x35, 0x86, 13},
                 {0x0C, 0x40, 0x87, 4},  {0x0C, 0x64, 0x90, 15}, {0x0C, 0x36, 0x93, 5},  {0x0C, 0x3B, 0x9D, 36},
                 {0x7F, 0x10, 0x90, 1},  {0x0C, 0x55, 0x00, 0}};
  for (const auto& r : replies) {
    gx3::MipPacketBuilder b(r.set);
    gx3::BeWriter& ack = b.beginField(gx3::kFieldAckNack);
    ack.u8(r.command);
    ack.u8(r.field == 0 ? 1 : 0);
    if (r.field != 0) {
      gx3::BeWriter& w = b.beginField(r.field);
      if (r.field == 0x80 || r.field == 0x81) w.u8(2);
      for (std::size_t i = (r.field == 0x80 || r.field == 0x81) ? 1 : 0; i < r.len; ++i) w.u8(0x20);
    }
    b.finish();
    packets.push_back(b.packet());
  }
  int n = 0;
  for (const gx3::MipPacket& p : packets) {
    for (std::uint8_t mode : {0x01, 0x7F, 0x00}) {  // repaired, whole chunks; repaired, 1-byte chunks; raw
      const std::string path = std::string(argv[1]) + "/seed-" + std::to_string(n++);
      std::FILE* f = std::fopen(path.c_str(), "wb");
      if (f == nullptr) {
        std::fprintf(stderr, "mip_fuzz_seeds: cannot write %s\n", path.c_str());
        return 1;
      }
      std::fputc(mode == 0x7F ? 0x01 : mode, f);
      std::fwrite(p.bytes().data(), 1, p.bytes().size(), f);
      std::fclose(f);
    }
  }
  std::printf("mip_fuzz_seeds: %d seeds in %s\n", n, argv[1]);
  return 0;
}
