#pragma once
/// @file
/// An IMU sample's specific force (m/s²) and angular rate (rad/s), body frame, whatever its kind: a rate
/// sample's own values, an increment's Δv and Δθ over its dt_us (hal/imu_sample.hpp). For the detectors that
/// read the raw motion (carrying mode, steps). Never allocates.

#include "irbnav/core/types.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::core {

/// False, f and w untouched, for an increment without a positive interval.
template <typename S>
bool sampleRates(const hal::ImuSample& s, Vec3<S>& f_b_mps2, Vec3<S>& w_b_radps) {
  if (s.kind == hal::ImuKind::kIncrement) {
    if (s.dt_us <= 0) return false;
    const S inv_dt = S(1) / static_cast<S>(hal::durationToSeconds(s.dt_us));
    f_b_mps2 = toVec3<S>(s.dv_b_mps) * inv_dt;
    w_b_radps = toVec3<S>(s.dtheta_b_rad) * inv_dt;
    return true;
  }
  f_b_mps2 = toVec3<S>(s.f_b_mps2);
  w_b_radps = toVec3<S>(s.omega_b_radps);
  return true;
}

}  // namespace irbnav::core
