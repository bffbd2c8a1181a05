#pragma once
/// @file
/// The IMU history: a fixed-capacity ring of compact sample records, oldest first, from which the
/// navigator rewinds and replays (docs/navigator.md, "History").
///
/// Records store values in the core's scalar S. The navigator integrates *every* sample from its record,
/// live or replayed, so the double→S conversion happens exactly once either way and a replay is
/// bit-identical to the live run. Capacity-erased base (algorithms take SampleHistoryBase<S>&) and a sized
/// SampleHistory<S, N> chosen at the composition root (the ETL/mip_sdk pattern).
/// Sizing: N ≥ rate × (2 × fix interval + largest latency + margin); see NavigatorConfig::horizon_us.
/// Appending to a full ring overwrites the oldest record (counted). Never allocates; single-threaded.

#include <array>
#include <cstddef>
#include <cstdint>

#include "irbnav/core/fixed_storage.hpp"
#include "irbnav/core/timed_ring.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

template <typename S>
struct ImuRecord {
  hal::TimeUs t_meas_us = hal::kTimeUnknownUs;
  std::int32_t dt_us = 0;  ///< Increments only.
  hal::ImuKind kind = hal::ImuKind::kRate;
  std::uint16_t flags = 0;
  std::array<S, 3> gyro{};   ///< ω_b rad/s (rate) or Δθ_b rad (increment).
  std::array<S, 3> accel{};  ///< f_b m/s² (rate) or Δv_b m/s (increment).

  static ImuRecord fromSample(const hal::ImuSample& s) {
    ImuRecord r;
    r.t_meas_us = s.t_meas_us;
    r.kind = s.kind;
    r.flags = s.flags;
    r.dt_us = static_cast<std::int32_t>(s.dt_us);
    const auto& g = s.kind == hal::ImuKind::kRate ? s.omega_b_radps : s.dtheta_b_rad;
    const auto& a = s.kind == hal::ImuKind::kRate ? s.f_b_mps2 : s.dv_b_mps;
    for (std::size_t i = 0; i < 3; ++i) {
      r.gyro[i] = static_cast<S>(g[i]);
      r.accel[i] = static_cast<S>(a[i]);
    }
    return r;
  }

  /// Back to a hal sample (exact: every S value is a double). t_rx_us is not kept.
  hal::ImuSample toSample() const {
    hal::ImuSample s;
    s.t_meas_us = t_meas_us;
    s.kind = kind;
    s.flags = flags;
    s.dt_us = dt_us;
    auto& g = kind == hal::ImuKind::kRate ? s.omega_b_radps : s.dtheta_b_rad;
    auto& a = kind == hal::ImuKind::kRate ? s.f_b_mps2 : s.dv_b_mps;
    for (std::size_t i = 0; i < 3; ++i) {
      g[i] = static_cast<double>(gyro[i]);
      a[i] = static_cast<double>(accel[i]);
    }
    return s;
  }
};

/// The capacity-erased history of IMU records (see timed_ring.hpp).
template <typename S>
using SampleHistoryBase = TimedRingBase<ImuRecord<S>>;

template <typename S, std::size_t N>
class SampleHistory final : private FixedStorage<ImuRecord<S>, N>, public TimedRingBase<ImuRecord<S>> {
  static_assert(N >= 16, "a history shorter than 16 samples cannot hold a fix window");

 public:
  SampleHistory() : FixedStorage<ImuRecord<S>, N>(), TimedRingBase<ImuRecord<S>>(this->storage.data(), N) {}
  static constexpr std::size_t kBytes = sizeof(ImuRecord<S>) * N;  ///< Storage of the ring.
};

/// Ring capacity for a rate, fix interval, largest latency and margin (docs/navigator.md):
/// rate × (2 × interval + latency + margin), rounded up.
constexpr std::size_t historyCapacityFor(double rate_hz, double interval_s, double latency_s, double margin_s) {
  const double n = rate_hz * (2.0 * interval_s + latency_s + margin_s);
  const auto whole = static_cast<std::size_t>(n);
  return static_cast<double>(whole) < n ? whole + 1 : whole;
}

}  // namespace irbnav::core
