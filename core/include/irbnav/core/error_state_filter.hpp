#pragma once
/// @file
/// ErrorStateFilter: a 15-state error-state Kalman filter around the strapdown's nominal state (issue 8),
/// after J. Solà, "Quaternion kinematics for the error-state Kalman filter" (2017), §5-§7, with the
/// attitude error in the navigation frame (global, §7.2): q_true = Exp(δθ) ⊗ q_nb.
///
/// Error state δx = [δp_n (m), δv_n (m/s), δθ_n (rad), δb_a (m/s², body), δb_g (rad/s, body)]; the biases
/// are the strapdown's corrections (subtracted from every sample), so b_true = b + δb.
/// Nominal state: Strapdown<S> (strapdown.hpp), stepped sample by sample. Covariance: propagated over
/// blocks of `covariance_period_us` with the block's sums (first order in the block, Solà §7.2.3):
///   Φ_pv = I T,  Φ_vθ = -[Δv_n]×,  Φ_va = -Σ C_nb Δt,  Φ_θg = -Σ C_nb Δt,
///   Φ_pθ = -[Δv_n]× T/2,  Φ_pa = -Σ C_nb Δt · T/2
/// where T is the block length and Δv_n = Σ C_nb f Δt the specific force's velocity change in ENU;
/// Q = diag(0, σ_vrw² T, σ_arw² T, σ_ab² T, σ_gb² T) from the sensor's noise densities (ProcessNoise).
/// Updates: a position fix (H = [I 0 0 0 0]) and an attitude fix (innovation Log(q_fix ⊗ q_nb⁻¹),
/// H = [0 0 I 0 0]), each 3-dimensional, with R = σ² I from the fix (floored); Joseph form
/// P = (I-KH) P (I-KH)ᵀ + K R Kᵀ; the innovation is gated by its Mahalanobis distance
/// rᵀ (S + floor² I)⁻¹ r against `gate_chi2` (χ²(3) = 100 by default) and a rejected fix changes nothing,
/// unless it is the (gate_lockout + 1)-th of its kind in a row, which is fused (kForced).
/// After each update δx is injected into the nominal state and P is reset with G = I - [δθ/2]× on the
/// attitude block (Solà §7.2.5). P is symmetrised after every propagation and every reset, so it is
/// symmetric bit for bit.
/// Checkpoints: save() writes a FilterSnapshot (state, covariance's upper triangle, the block being
/// accumulated, the strapdown's sample memory, the gate and speed memories; not the configuration),
/// restore() makes the filter continue exactly as the one saved (filter_navigator.hpp rewinds with it).
/// Never allocates, never throws, never reads a clock. Float and double are instantiated.

#include <array>
#include <cmath>
#include <cstdint>

#include "irbnav/core/integrity.hpp"
#include "irbnav/core/nav_state.hpp"
#include "irbnav/core/sensor_error_model.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/core/types.hpp"
#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/status.hpp"

namespace irbnav::core {

template <typename S>
using Mat15 = Eigen::Matrix<S, 15, 15>;
template <typename S>
using Vec15 = Eigen::Matrix<S, 15, 1>;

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

/// Pedestrian pseudo-measurements (issue 8 §2; docs/eskf.md has what each does on the real walks), fused
/// every period_us of prediction, each a scalar update without gate:
///   level walking: v_u = 0 ± vertical_sigma_mps (a floor, no stairs);
///   walking speed: |v_h| = s ± speed_sigma_mps, s learnt at the position fixes as an exponential mean of
///     the filter's own horizontal speed just after each (rate speed_learning_rate; only when its velocity
///     σ is below speed_learning_max_sigma_mps), used once 3 are in and
///     only while |v_h| > 0.2 m/s (a direction to constrain along).
struct PedestrianConfig {
  bool level_walking = false;
  double vertical_sigma_mps = 0.1;
  bool walking_speed = false;
  double speed_sigma_mps = 0.2;
  double speed_learning_rate = 0.2;
  /// A fix teaches the speed only when the filter's horizontal velocity σ after it is below this: with
  /// sparse fixes its velocity is too poor a teacher (at 5 s intervals the constraint then drove the
  /// estimate tens of metres off: docs/eskf.md).
  double speed_learning_max_sigma_mps = 0.15;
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
  int gate_lockout = 3;
  /// The motion nobody measured during an IMU gap (an unplug): the strapdown coasts across it, so the velocity
  /// and attitude errors grow by this acceleration and rate times the gap, (a Δt)² and (ω Δt)² on their
  /// variances, besides the sensor noise. A hand-held phone: 2 m/s² and 1 rad/s.
  double gap_accel_mps2 = 2.0;
  double gap_rate_radps = 1.0;
  PedestrianConfig pedestrian{};
};

/// kForced: beyond the gate, fused anyway after FilterConfig::gate_lockout rejections in a row.
enum class UpdateOutcome : std::uint8_t { kApplied, kGated, kForced, kInvalid };

struct UpdateResult {
  UpdateOutcome outcome = UpdateOutcome::kInvalid;
  double mahalanobis2 = 0.0;  ///< rᵀ (S + floor² I)⁻¹ r, the gate's distance
};

/// The covariance block's transition Φ (the formulas above), dense: for tests and documentation.
template <typename S>
Mat15<S> blockTransition(const Mat3<S>& sum_c_dt, const Vec3<S>& dv_n, S t);
/// p ← Φ p Φᵀ for that Φ, exploiting its sparsity, in place (what the filter runs; tested against the
/// dense product).
template <typename S>
void propagateBlock(Mat15<S>& p, const Mat3<S>& sum_c_dt, const Vec3<S>& dv_n, S t);

/// A filter's restore point, without its configuration (restore() keeps the restoring filter's), the
/// covariance as its upper triangle, column by column: 55 % of the filter's size (docs/eskf.md).
template <typename S>
struct FilterSnapshot {
  Strapdown<S> strapdown{};
  std::array<S, 120> p_upper{};
  Mat3<S> block_c_dt = Mat3<S>::Zero();
  Vec3<S> block_dv_n = Vec3<S>::Zero();
  hal::DurationUs block_us = 0;
  hal::DurationUs since_pedestrian_us = 0;
  S walking_speed_mps = S(0);
  S gyro_power_radps2 = S(0);
  std::uint32_t pedestrian_paused = 0;
  std::int32_t speed_samples = 0;
  std::int16_t gated_in_a_row[2] = {0, 0};
  bool initialised = false;
};

template <typename S>
class ErrorStateFilter {
 public:
  explicit ErrorStateFilter(const FilterConfig& config = FilterConfig{});
  /// Back to the state of construction (keeping the configuration), in place.
  void clear();

  /// Starts at a fix (position, attitude; velocity 0 ± init_sigma_vel_mps), keeping the sample memory, so
  /// a start between two samples interpolates. kInvalidSample for a fix without an attitude.
  hal::Status initialise(const hal::AbsoluteFix& fix);
  bool initialised() const { return initialised_; }

  /// Propagates to the sample's time (Strapdown::step) and accumulates the covariance block.
  hal::Status predict(const hal::ImuSample& sample);
  /// Propagates to t_us ≤ next.t_meas_us without consuming `next` (Strapdown::stepTo).
  hal::Status predictTo(const hal::ImuSample& next, hal::TimeUs t_us);
  /// Remembers a sample without integrating (before initialise(): the interpolation's left end).
  void primeSample(const hal::ImuSample& sample);

  /// Fuses a fix taken at the current state time: position, then attitude if it has one.
  UpdateResult updatePosition(const Vec3<S>& p_n_m, double sigma_m);
  UpdateResult updateAttitude(const Quat<S>& q_nb, double sigma_rad);

  const NavState<S>& state() const { return sd_.state(); }
  const ImuCorrections<S>& corrections() const { return sd_.corrections(); }
  /// The covariance with the pending block propagated (a copy: the filter's own is advanced lazily).
  Mat15<S> covariance() const;
  /// The nominal state and the covariance's diagonal against the integrity limits (integrity.hpp): cheap
  /// enough for every sample (the covariance as last propagated, at most one block behind).
  IntegrityFault integrity(const IntegrityLimits& limits) const;
  const FilterConfig& config() const { return config_; }
  /// The walking speed learnt at the fixes (PedestrianConfig::walking_speed), m/s; 0 before any.
  S walkingSpeedMps() const { return walking_speed_mps_; }
  /// Pedestrian updates skipped because the phone rotated faster than max_gyro_rms_radps.
  std::uint32_t pedestrianPaused() const { return pedestrian_paused_; }
  /// The gyro's rms rate over the activity window, rad/s (pedestrian constraints on; 0 otherwise).
  S gyroRmsRadps() const { return std::sqrt(gyro_power_radps2_); }

  /// A restore point of everything but the configuration. Restoring it into a filter of the same
  /// configuration continues bit for bit as this filter would.
  void save(FilterSnapshot<S>& out) const;
  void restore(const FilterSnapshot<S>& in);

 private:
  void flushBlock();
  void accumulate(const NavState<S>& before, hal::Status st, const hal::ImuSample& sample);
  UpdateResult update3(int block, const Vec3<S>& r, S sigma, S gate_floor);
  void updateScalar(const Eigen::Matrix<S, 1, 15>& h, S r, S sigma);
  void inject(const Vec15<S>& dx);
  void applyPedestrian();
  void symmetrise();

  FilterConfig config_;
  Strapdown<S> sd_;
  Mat15<S> p_ = Mat15<S>::Zero();
  bool initialised_ = false;
  // The covariance block being accumulated.
  Mat3<S> block_c_dt_ = Mat3<S>::Zero();
  Vec3<S> block_dv_n_ = Vec3<S>::Zero();
  hal::DurationUs block_us_ = 0;
  int gated_in_a_row_[2] = {0, 0};  // position, attitude
  hal::DurationUs since_pedestrian_us_ = 0;
  S walking_speed_mps_ = S(0);
  S gyro_power_radps2_ = S(0);
  std::uint32_t pedestrian_paused_ = 0;
  int speed_samples_ = 0;
};

}  // namespace irbnav::core
