#pragma once
/// @file
/// The error-state filter's configuration (error_state_filter.hpp has the model, docs/eskf.md the tuning):
/// the IMU's process noise, the fixes' floors and gate, the pedestrian aiding sources. Plain values, read
/// by the filter and its aiding sources (aid_sources.hpp); never allocates.

#include <array>

#include "irbnav/core/sensor_error_model.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

/// Continuous-time noise of the IMU, per axis (the filter uses one value for the three axes). The
/// defaults are a handheld phone's, tuned on one Tyrex walk (iPhone 5, texting; docs/eskf.md): they sit
/// well above the sensor's white noise because they also carry what the model leaves out (stream time
/// lags, the lever arm, scale factors).
struct ProcessNoise {
  double accel_white_mps2_per_sqrt_hz = 0.03;    ///< Velocity random walk density (m/s/√s).
  double gyro_white_radps_per_sqrt_hz = 6e-4;    ///< Angle random walk density (rad/√s).
  double accel_bias_walk_mps2_per_sqrt_s = 1e-4; ///< Accelerometer bias random walk.
  double gyro_bias_walk_radps_per_sqrt_s = 1e-5; ///< Gyro bias random walk.
};

/// The densities of a sensor grade: white σ at the reference rate / √rate (the mean of the three axes'
/// squares), and a bias walk 2σ_b²/τ per second from its Gauss-Markov instability (sensor_error_model.hpp).
/// `inflation` multiplies every density (unmodelled errors: vibration, scale factor, time lags).
ProcessNoise processNoiseFromGrade(const SensorGrade& grade, double inflation = 1.0);

/// What the pedestrian sources use in one carrying mode (carrying_mode.hpp), instead of PedestrianConfig's
/// standstill_accel_std_mps2, speed_sigma_mps and direction_sigma_mps: a value < 0 keeps that one, 0 turns
/// the source off in the mode. Floats: the rig holds the configuration in RAM (docs/firmware.md).
struct ModeConstraints {
  float standstill_accel_std_mps2 = -1.0f;
  float speed_sigma_mps = -1.0f;
  float direction_sigma_mps = -1.0f;
  bool any() const { return standstill_accel_std_mps2 >= 0.0f || speed_sigma_mps >= 0.0f || direction_sigma_mps >= 0.0f; }
};

/// The pedestrian aiding sources (aid_sources.hpp has their measurements; docs/eskf.md what each does on the
/// real walks), fused every period_us of prediction without a gate:
///   level walking: v_u = 0 ± vertical_sigma_mps (a floor, no stairs);
///   walking speed: |v̄_h| = s ± speed_sigma_mps, v̄_h the mean horizontal velocity over speed_window_us (or
///     the instantaneous one), s learnt at the position fixes as an exponential mean of the filter's own
///     speed just after each (rate speed_learning_rate; only when its velocity σ is below
///     speed_learning_max_sigma_mps), used once 3 are in and only while |v̄_h| > 0.2 m/s;
///   standstill: v = 0 ± standstill_sigma_mps while the specific force's magnitude is steady;
///   walking direction: the velocity across the direction learnt in the body frame = 0 ± direction_sigma_mps.
/// The defaults are eskf-ped's, chosen by cross-validation on the 24 Tyrex walks (docs/accuracy.md); each
/// source is off until its switch is set.
struct PedestrianConfig {
  bool level_walking = false;
  double vertical_sigma_mps = 0.1;
  bool walking_speed = false;
  double speed_sigma_mps = 0.4;
  double speed_learning_rate = 0.2;
  /// A fix teaches the speed only when the filter's horizontal velocity σ after it is below this: with
  /// sparse fixes its velocity is too poor a teacher (at 5 s intervals the constraint then drove the
  /// estimate tens of metres off: docs/eskf.md). 0.3 m/s, the cross-validation's choice (0.15 before):
  /// with the gyro's density doubled the velocity σ after a fix 5 s late exceeds 0.15.
  double speed_learning_max_sigma_mps = 0.3;
  hal::DurationUs period_us = 250'000;
  /// The constraints hold for a phone carried with the body (texting, at the ear, in a pocket). A phone
  /// swinging in the hand rotates faster, and its velocity swings about the walking velocity: while the
  /// gyro's rms rate (|ω|², exponential mean over activity_tau_us) exceeds this, both constraints pause
  /// (counted; 0 disables the check). 1.6 rad/s lies between the shared walks' texting and swinging
  /// rates (docs/eskf.md).
  double max_gyro_rms_radps = 1.6;
  hal::DurationUs activity_tau_us = 2'000'000;
  /// With either constraint on, every process-noise density is multiplied by this: the constraints
  /// bound the velocity, so the filter can weigh the IMU less (tuned with the sigmas on the iPhone 5
  /// texting walk, docs/eskf.md).
  double noise_inflation = 1.4;
  /// And the gyro's white noise density by this too (2: an angle random walk of 1.2e-3 rad/√s before the
  /// inflation above): the phones' attitude between fixes wanders more than their gyros' white noise says
  /// (stream lags, scale factors, the hand's vibration). Chosen by the cross-validation (docs/accuracy.md).
  double gyro_noise_inflation = 2.0;
  /// The walking speed's measure: 0 the filter's instantaneous horizontal speed; > 0 its mean velocity over
  /// this window (whole pedestrian periods, at most kSpeedWindowSlots of them), which a phone swinging in
  /// the hand carries along with the walker, so this form is not paused for swinging; the speed is then
  /// also learnt from the window's mean. The default 0 is the cross-validation's latest choice (docs/accuracy.md).
  hal::DurationUs speed_window_us = 0;
  /// Standstill (zero velocity): while the specific force's magnitude varies by less than
  /// standstill_accel_std_mps2 (its standard deviation, exponential over standstill_tau_us) the walker
  /// stands (no steps: the phone may still turn in the hand), and v_n = 0 ± standstill_sigma_mps is fused
  /// at each pedestrian update (a three-dimensional measurement, no gate), the walking speed not.
  bool standstill = false;
  double standstill_accel_std_mps2 = 0.3;
  double standstill_sigma_mps = 0.2;
  hal::DurationUs standstill_tau_us = 500'000;
  /// Walking direction: the walker moves along a direction fixed to the phone while it is carried alike
  /// (texting, at the ear; for a swinging phone its mean over the window). That direction, d_b in the body
  /// frame, is learnt at the position fixes like the walking speed (the filter's own velocity after the fix,
  /// rotated into the body, exponential mean at speed_learning_rate, only when its velocity σ is below
  /// speed_learning_max_sigma_mps and its speed above 0.3 m/s); once 3 are in, the velocity's component
  /// across the horizontal projection of R_nb d_b (both over the speed window, or instantaneous) is 0 ±
  /// direction_sigma_mps, which also corrects the heading through R_nb.
  bool walking_direction = false;
  double direction_sigma_mps = 0.6;
  /// The constraints by carrying mode, indexed by modeIndex() (steady, at the ear, swinging), the mode
  /// detected from the IMU in the filter (CarryingModeConfig's defaults); while it is unknown, and when
  /// no mode sets anything, the values above hold and the mode is not detected. The defaults, chosen by
  /// the cross-validation like the values above: at the ear the walking direction at 0.3 m/s, swinging
  /// the walking speed at 0.8 m/s (docs/accuracy.md).
  std::array<ModeConstraints, 3> by_mode{ModeConstraints{}, ModeConstraints{-1.0f, -1.0f, 0.3f},
                                         ModeConstraints{-1.0f, 0.8f, -1.0f}};
};

struct FilterConfig {
  StrapdownConfig strapdown{};
  ProcessNoise noise{};
  hal::DurationUs covariance_period_us = 50'000;  ///< Covariance propagation block (20 Hz).
  double init_sigma_vel_mps = 1.5;                ///< Velocity at the first fix: 0 ± this (walking).
  double init_sigma_accel_bias_mps2 = 0.2;
  double init_sigma_gyro_bias_radps = 0.01;
  double init_sigma_att_rad = 0.05;               ///< When the first fix gives no attitude σ.
  double min_sigma_pos_m = 0.01;                  ///< Floor of a fix's σ (an "exact" fix has σ = 0).
  /// Floor of a fix attitude's σ, 1°: the fix frame is never exactly the IMU's (on the Tyrex walks 0.6–2.3°
  /// of misalignment and tens of ms of clock offset; on the rig the camera-to-IMU calibration).
  double min_sigma_att_rad = 0.0174533;
  /// χ²(3) = 100, a 10σ gate: it rejects gross mismatches (a wrong scene: metres off) and leaves the
  /// tuned filter's ordinary innovations alone (99.9 %, 16.27, rejected 10–50 % of the real walks' fixes:
  /// docs/eskf.md). ≤ 0 turns the gate off.
  double gate_chi2 = 100.0;
  /// The gate's distance is taken against S + floor² I: a filter that is optimistic about its own error
  /// (the 5 s predictions on a phone) must not reject an exact fix 2 m away. With χ² = 100 a position is
  /// rejected beyond about 10 √(σ² + 1 m²), an attitude beyond about 10 √(σ² + (0.1 rad)²).
  double gate_floor_pos_m = 1.0;
  double gate_floor_att_rad = 0.1;
  /// After this many consecutive gated updates of one kind the next is fused regardless (counted as
  /// kForced): a filter whose own error grew past the gate would otherwise reject every fix from then on.
  /// 1: past the 10σ gate (10 m, 57°) a fix is a gross mismatch or the filter is lost, and two in a row mean
  /// the filter is. With 3, plain eskf lost itself on a walk's first 30 s with exact fixes every 5 s, rejected
  /// the next two true fixes and coasted 15 s to 90 m off (docs/eskf.md, "Gate"); on the 24 walks 1 changes
  /// one walk of eskf-ped's, for the better, and no other.
  int gate_lockout = 1;
  /// An attitude fix forced past the gate resets the attitude to the fix's (σ² I, uncorrelated) and the
  /// velocity to 0 ± init_sigma_vel_mps (it was integrated with that wrong attitude) instead of a linearised
  /// update: an attitude error of tens of degrees, which a gyro stream out of step with the motion causes
  /// (docs/eskf.md), is beyond what the linearisation can correct.
  bool attitude_reset_on_lockout = true;
  /// Huber weighting of the fixes (measurement_update.hpp): a fix beyond huber_k σ of its innovation is
  /// weighed down instead of fused in full (an IRB fix from a wrong scene claims its usual σ). 0: off.
  double fix_huber_k = 2.0;
  /// The motion nobody measured during an IMU gap (an unplug): the strapdown coasts across it, so the velocity
  /// and attitude errors grow by this acceleration and rate times the gap, (a Δt)² and (ω Δt)² on their
  /// variances, besides the sensor noise. A hand-held phone: 2 m/s² and 1 rad/s.
  double gap_accel_mps2 = 2.0;
  double gap_rate_radps = 1.0;
  /// The reported horizontal 95 % radius (ErrorStateFilter::horizontalRadius95M) is radius_scale × λ times
  /// the covariance's: the covariance of a filter tuned for accuracy is not the error's. λ is learnt from
  /// the position fixes' innovations (horizontal_radius.hpp), settling over radius_learning_fixes fixes
  /// (0: λ = 1); radius_scale is for what the innovations do not show (the latency's part of the horizon,
  /// the tails). docs/accuracy.md, "Uncertainty", says how both were chosen and what the radius covers on
  /// walks they were not chosen on.
  double radius_scale = 1.45;
  int radius_learning_fixes = 5;
  /// The position fixes' noise learnt online (fix_noise.hpp): each is fused with its stated σ times √ŝ, ŝ
  /// learnt from the post-fit residuals, settling over this many fixes; 0: the stated σ as given.
  int fix_noise_learning_fixes = 0;
  /// The fixes' reference point (the camera's centre on the rig, the motion capture's body origin on the
  /// Tyrex walks) from the IMU, in the body frame, m: a fix measures p_n + R_nb l_b, and the filter reports
  /// that point's position (ErrorStateFilter::referencePositionN). Zero (the default): the IMU's own point.
  /// The lever arm's attitude coupling, −[R_nb l_b]× δθ, is left out of the fix's H: |l_b| σ_θ is under 2 mm
  /// for a 10 cm arm at 1° (docs/eskf.md, "Lever arm"). Floats: the rig holds the configuration in RAM.
  std::array<float, 3> fix_lever_arm_b_m{0.0f, 0.0f, 0.0f};
  PedestrianConfig pedestrian{};
};

}  // namespace irbnav::core
