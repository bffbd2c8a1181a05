// The fix datagram's codec (fix_datagram.hpp has the layout).
#include "irbnav/drivers/fixlink/fix_datagram.hpp"

#include "irbnav/drivers/fixlink/little_endian.hpp"

#include <cmath>
#include <cstring>

namespace irbnav::drivers::fixlink {

namespace {

constexpr std::uint8_t kMagic[4] = {'I', 'R', 'B', 'F'};

}  // namespace

const char* datagramVerdictName(DatagramVerdict v) {
  switch (v) {
    case DatagramVerdict::kOk: return "ok";
    case DatagramVerdict::kBadLength: return "bad-length";
    case DatagramVerdict::kBadMagic: return "bad-magic";
    case DatagramVerdict::kBadVersion: return "bad-version";
    case DatagramVerdict::kBadFlags: return "bad-flags";
    case DatagramVerdict::kBadTag: return "bad-tag";
    case DatagramVerdict::kBadValue: return "bad-value";
  }
  return "unknown";
}

void encodeFixDatagram(const FixDatagram& fix, const hal::MessageAuthenticator& auth,
                       std::span<std::uint8_t, kFixDatagramBytes> out) {
  std::uint8_t* p = out.data();
  std::memcpy(p, kMagic, 4);
  p[4] = kFixDatagramVersion;
  p[5] = fix.has_attitude ? kFixFlagAttitude : 0;
  p[6] = 0;
  p[7] = 0;
  putU64(p + 8, fix.sequence);
  putU64(p + 16, static_cast<std::uint64_t>(fix.t_capture_us));
  putU64(p + 24, static_cast<std::uint64_t>(fix.t_send_us));
  for (int i = 0; i < 3; ++i) putF64(p + 32 + 8 * i, fix.p_n_m[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 4; ++i) putF32(p + 56 + 4 * i, fix.q_nb[static_cast<std::size_t>(i)]);
  putF32(p + 72, fix.sigma_pos_m);
  putF32(p + 76, fix.sigma_att_rad);
  auth.sign(out.first<kFixDatagramSignedBytes>(), out.last<hal::MessageAuthenticator::kTagBytes>());
}

DatagramVerdict decodeFixDatagram(std::span<const std::uint8_t> bytes, const hal::MessageAuthenticator& auth,
                                  FixDatagram& out) {
  if (bytes.size() != kFixDatagramBytes) return DatagramVerdict::kBadLength;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kMagic, 4) != 0) return DatagramVerdict::kBadMagic;
  if (p[4] != kFixDatagramVersion) return DatagramVerdict::kBadVersion;
  if ((p[5] & ~kFixFlagAttitude) != 0 || p[6] != 0 || p[7] != 0) return DatagramVerdict::kBadFlags;
  const auto fixed = bytes.first<kFixDatagramBytes>();
  if (!auth.verify(fixed.first<kFixDatagramSignedBytes>(), fixed.last<hal::MessageAuthenticator::kTagBytes>())) {
    return DatagramVerdict::kBadTag;
  }
  FixDatagram f;
  f.sequence = getU64(p + 8);
  f.t_capture_us = static_cast<hal::TimeUs>(getU64(p + 16));
  f.t_send_us = static_cast<hal::TimeUs>(getU64(p + 24));
  f.has_attitude = (p[5] & kFixFlagAttitude) != 0;
  bool finite = true;
  for (int i = 0; i < 3; ++i) {
    f.p_n_m[static_cast<std::size_t>(i)] = getF64(p + 32 + 8 * i);
    finite = finite && std::isfinite(f.p_n_m[static_cast<std::size_t>(i)]);
  }
  for (int i = 0; i < 4; ++i) {
    f.q_nb[static_cast<std::size_t>(i)] = getF32(p + 56 + 4 * i);
    finite = finite && (!f.has_attitude || std::isfinite(f.q_nb[static_cast<std::size_t>(i)]));
  }
  f.sigma_pos_m = getF32(p + 72);
  f.sigma_att_rad = getF32(p + 76);
  // isfinite before the comparison: an ordered comparison with a NaN raises FE_INVALID.
  const auto sigma_ok = [](float x) { return std::isfinite(x) && x >= 0.0f; };
  if (!finite || !sigma_ok(f.sigma_pos_m) || !sigma_ok(f.sigma_att_rad) || f.t_capture_us > f.t_send_us) {
    return DatagramVerdict::kBadValue;
  }
  out = f;
  return DatagramVerdict::kOk;
}

}  // namespace irbnav::drivers::fixlink
