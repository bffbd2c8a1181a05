#pragma once
/// @file
/// The navigation state and the IMU error corrections, in the conventions of docs/conventions.md:
/// ENU navigation frame, body = sensor frame, q_nb maps body to navigation (Hamilton).
/// Plain value types, fixed size, no allocation.

#include "irbnav/core/types.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

template <typename S>
struct NavState {
  hal::TimeUs t_us = hal::kTimeUnknownUs;  ///< When the state is valid.
  Quat<S> q_nb = Quat<S>::Identity();      ///< Attitude, body → ENU.
  Vec3<S> v_n_mps = Vec3<S>::Zero();       ///< Velocity, ENU, m/s.
  Vec3<S> p_n_m = Vec3<S>::Zero();         ///< Position, ENU, m.
};

/// Sensor errors subtracted from every sample before integration (the paper's accelerometer bias and
/// gyro drift, both constant over a fix interval, body frame).
template <typename S>
struct ImuCorrections {
  Vec3<S> accel_bias_b_mps2 = Vec3<S>::Zero();
  Vec3<S> gyro_drift_b_radps = Vec3<S>::Zero();
};

}  // namespace irbnav::core
