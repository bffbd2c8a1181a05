#pragma once
/// @file
/// CarryingModeDetector: how the phone is carried, from the IMU alone (docs/eskf.md, "Carrying mode"):
///   - kSwinging: in the swinging hand. The arm's swing turns the phone by tens of degrees at the step rate:
///     the rms angular rate over the window beyond swinging_gyro_rms_radps (1.5 rad/s), or the specific
///     force's magnitude swinging by more than swinging_accel_std_mps2 (1.8 m/s²; the arm's centripetal
///     acceleration);
///   - kAtEar: at the ear (phoning). The screen is vertical and the phone tilted along the cheek, so gravity
///     lies between the body x and y axes: both |u_x| and |u_y| beyond ear_min_axis (0.4) and |u_z| below
///     ear_max_z (0.6), u the mean specific force's direction in the body frame;
///   - kSteady: held steady in front (texting: gravity along z; augmented reality: along x or y, the phone
///     upright);
///   - kUnknown: until the window is full (2 τ of samples) and after a gap in the samples (the same).
/// Statistics: exponential means over tau_us (2 s: two steps or more) of f_b, |f_b|, |f_b|² and |ω_b|², each
/// sample weighted by its interval. On the 24 Tyrex walks the detected mode is the walk's label for 93-98 % of
/// the samples by label and for the majority of every walk (docs/accuracy.md, "Carrying mode").
/// Plain state (a checkpoint can copy it), never allocates, never throws, never reads a clock. Float and
/// double are instantiated. Time: int64 µs.

#include <cstdint>

#include "irbnav/core/types.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::core {

enum class CarryingMode : std::uint8_t { kUnknown, kSteady, kAtEar, kSwinging };

/// "unknown", "steady", "at-ear", "swinging".
const char* carryingModeName(CarryingMode m);

struct CarryingModeConfig {
  hal::DurationUs tau_us = 2'000'000;
  hal::DurationUs max_gap_us = 200'000;  ///< A longer interval between samples starts the window again.
  double swinging_gyro_rms_radps = 1.5;
  double swinging_accel_std_mps2 = 1.8;
  double ear_min_axis = 0.4;
  double ear_max_z = 0.6;
};

template <typename S>
class CarryingModeDetector {
 public:
  explicit CarryingModeDetector(const CarryingModeConfig& config = CarryingModeConfig{}) : config_(config) {}

  /// Adds a sample (rates or increments) and returns the mode after it. A sample that is not after the
  /// previous one, or not finite, changes nothing.
  CarryingMode update(const hal::ImuSample& sample);
  CarryingMode mode() const { return mode_; }
  /// The window's statistics (for reports and tests).
  S gyroRmsRadps() const;
  S accelStdMps2() const;
  /// The mean specific force's direction in the body frame (zero before any sample).
  Vec3<S> forceDirectionB() const;
  void clear();

 private:
  CarryingMode classify() const;

  CarryingModeConfig config_;
  Vec3<S> mean_f_b_mps2_ = Vec3<S>::Zero();
  S mean_f_mps2_ = S(0), mean_f2_mps4_ = S(0), mean_w2_radps2_ = S(0);
  hal::TimeUs t_last_us_ = hal::kTimeUnknownUs;
  hal::DurationUs filled_us_ = 0;
  CarryingMode mode_ = CarryingMode::kUnknown;
};

}  // namespace irbnav::core
