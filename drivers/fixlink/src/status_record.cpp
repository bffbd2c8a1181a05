// The status record's codec (status_record.hpp has the layout).
#include "irbnav/drivers/fixlink/status_record.hpp"

#include <array>
#include <cstring>

#include "irbnav/drivers/fixlink/little_endian.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::drivers::fixlink {

namespace {

constexpr std::uint8_t kMagic[4] = {'I', 'R', 'B', 'T'};
constexpr std::size_t kCounts = 26;    ///< The u32 counts from offset 16, in the layout's order.
constexpr std::size_t kCountsV1 = 18;  ///< Version 1's.

std::uint32_t saturated(std::uint64_t v) { return v > 0xFFFFFFFFu ? 0xFFFFFFFFu : static_cast<std::uint32_t>(v); }

// The record's counts in the layout's order: one table for both directions.
template <typename R>
auto counts(R& r) {
  return std::array<decltype(&r.samples), kCounts>{
      &r.samples,        &r.uart_rx_bytes,     &r.uart_rx_lost,  &r.mip_checksum_failures, &r.mip_bytes_skipped,
      &r.fixes_accepted, &r.fixes_refused,     &r.fixes_applied, &r.ticks,                 &r.overruns,
      &r.skipped_ticks,  &r.worst_lateness_us, &r.worst_work_us, &r.worst_replay_steps,    &r.solutions_dropped,
      &r.statuses_dropped, &r.imu_silences,      &r.longest_silence_ms, &r.refused_bad_tag, &r.refused_replayed,
      &r.refused_bad_length, &r.refused_bad_format, &r.refused_implausible, &r.refused_out_of_bounds,
      &r.refused_rate_limited, &r.fix_frames_dropped};
}

}  // namespace

void encodeStatusRecord(const StatusRecord& r, std::span<std::uint8_t, kStatusRecordBytes> out) {
  std::uint8_t* p = out.data();
  std::memcpy(p, kMagic, 4);
  p[4] = 2;
  p[5] = p[6] = p[7] = 0;
  putU64(p + 8, static_cast<std::uint64_t>(r.t_mono_us));
  const auto c = counts(r);
  for (std::size_t i = 0; i < kCounts; ++i) putU32(p + 16 + 4 * i, saturated(*c[i]));
}

bool decodeStatusRecord(std::span<const std::uint8_t> bytes, StatusRecord& out) {
  const bool v2 = bytes.size() == kStatusRecordBytes;
  if (!v2 && bytes.size() != kStatusRecordV1Bytes) return false;
  const std::uint8_t* p = bytes.data();
  if (std::memcmp(p, kMagic, 4) != 0 || p[4] != (v2 ? 2 : 1) || p[5] != 0 || p[6] != 0 || p[7] != 0) return false;
  StatusRecord r;
  r.t_mono_us = static_cast<hal::TimeUs>(getU64(p + 8));
  if (!hal::isPlausibleTime(r.t_mono_us)) return false;
  const auto c = counts(r);
  for (std::size_t i = 0; i < (v2 ? kCounts : kCountsV1); ++i) *c[i] = getU32(p + 16 + 4 * i);
  out = r;
  return true;
}

}  // namespace irbnav::drivers::fixlink
