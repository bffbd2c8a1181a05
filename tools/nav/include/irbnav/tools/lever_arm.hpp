#pragma once
/// @file
/// Estimates the lever arm between an IMU and the point a reference trajectory (motion capture, or the
/// camera whose fixes it stands for) follows, from a walk recorded with both on one clock: the calibration
/// behind FilterConfig::fix_lever_arm_b_m (docs/eskf.md, "Lever arm").
///
/// Model: the IMU sits at p_imu = p_ref + R_nb l_b, so its specific force in the body frame is
///   f_b = R_nbᵀ (a_ref_n − g_n) + ([ω̇_b]× + [ω_b]×²) l_b + b_a,
/// linear in l_b and a constant accelerometer bias b_a, fitted by least squares over every reference frame
/// k whose ±2m stencil is evenly spaced (dropouts skipped): a_ref_n the second difference of p_ref over ±m
/// frames; ω_b = Log(q_nb(k−m)⁻¹ ⊗ q_nb(k+m)) / (2m h), the body rate; ω̇_b its difference over ±m; f_b the
/// IMU's specific force averaged with the second difference's own weighting (a triangle of half-width m h).
/// The lever arm is observable only while the walk rotates. Its standard error comes from batch means (the
/// fit repeated on ten consecutive stretches of the walk, their scatter over √10), which sees the residuals'
/// correlation and what the model leaves out; an estimate whose standard error exceeds max_std_error_m, or with
/// fewer than min_frames frames, is refused (ok false, why set). Tools layer: allocates, never throws.

#include <string>
#include <vector>

#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/tools/nav_files.hpp"  // ReferencePose; Eigen through the core's configuration

namespace irbnav::tools {

struct LeverArmOptions {
  int stencil_frames = 3;        ///< m: differences over ±m frames (±50 ms at 60 Hz).
  std::size_t min_frames = 600;  ///< 10 s at 60 Hz.
  double max_std_error_m = 0.02;
  double gravity_mps2 = 9.80665;
};

struct LeverArmEstimate {
  bool ok = false;
  /// The reference point from the IMU, body frame, m (what --lever-arm-m takes): −l_b of the model above.
  Eigen::Vector3d reference_from_imu_b_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d std_error_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_b_mps2 = Eigen::Vector3d::Zero();
  double rms_without_mps2 = 0.0;  ///< The residual's rms with the bias alone fitted ...
  double rms_with_mps2 = 0.0;     ///< ... and with the lever arm too.
  std::size_t frames = 0;
  std::string why;  ///< When not ok.
};

/// IMU samples (kRate, time-ordered) and the reference (time-ordered), on one clock.
LeverArmEstimate estimateLeverArm(const std::vector<hal::ImuSample>& imu, const std::vector<ReferencePose>& ref,
                                  const LeverArmOptions& options = {});

}  // namespace irbnav::tools
