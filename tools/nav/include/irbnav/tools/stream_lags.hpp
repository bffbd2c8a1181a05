#pragma once
/// @file
/// Estimates how late a phone's accelerometer and gyroscope streams are behind the motion, against a
/// reference trajectory (motion capture) on the same clock (docs/phone-formats.md,
/// "Each stream's lag behind the motion": on the 24 Tyrex walks −36 to +27 ms after the recording's own
/// alignment, the two streams up to 45 ms apart).
///
/// Method: signals whose value does not depend on the frames, so no alignment of axes is needed.
///  - gyroscope: |ω_b| against the reference's rotation rate, the angle of q_nb(k−m)⁻¹ ⊗ q_nb(k+m) over
///    its 2m frames;
///  - accelerometer: |f_b| against |a_n − g_n|, a_n the reference position's second difference over ±m frames
///    (m = 3 at 60 Hz, ±50 ms: mocap noise of 0.5 mm gives about 0.5 m/s²; a symmetric stencil adds no delay).
/// For every candidate lag L (a step of 1 ms over ±max_lag) the IMU series is interpolated at t_k + L and
/// Pearson's r taken against the reference over the frames where both exist. The lag is the r-maximising L,
/// refined by a parabola through its neighbours. A lag L means a reading stamped t was true at t − L.
/// An estimate is refused (ok false, why set) when fewer than min_frames frames overlap, when r at the peak is
/// below min_r, or when the peak lies on the edge of the search window.
/// Tools layer: allocates, never throws.

#include <cstdint>
#include <string>
#include <vector>

#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

struct StreamLagOptions {
  hal::DurationUs max_lag_us = 200'000;  ///< Search window ±.
  hal::DurationUs step_us = 1'000;
  int stencil_frames = 3;                ///< m: the reference's differences span ±m frames.
  double min_r = 0.5;
  std::size_t min_frames = 600;          ///< 10 s at 60 Hz.
  double gravity_mps2 = 9.80665;
};

struct LagEstimate {
  bool ok = false;
  hal::DurationUs lag_us = 0;
  double r = 0.0;           ///< Correlation at the peak.
  double r_at_zero = 0.0;   ///< ... and with no lag, for comparison.
  std::size_t frames = 0;   ///< Reference frames used at the peak.
  std::string why;          ///< When not ok.
};

struct StreamLags {
  LagEstimate accel, gyro;
};

/// IMU samples (kRate, time-ordered) and the reference (time-ordered; gaps between frames, e.g. dropouts, are
/// skipped: a stencil is used only where its 2m+1 frames are evenly spaced).
StreamLags estimateStreamLags(const std::vector<hal::ImuSample>& imu, const std::vector<ReferencePose>& ref,
                              const StreamLagOptions& options = {});

/// "12.3 ms (r 0.81, 0.74 with none; 7,012 frames)" or the reason it was refused.
std::string describeLag(const LagEstimate& e);

}  // namespace irbnav::tools
