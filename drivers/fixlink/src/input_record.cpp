// The input records' codec (input_record.hpp has the layout).
#include "irbnav/drivers/fixlink/input_record.hpp"

#include <cstring>

#include "irbnav/drivers/fixlink/little_endian.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::drivers::fixlink {

namespace {

constexpr std::uint8_t kImuMagic[4] = {'I', 'R', 'B', 'I'};
constexpr std::uint8_t kFixMagic[4] = {'I', 'R', 'B', 'F'};

void putTriple(std::uint8_t* p, const std::array<double, 3>& v) {
  for (std::size_t i = 0; i < 3; ++i) putF64(p + 8 * i, v[i]);
}
std::array<double, 3> getTriple(const std::uint8_t* p) {
  return {getF64(p), getF64(p + 8), getF64(p + 16)};
}

}  // namespace

void encodeImuRecord(const hal::ImuSample& s, std::span<std::uint8_t, kImuRecordBytes> out) {
  std::uint8_t* p = out.data();
  std::memcpy(p, kImuMagic, 4);
  p[4] = 1;
  const bool rate = s.kind == hal::ImuKind::kRate;
  p[5] = rate ? 0 : 1;
  p[6] = static_cast<std::uint8_t>(s.flags);
  p[7] = static_cast<std::uint8_t>(s.flags >> 8);
  putU64(p + 8, static_cast<std::uint64_t>(s.t_meas_us));
  putU64(p + 16, static_cast<std::uint64_t>(s.t_rx_us));
  putTriple(p + 24, rate ? s.f_b_mps2 : s.dv_b_mps);
  putTriple(p + 48, rate ? s.omega_b_radps : s.dtheta_b_rad);
  putU64(p + 72, static_cast<std::uint64_t>(rate ? 0 : s.dt_us));
}

bool decodeImuRecord(std::span<const std::uint8_t> bytes, hal::ImuSample& out) {
  if (bytes.size() != kImuRecordBytes) return false;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kImuMagic, 4) != 0 || p[4] != 1 || p[5] > 1) return false;
  hal::ImuSample s;
  const bool rate = p[5] == 0;
  s.kind = rate ? hal::ImuKind::kRate : hal::ImuKind::kIncrement;
  s.flags = static_cast<std::uint16_t>(p[6] | (p[7] << 8));
  s.t_meas_us = static_cast<hal::TimeUs>(getU64(p + 8));
  s.t_rx_us = static_cast<hal::TimeUs>(getU64(p + 16));
  (rate ? s.f_b_mps2 : s.dv_b_mps) = getTriple(p + 24);
  (rate ? s.omega_b_radps : s.dtheta_b_rad) = getTriple(p + 48);
  s.dt_us = rate ? 0 : static_cast<hal::DurationUs>(getU64(p + 72));
  // Only what a navigator could have taken: a timed, finite sample within any IMU's range.
  if (hal::checkImuSample(s, hal::withMargin(hal::kAnyImuRange, hal::kDefaultRangeMargin)) != hal::ImuCheck::kPlausible) {
    return false;
  }
  out = s;
  return true;
}

void encodeFixRecord(const hal::AbsoluteFix& f, std::span<std::uint8_t, kFixRecordBytes> out) {
  std::uint8_t* p = out.data();
  std::memcpy(p, kFixMagic, 4);
  p[4] = 1;
  p[5] = f.has_attitude ? 1 : 0;
  p[6] = p[7] = 0;
  putU64(p + 8, static_cast<std::uint64_t>(f.t_meas_us));
  putU64(p + 16, static_cast<std::uint64_t>(f.t_rx_us));
  putTriple(p + 24, f.p_n_m);
  for (std::size_t i = 0; i < 4; ++i) putF64(p + 48 + 8 * i, f.q_nb[i]);
  putF64(p + 80, f.sigma_pos_m);
  putF64(p + 88, f.sigma_att_rad);
  putU32(p + 96, f.sequence);
  putU32(p + 100, 0);
}

bool decodeFixRecord(std::span<const std::uint8_t> bytes, hal::AbsoluteFix& out) {
  if (bytes.size() != kFixRecordBytes) return false;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kFixMagic, 4) != 0 || p[4] != 1 || p[5] > 1 || p[6] != 0 || p[7] != 0 || getU32(p + 100) != 0) {
    return false;
  }
  hal::AbsoluteFix f;
  f.has_attitude = p[5] == 1;
  f.t_meas_us = static_cast<hal::TimeUs>(getU64(p + 8));
  f.t_rx_us = static_cast<hal::TimeUs>(getU64(p + 16));
  f.p_n_m = getTriple(p + 24);
  for (std::size_t i = 0; i < 4; ++i) f.q_nb[i] = getF64(p + 48 + 8 * i);
  f.sigma_pos_m = getF64(p + 80);
  f.sigma_att_rad = getF64(p + 88);
  f.sequence = getU32(p + 96);
  if (hal::checkFix(f, hal::FixLimits{}) != hal::FixCheck::kPlausible) return false;  // the fix link's own limits
  out = f;
  return true;
}

}  // namespace irbnav::drivers::fixlink
