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
/// The window is a plain struct (CarryingModeWindow) advanced by updateCarryingMode, so the error-state
/// filter carries it in its state and checkpoints (the pedestrian sources choose their constraints by it);
/// CarryingModeDetector wraps it with the samples' timing. Never allocates, never throws, never reads a
/// clock. Float and double are instantiated. Time: int64 µs.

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

/// The window's statistics (plain: part of the filter's checkpoints).
template <typename S>
struct CarryingModeWindow {
  Vec3<S> mean_f_b_mps2 = Vec3<S>::Zero();
  S mean_f_mps2 = S(0);
  S mean_f2_mps4 = S(0);
  S mean_w2_radps2 = S(0);
  std::int32_t filled_us = 0;  ///< Samples' intervals in the window, capped at 2 τ; 0: empty.
  CarryingMode mode = CarryingMode::kUnknown;
};

/// Adds one sample's specific force f_b (m/s²) and rate w_b (rad/s), dt_us after the previous one (0 for
/// the first; longer than max_gap_us starts the window again), and returns the mode after it.
template <typename S>
CarryingMode updateCarryingMode(CarryingModeWindow<S>& win, const Vec3<S>& f_b_mps2, const Vec3<S>& w_b_radps,
                                hal::DurationUs dt_us, const CarryingModeConfig& config);
/// The window's rms angular rate (rad/s), the specific force's magnitude's spread (m/s²) and its mean
/// direction in the body frame (zero before any sample).
template <typename S>
S windowGyroRmsRadps(const CarryingModeWindow<S>& win);
template <typename S>
S windowAccelStdMps2(const CarryingModeWindow<S>& win);
template <typename S>
Vec3<S> windowForceDirectionB(const CarryingModeWindow<S>& win);

template <typename S>
class CarryingModeDetector {
 public:
  explicit CarryingModeDetector(const CarryingModeConfig& config = CarryingModeConfig{}) : config_(config) {}

  /// Adds a sample (rates or increments) and returns the mode after it. A sample that is not after the
  /// previous one, or not finite, changes nothing.
  CarryingMode update(const hal::ImuSample& sample);
  CarryingMode mode() const { return window_.mode; }
  /// The window's statistics (for reports and tests).
  S gyroRmsRadps() const { return windowGyroRmsRadps(window_); }
  S accelStdMps2() const { return windowAccelStdMps2(window_); }
  /// The mean specific force's direction in the body frame (zero before any sample).
  Vec3<S> forceDirectionB() const { return windowForceDirectionB(window_); }
  void clear();

 private:
  CarryingModeConfig config_;
  CarryingModeWindow<S> window_{};
  hal::TimeUs t_last_us_ = hal::kTimeUnknownUs;
};

}  // namespace irbnav::core
