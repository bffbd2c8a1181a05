#pragma once
/// @file
/// The steps of a recording (core/step_detector.hpp) checked against a reference trajectory of the phone
/// (motion capture) on the same clock (docs/accuracy.md, "Steps"). The reference's steps are its vertical
/// bounces: the same rule on 9.80665 + ü, ü the second difference of its up coordinate at its own frame
/// rate, over each stretch without dropouts (frames further apart than 1.5 × the median interval) at least
/// min_stretch_s long; the first settle_s of a stretch are not counted, in either count (the reference's
/// means settle there), nor its last tail_s (a bounce there is not over when the stretch ends). The reference is an independent measurement of the same motion: optical positions,
/// not the accelerometer. Tools layer: allocates, never throws.

#include <vector>

#include "irbnav/core/step_detector.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

struct StepCountOptions {
  core::StepDetectorConfig detector{};
  double settle_s = 1.5;
  double tail_s = 0.5;
  double min_stretch_s = 4.0;
  double match_s = 0.15;  ///< An IMU step within this of a reference step is matched.
};

struct StepComparison {
  std::size_t imu_steps = 0;        ///< Inside the compared stretches.
  std::size_t reference_steps = 0;
  std::size_t matched = 0;          ///< IMU steps with a reference step within match_s.
  std::size_t stretches = 0;
  double compared_s = 0.0;          ///< The stretches' length, less their settling.
  std::size_t all_imu_steps = 0;    ///< Over the whole recording.
  double imu_cadence_hz = 0.0;      ///< Steps per second over the compared stretches ...
  double reference_cadence_hz = 0.0;
};

/// Whether the cadence tells the walking speed, as a step-length model would use it (speed = L × cadence):
/// the reference's horizontal speed over 1 s (its displacement between the frames 0.5 s either side), every
/// 0.5 s inside the compared stretches, against a constant (its median) and against L × the detector's
/// cadence then (0 while it says the walker stands), L fitted by least squares over the recording: the best
/// a step length learnt from the fixes could do.
struct SpeedFromSteps {
  std::size_t points = 0;
  double median_speed_mps = 0.0;
  double rms_about_median_mps = 0.0;
  double step_length_m = 0.0;
  double rms_about_steps_mps = 0.0;
};

/// The step times (the peaks') of a recording's samples, in order.
std::vector<hal::TimeUs> detectSteps(const std::vector<hal::ImuSample>& samples, const core::StepDetectorConfig& c);
/// The reference's vertical bounces and the comparison with the recording's steps `imu_steps`.
StepComparison compareSteps(const std::vector<hal::TimeUs>& imu_steps, const std::vector<ReferencePose>& ref,
                            const StepCountOptions& options);
SpeedFromSteps speedFromSteps(const std::vector<hal::ImuSample>& samples, const std::vector<ReferencePose>& ref,
                              const StepCountOptions& options);

}  // namespace irbnav::tools
