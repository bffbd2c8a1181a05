#pragma once
/// @file
/// AttitudeSample: an attitude computed by a device's own filter (the GX3-35's AHRS quaternion, MIP
/// field 0x80 0x0A), used by the navigator's drift-from-device mode for position-only fixes.
///
/// Frame: q_nb maps the body (sensor) frame to the *device's own* reference frame (for the GX3-35 a
/// north-east-down frame, magnetic or true north per its settings), not necessarily irbnav's ENU: only the
/// relative rotation between two instants is used, in which that frame cancels. Hamilton, scalar first.
/// Plain aggregate, no allocation.

#include <array>
#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::hal {

struct AttitudeSample {
  TimeUs t_meas_us = kTimeUnknownUs;  ///< When the attitude was true (the device timestamp, unwrapped).
  TimeUs t_rx_us = kTimeUnknownUs;    ///< When its bytes arrived.
  std::array<double, 4> q_nb{1.0, 0.0, 0.0, 0.0};  ///< Body → device reference frame (w, x, y, z).
};

}  // namespace irbnav::hal
