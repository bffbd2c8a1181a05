#pragma once
/// @file
/// The device-attitude history for DriftMode::kDevice: a ring of (time, q) records and their
/// interpolation at a fix time (slerp between the two records around it). Sized like the IMU history
/// (docs/navigator.md); the GX3-35 sends its attitude at the IMU rate or a decimation of it.
/// Never allocates.

#include <cstddef>

#include "irbnav/core/fixed_storage.hpp"
#include "irbnav/core/timed_ring.hpp"
#include "irbnav/core/types.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

template <typename S>
struct AttitudeRecord {
  hal::TimeUs t_meas_us = hal::kTimeUnknownUs;
  Quat<S> q_nb = Quat<S>::Identity();  ///< Body → the device's reference frame.
};

template <typename S>
using AttitudeHistoryBase = TimedRingBase<AttitudeRecord<S>>;

/// The attitude at time t by slerp between the records around it; false outside the recorded span.
template <typename S>
bool interpolateAttitude(const AttitudeHistoryBase<S>& h, hal::TimeUs t_us, Quat<S>* out) {
  if (h.empty() || t_us < h.oldestTimeUs() || t_us > h.newestTimeUs()) return false;
  const std::size_t i = h.upperBound(t_us);  // first record later than t
  if (i == h.size()) {
    *out = h.newest().q_nb;  // t is the newest record's time
    return true;
  }
  const AttitudeRecord<S>& a = h.at(i - 1);
  const AttitudeRecord<S>& b = h.at(i);
  const double r = static_cast<double>(t_us - a.t_meas_us) / static_cast<double>(b.t_meas_us - a.t_meas_us);
  *out = a.q_nb.slerp(static_cast<S>(r), b.q_nb).normalized();
  return true;
}

template <typename S, std::size_t N>
class AttitudeHistory final : private FixedStorage<AttitudeRecord<S>, N>, public TimedRingBase<AttitudeRecord<S>> {
 public:
  AttitudeHistory() : FixedStorage<AttitudeRecord<S>, N>(), TimedRingBase<AttitudeRecord<S>>(this->storage.data(), N) {}
  static constexpr std::size_t kBytes = sizeof(AttitudeRecord<S>) * N;
};

}  // namespace irbnav::core
