#pragma once
/// @file
/// Runs a synthetic motion through the strapdown and measures its error against the closed-form truth.
/// The computation behind `irbnav selfcheck` and the Cortex-M4F self-test image: no I/O, no allocation.

#include <cstdint>

#include "irbnav/core/strapdown.hpp"
#include "irbnav/core/synthetic_motion.hpp"

namespace irbnav::core {

struct StrapdownErrors {
  double pos_final_m = 0.0;   ///< |p - p_true| at the end.
  double pos_max_m = 0.0;     ///< Largest |p - p_true| over the run.
  double vel_final_mps = 0.0;
  double vel_max_mps = 0.0;
  double att_final_rad = 0.0;  ///< Angle of q_trueᵀ q at the end.
  double att_max_rad = 0.0;
  std::int64_t steps = 0;      ///< Samples integrated.
  std::int64_t rejected = 0;   ///< Samples whose step returned neither kOk nor kPrimed (must be 0).
};

/// Starts at the truth at t = 0 and integrates `duration_s` of samples from `imu`.
template <typename S>
StrapdownErrors runStrapdownCheck(const SyntheticImu& imu, double duration_s, const StrapdownConfig& config);

}  // namespace irbnav::core
