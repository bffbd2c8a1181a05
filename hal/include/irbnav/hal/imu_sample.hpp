#pragma once
/// @file
/// ImuSample: one inertial measurement, the interchange type between drivers, sources and the core.
///
/// Frame: body frame = the sensor's own axes (docs/conventions.md). Units: SI.
/// A sample is either a *rate* sample (specific force and angular rate true at t_meas_us), or an
/// *increment* sample (velocity and angle increments integrated over (t_meas_us - dt_us, t_meas_us]).
/// Values are double: recorded and synthetic data carry more than float precision, and the double-precision
/// oracle tests must not be limited by the interchange type. The core stores its own compact records.
/// Plain aggregate: trivially copyable, no constructor, no allocation.

#include <array>
#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::hal {

enum class ImuKind : std::uint8_t {
  kRate = 0,       ///< f_b_mps2 and omega_b_radps are instantaneous values at t_meas_us.
  kIncrement = 1,  ///< dv_b_mps and dtheta_b_rad are integrals over the dt_us ending at t_meas_us.
};

/// Bit flags of ImuSample::flags.
enum ImuFlags : std::uint16_t {
  kImuFlagNone = 0,
  kImuFlagSaturated = 1u << 0,     ///< At least one axis was at its sensor's range limit.
  kImuFlagTimeFromRx = 1u << 1,    ///< No device clock: t_meas_us was derived from the receive time.
  kImuFlagAfterGap = 1u << 2,      ///< The source detected missing samples before this one.
  kImuFlagInterpolated = 1u << 3,  ///< One stream was interpolated onto the other's times (phone merge).
};

struct ImuSample {
  TimeUs t_meas_us = kTimeUnknownUs;  ///< When the measurement was true (end of interval for increments).
  TimeUs t_rx_us = kTimeUnknownUs;    ///< When its bytes arrived at the host (kTimeUnknownUs if synthetic).
  ImuKind kind = ImuKind::kRate;
  std::uint16_t flags = kImuFlagNone;  ///< ImuFlags bits.
  std::array<double, 3> f_b_mps2{};     ///< kRate: specific force (accelerometer output), m/s², body.
  std::array<double, 3> omega_b_radps{};  ///< kRate: angular rate of body w.r.t. navigation frame, rad/s.
  std::array<double, 3> dv_b_mps{};     ///< kIncrement: ∫ f_b dt over the interval, m/s, body.
  std::array<double, 3> dtheta_b_rad{};  ///< kIncrement: ∫ omega_b dt over the interval, rad, body.
  DurationUs dt_us = 0;                 ///< kIncrement: length of the interval, µs (> 0).
};

}  // namespace irbnav::hal
