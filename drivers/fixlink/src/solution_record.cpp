// The solution record's codec (solution_record.hpp has the layout).
#include "irbnav/drivers/fixlink/solution_record.hpp"

#include <cmath>
#include <cstring>

#include "irbnav/drivers/fixlink/little_endian.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::drivers::fixlink {

namespace {
constexpr std::uint8_t kMagic[4] = {'I', 'R', 'B', 'S'};
}  // namespace

void encodeSolutionRecord(const SolutionRecord& r, std::span<std::uint8_t, kSolutionRecordBytes> out) {
  std::uint8_t* p = out.data();
  std::memcpy(p, kMagic, 4);
  const bool radius = r.valid && hal::isPlausibleRadius(static_cast<double>(r.r95_m));
  p[4] = 2;
  p[5] = static_cast<std::uint8_t>(r.status);
  p[6] = static_cast<std::uint8_t>((r.valid ? 1 : 0) | (r.corrected ? 2 : 0) | (r.fix_age_s >= 0.0f ? 4 : 0) |
                                   (radius ? 8 : 0));
  p[7] = 0;
  putU64(p + 8, r.seq);
  putU64(p + 16, static_cast<std::uint64_t>(r.t_mono_us));
  putU64(p + 24, static_cast<std::uint64_t>(r.t_us));
  for (int i = 0; i < 3; ++i) putF64(p + 32 + 8 * i, r.valid ? r.p_n_m[i] : 0.0);
  for (int i = 0; i < 3; ++i) putF32(p + 56 + 4 * i, r.valid ? r.v_n_mps[i] : 0.0f);
  for (int i = 0; i < 4; ++i) putF32(p + 68 + 4 * i, r.valid ? r.q_nb[i] : (i == 0 ? 1.0f : 0.0f));
  putF32(p + 84, r.fix_age_s >= 0.0f ? r.fix_age_s : -1.0f);
  putU32(p + 88, r.fixes_applied);
  putU32(p + 92, r.fixes_rejected);
  putF32(p + 96, radius ? r.r95_m : -1.0f);
}

bool decodeSolutionRecord(std::span<const std::uint8_t> bytes, SolutionRecord& out) {
  const bool v1 = bytes.size() == kSolutionRecordV1Bytes;
  if (bytes.size() != kSolutionRecordBytes && !v1) return false;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kMagic, 4) != 0 || p[4] != (v1 ? 1 : 2) || (p[6] & (v1 ? ~0x07u : ~0x0Fu)) != 0 || p[7] != 0) {
    return false;
  }
  SolutionRecord r;
  r.status = (p[5] <= 3) ? static_cast<SolutionStatus>(p[5]) : SolutionStatus::kOther;
  r.valid = (p[6] & 1u) != 0;
  r.corrected = (p[6] & 2u) != 0;
  r.seq = getU64(p + 8);
  r.t_mono_us = static_cast<hal::TimeUs>(getU64(p + 16));
  r.t_us = static_cast<hal::TimeUs>(getU64(p + 24));
  for (int i = 0; i < 3; ++i) r.p_n_m[i] = getF64(p + 32 + 8 * i);
  for (int i = 0; i < 3; ++i) r.v_n_mps[i] = getF32(p + 56 + 4 * i);
  for (int i = 0; i < 4; ++i) r.q_nb[i] = getF32(p + 68 + 4 * i);
  r.fix_age_s = (p[6] & 4u) != 0 ? getF32(p + 84) : -1.0f;
  r.fixes_applied = getU32(p + 88);
  r.fixes_rejected = getU32(p + 92);
  if ((p[6] & 8u) != 0) {
    r.r95_m = getF32(p + 96);
    if (!hal::isPlausibleRadius(static_cast<double>(r.r95_m))) return false;
  }
  // Times a clock can hold (an invalid record's IMU time may be unknown: no sample has arrived yet), and a
  // valid position finite and on the Earth: no point of its surface is 2e7 m from a local frame's origin on
  // any axis (a solution may drift beyond the fixes' working area).
  const bool t_known = r.t_us != hal::kTimeUnknownUs;
  if (!hal::isPlausibleTime(r.t_mono_us) || (t_known || r.valid ? !hal::isPlausibleTime(r.t_us) : false)) {
    return false;
  }
  for (const double x : r.p_n_m) {
    if (r.valid && (!std::isfinite(x) || std::fabs(x) > 2e7)) return false;
  }
  out = r;
  return true;
}

}  // namespace irbnav::drivers::fixlink
