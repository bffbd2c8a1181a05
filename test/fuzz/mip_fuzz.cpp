// libFuzzer target for the GX3-35 framing and decode layers (docs/gx3-35.md). Built by the host-fuzz preset
// (clang, -fsanitize=fuzzer,address,undefined) and run by ctest for a fixed number of runs from a fixed seed.
//
// Input layout: byte 0 selects the mode and the chunking; the rest is the stream.
//   bit 0 set: "repair" mode: every header found (75 65 set len) gets its checksum fixed in place before
//              feeding, so the fuzzer reaches the decoders behind the Fletcher check;
//   bits 1-6:  the largest chunk (1..64) the stream is fed in; receive times advance by 1 ms a chunk and
//              every 16th chunk jumps by 50 ms, so the packet timeout path is exercised.
// Invariants checked (abort = a finding): every delivered packet has a valid checksum and field lengths
// that add up; the parser never buffers more than 261 bytes; after finish() every input byte is in a delivered
// packet or counted as skipped; no sample carries a NaN.
#include <cstdint>
#include <cstdlib>
#include <algorithm>
#include <vector>

#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"

namespace gx3 = irbnav::drivers::gx3;

namespace {

struct Checker final : gx3::Gx3Listener {
  std::uint64_t delivered = 0;
  std::uint64_t packet_bytes = 0;
  void onPacket(const gx3::MipPacketView& p) override {
    ++delivered;
    packet_bytes += p.bytes.size();
    if (p.bytes.size() != 6u + p.payload.size() || p.bytes.size() > gx3::kMipMaxPacketSize) std::abort();
    const std::uint16_t sum = gx3::mipChecksum(p.bytes.first(p.bytes.size() - 2));
    if (sum != ((p.bytes[p.bytes.size() - 2] << 8) | p.bytes[p.bytes.size() - 1])) std::abort();
    if (!gx3::mipFieldLengthsValid(p.payload)) std::abort();
    // The decoders must accept or reject, never read outside the view (ASan) or emit non-finite values.
  }
  void onImu(const irbnav::hal::ImuSample& s) override {
    for (int i = 0; i < 3; ++i) {
      if (!(s.f_b_mps2[i] == s.f_b_mps2[i]) || !(s.dv_b_mps[i] == s.dv_b_mps[i])) std::abort();
    }
  }
};

void repairChecksums(std::vector<std::uint8_t>& s) {
  for (std::size_t i = 0; i + 4 <= s.size(); ++i) {
    if (s[i] != gx3::kMipSync1 || s[i + 1] != gx3::kMipSync2) continue;
    const std::size_t end = i + 4 + s[i + 3];
    if (end + 2 > s.size()) return;
    const std::uint16_t sum = gx3::mipChecksum(std::span<const std::uint8_t>(s.data() + i, end - i));
    s[end] = static_cast<std::uint8_t>(sum >> 8);
    s[end + 1] = static_cast<std::uint8_t>(sum & 0xFF);
    i = end + 1;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t mode = data[0];
  std::vector<std::uint8_t> stream(data + 1, data + size);
  if (mode & 1) repairChecksums(stream);
  const std::size_t max_chunk = 1 + ((mode >> 1) & 63);

  gx3::Gx3StreamDecoder decoder;
  Checker checker;
  irbnav::hal::TimeUs t_us = 0;
  std::size_t chunks = 0;
  for (std::size_t i = 0; i < stream.size();) {
    const std::size_t n = std::min(max_chunk, stream.size() - i);
    decoder.feed(std::span<const std::uint8_t>(stream.data() + i, n), t_us, checker);
    i += n;
    t_us += (++chunks % 16 == 0) ? 50'000 : 1'000;
    if (decoder.buffered() > gx3::kMipMaxPacketSize) std::abort();
  }
  decoder.finish(checker);
  if (decoder.buffered() != 0) std::abort();
  const gx3::MipParserCounters& c = decoder.framing();
  if (c.packets != checker.delivered) std::abort();
  // Every byte ends up in exactly one valid packet or is counted as skipped: nothing is lost silently.
  if (checker.packet_bytes + c.bytes_skipped != stream.size()) std::abort();
  return 0;
}
