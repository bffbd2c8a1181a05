// The fix link on the target (fix_link_check.hpp). The host tests hold the same code to nettle; this runs it
// as the firmware is compiled (arm-none-eabi, the M4's byte order and word size): RFC 4231's test case 2 gives
// its MAC, and a frame signed, framed and fed byte by byte is accepted once, forged once and replayed once,
// each with its verdict.
#include "fix_link_check.hpp"

#include <array>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "irbnav/drivers/fixlink/hmac_sha256.hpp"
#include "irbnav/drivers/fixlink/serial_fix_link.hpp"

namespace irbnav::platform::cortex_m4f {

namespace {

namespace fl = irbnav::drivers::fixlink;

// RFC 4231 §4.3: key "Jefe", data "what do ya want for nothing?".
constexpr std::array<std::uint8_t, 32> kRfc4231Case2 = {
    0x5b, 0xdc, 0xc1, 0x46, 0xbf, 0x60, 0x75, 0x4e, 0x6a, 0x04, 0x24, 0x26, 0x08, 0x95, 0x75, 0xc7,
    0x5a, 0x00, 0x3f, 0x08, 0x9d, 0x27, 0x39, 0x83, 0x9d, 0xec, 0x58, 0xb9, 0x64, 0xec, 0x38, 0x43};

std::span<const std::uint8_t> bytesOf(const char* text) {
  return {reinterpret_cast<const std::uint8_t*>(text), std::strlen(text)};
}

// Signs a fix, frames it and feeds it to the link; returns how many fixes the link accepted from it.
int sendFrame(const fl::HmacSha256& auth, fl::SerialFixLink& link, std::uint64_t seq, bool forge,
              hal::TimeUs t_us) {
  fl::FixDatagram f;
  f.sequence = seq;
  f.t_capture_us = t_us;
  f.t_send_us = t_us;
  f.p_n_m = {3.0, -4.0, 0.0};
  f.sigma_pos_m = 0.3f;
  std::array<std::uint8_t, fl::kFixDatagramBytes> d{};
  fl::encodeFixDatagram(f, auth, d);
  if (forge) d[32] ^= 0x40;
  std::array<std::uint8_t, fl::kFixFrameBytes> frame{};
  const std::size_t n = fl::encodeCobsFrame(d, frame);
  int accepted = 0;
  for (std::size_t i = 0; i < n; ++i) {
    hal::AbsoluteFix fix;
    if (link.onByte(frame[i], t_us + 1000 + static_cast<hal::TimeUs>(i) * 87, fix) && fix.p_n_m[1] == -4.0) ++accepted;
  }
  return accepted;
}

}  // namespace

bool checkFixLinkOnTarget() {
  std::array<std::uint8_t, 32> mac{};
  fl::HmacSha256(bytesOf("Jefe")).mac(bytesOf("what do ya want for nothing?"), mac);
  const bool mac_ok = mac == kRfc4231Case2;

  std::array<std::uint8_t, 32> key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(7 * i + 1);
  const fl::HmacSha256 auth(key);
  fl::FixIngestConfig config;
  config.clock = fl::SenderClock::kFixed;
  fl::SerialFixLink link(auth, config);
  const hal::TimeUs t0 = 20 * hal::kUsPerS;
  const int accepted = sendFrame(auth, link, 1, false, t0) + sendFrame(auth, link, 2, true, t0 + 100'000) +
                       sendFrame(auth, link, 1, false, t0 + 200'000);
  const fl::FixIngest& in = link.ingest();
  const bool link_ok = accepted == 1 && in.count(fl::IngestVerdict::kAccepted) == 1 &&
                       in.count(fl::IngestVerdict::kBadTag) == 1 && in.count(fl::IngestVerdict::kReplayed) == 1 &&
                       link.frames().frames == 3 && link.frames().bytes == 3 * fl::kFixFrameBytes;
  const bool ok = mac_ok && link_ok;
  std::printf("%s fix link: HMAC-SHA256 of RFC 4231 case 2 %s; 3 frames of %u B on the serial link: %lu accepted, "
              "%lu bad tag, %lu replayed\n",
              ok ? "ok  " : "FAIL", mac_ok ? "matches" : "DIFFERS", static_cast<unsigned>(fl::kFixFrameBytes),
              static_cast<unsigned long>(in.count(fl::IngestVerdict::kAccepted)),
              static_cast<unsigned long>(in.count(fl::IngestVerdict::kBadTag)),
              static_cast<unsigned long>(in.count(fl::IngestVerdict::kReplayed)));
  return ok;
}

}  // namespace irbnav::platform::cortex_m4f
