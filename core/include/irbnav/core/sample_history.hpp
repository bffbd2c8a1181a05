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

template <typename S>
class SampleHistoryBase {
 public:
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }
  /// i = 0 is the oldest record. Precondition: i < size().
  const ImuRecord<S>& at(std::size_t i) const { return storage_[(head_ + i) % capacity_]; }
  const ImuRecord<S>& newest() const { return at(size_ - 1); }
  hal::TimeUs oldestTimeUs() const { return empty() ? hal::kTimeUnknownUs : at(0).t_meas_us; }
  hal::TimeUs newestTimeUs() const { return empty() ? hal::kTimeUnknownUs : newest().t_meas_us; }

  /// Appends (times must increase; the caller checks). Overwrites the oldest record when full.
  void push(const ImuRecord<S>& r) {
    if (size_ == capacity_) {
      storage_[head_] = r;
      head_ = (head_ + 1) % capacity_;
      ++overwritten_;
      return;
    }
    storage_[(head_ + size_) % capacity_] = r;
    ++size_;
  }

  /// Index of the first record with t_meas_us > t (size() if none). Binary search.
  std::size_t upperBound(hal::TimeUs t) const {
    std::size_t lo = 0;
    std::size_t hi = size_;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (at(mid).t_meas_us <= t) lo = mid + 1; else hi = mid;
    }
    return lo;
  }

  std::uint64_t overwritten() const { return overwritten_; }
  void clear() { head_ = size_ = 0; }

 protected:
  SampleHistoryBase(ImuRecord<S>* storage, std::size_t capacity) : storage_(storage), capacity_(capacity) {}
  ~SampleHistoryBase() = default;
  SampleHistoryBase(const SampleHistoryBase&) = delete;
  SampleHistoryBase& operator=(const SampleHistoryBase&) = delete;

 private:
  ImuRecord<S>* storage_;
  std::size_t capacity_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t overwritten_ = 0;
};

template <typename S, std::size_t N>
class SampleHistory final : private FixedStorage<ImuRecord<S>, N>, public SampleHistoryBase<S> {
  static_assert(N >= 16, "a history shorter than 16 samples cannot hold a fix window");

 public:
  SampleHistory() : FixedStorage<ImuRecord<S>, N>(), SampleHistoryBase<S>(this->storage.data(), N) {}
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
