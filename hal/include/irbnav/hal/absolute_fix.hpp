#pragma once
/// @file
/// AbsoluteFix: an image-recognition-based (IRB) position and optional attitude, latency-tagged.
///
/// Frames: position in the local ENU navigation frame, metres; attitude q_nb maps body to navigation
/// (Hamilton, scalar first: w, x, y, z) (docs/conventions.md).
/// Time: t_meas_us is the capture time of the image (when the fix was true); t_rx_us is its arrival time at
/// the navigator, 0.5-5 s later for the cloud service. Latency = t_rx_us - t_meas_us, and it is data.
/// Plain aggregate: trivially copyable, no allocation.

#include <array>
#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::hal {

struct AbsoluteFix {
  TimeUs t_meas_us = kTimeUnknownUs;  ///< Capture time of the image (t_capture).
  TimeUs t_rx_us = kTimeUnknownUs;    ///< Arrival time of the fix (t_arrival).
  std::array<double, 3> p_n_m{};      ///< Position, ENU, m.
  std::array<double, 4> q_nb{1.0, 0.0, 0.0, 0.0};  ///< Attitude body→ENU (w, x, y, z); valid if has_attitude.
  bool has_attitude = false;          ///< False for a position-only fix.
  double sigma_pos_m = 0.0;           ///< 1-σ position uncertainty per axis, m (0 = unknown/exact).
  double sigma_att_rad = 0.0;         ///< 1-σ attitude uncertainty per axis, rad (0 = unknown/exact).
  std::uint32_t sequence = 0;         ///< Producer's sequence number (for duplicate and loss detection).
};

}  // namespace irbnav::hal
