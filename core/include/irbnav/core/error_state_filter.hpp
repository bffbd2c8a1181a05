#pragma once
/// @file
/// ErrorStateFilter: a 15-state error-state Kalman filter around the strapdown's nominal state (docs/eskf.md),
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
/// Updates: each aiding source (aid_sources.hpp: position fix, attitude fix, level walking, walking speed)
/// makes a measurement of δx, fused by the one gated Joseph-form update (measurement_update.hpp) with
/// R = σ² I from the source (a fix's σ floored); the fix sources are gated by their Mahalanobis distance
/// rᵀ (S + floor² I)⁻¹ r against `gate_chi2` (χ²(3) = 100 by default), and a rejected fix changes nothing
/// unless it is the (gate_lockout + 1)-th of its kind in a row, which is fused (kForced; an attitude resets
/// the attitude to the fix's and the velocity's covariance instead: attitude_reset_on_lockout).
/// After each update δx is injected into the nominal state and P is reset with G = I - [δθ/2]× on the
/// attitude block (Solà §7.2.5). P is symmetrised after every propagation and every reset, so it is
/// symmetric bit for bit.
/// State: one plain FilterState (nominal state, covariance block, sources' memories and statistics) beside
/// the covariance. Checkpoints: save() writes a FilterSnapshot (the FilterState and the covariance's upper
/// triangle; not the configuration), restore() makes the filter continue exactly as the one saved
/// (filter_navigator.hpp rewinds with it).
/// Never allocates, never throws, never reads a clock. Float and double are instantiated.

#include <array>
#include <cmath>
#include <cstdint>

#include "irbnav/core/aid_sources.hpp"
#include "irbnav/core/filter_config.hpp"
#include "irbnav/core/fix_noise.hpp"
#include "irbnav/core/horizontal_radius.hpp"
#include "irbnav/core/integrity.hpp"
#include "irbnav/core/measurement_update.hpp"
#include "irbnav/core/nav_state.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/core/types.hpp"
#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/status.hpp"

namespace irbnav::core {

/// The covariance block's transition Φ (the formulas above), dense: for tests and documentation.
template <typename S>
Mat15<S> blockTransition(const Mat3<S>& sum_c_dt, const Vec3<S>& dv_n, S t);
/// p ← Φ p Φᵀ for that Φ, exploiting its sparsity, in place (what the filter runs; tested against the
/// dense product).
template <typename S>
void propagateBlock(Mat15<S>& p, const Mat3<S>& sum_c_dt, const Vec3<S>& dv_n, S t);

/// The covariance block being accumulated between propagations (the sums of the formulas above).
template <typename S>
struct CovarianceBlock {
  Mat3<S> c_dt = Mat3<S>::Zero();  ///< Σ C_nb Δt
  Vec3<S> dv_n = Vec3<S>::Zero();  ///< Σ C_nb f Δt (the specific force's velocity change, ENU)
  hal::DurationUs us = 0;          ///< T
};

/// Everything the filter knows but its covariance and configuration, as plain values: the nominal state
/// (the strapdown, with its sample memory), the block being accumulated, the aiding sources' memories and
/// statistics.
template <typename S>
struct FilterState {
  Strapdown<S> strapdown{};
  CovarianceBlock<S> block{};
  PedestrianState<S> pedestrian{};
  std::array<AidStatus, kAidCount> aid{};
  RadiusCalibration<S> radius{};
  FixNoiseCalibration<S> fix_noise{};
  bool initialised = false;
};

/// A filter's restore point: its state and the covariance's upper triangle, column by column (55 % of the
/// filter's size: docs/eskf.md); not the configuration (restore() keeps the restoring filter's).
template <typename S>
struct FilterSnapshot {
  FilterState<S> state{};
  std::array<S, 120> p_upper{};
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
  bool initialised() const { return s_.initialised; }

  /// Propagates to the sample's time (Strapdown::step) and accumulates the covariance block.
  hal::Status predict(const hal::ImuSample& sample);
  /// Propagates to t_us ≤ next.t_meas_us without consuming `next` (Strapdown::stepTo).
  hal::Status predictTo(const hal::ImuSample& next, hal::TimeUs t_us);
  /// Remembers a sample without integrating (before initialise(): the interpolation's left end).
  void primeSample(const hal::ImuSample& sample);

  /// Fuses a fix taken at the current state time: position, then attitude if it has one.
  UpdateResult updatePosition(const Vec3<S>& p_n_m, double sigma_m);
  UpdateResult updateAttitude(const Quat<S>& q_nb, double sigma_rad);

  const NavState<S>& state() const { return s_.strapdown.state(); }
  /// The fixes' reference point, p_n + R_nb l_b (FilterConfig::fix_lever_arm_b_m), m: what the fixes measure
  /// and the navigator reports; the IMU's position p_n when the lever arm is zero.
  Vec3<S> referencePositionN() const { return referencePositionN(state()); }
  Vec3<S> referencePositionN(const NavState<S>& x) const;
  const ImuCorrections<S>& corrections() const { return s_.strapdown.corrections(); }
  /// The covariance with the pending block propagated (a copy: the filter's own is advanced lazily).
  Mat15<S> covariance() const;
  /// The horizontal 95 % radius of the position error, m (horizontal_radius.hpp), times radiusScale():
  /// from the covariance as last propagated with the pending block's δp += T δv (cheap enough for every
  /// sample); negative before initialise().
  S horizontalRadius95M() const;
  /// The factor of the reported radius over the covariance's: FilterConfig::radius_scale times the scale λ
  /// learnt from the fixes (1 while radius_learning_fixes is 0).
  S radiusScale() const { return static_cast<S>(config_.radius_scale) * core::radiusScale(s_.radius); }
  /// The nominal state and the covariance's diagonal against the integrity limits (integrity.hpp): cheap
  /// enough for every sample (the covariance as last propagated, at most one block behind).
  IntegrityFault integrity(const IntegrityLimits& limits) const;
  const FilterConfig& config() const { return config_; }
  /// An aiding source's counters and last test ratio.
  const AidStatus& aidStatus(AidId id) const { return s_.aid[static_cast<std::size_t>(id)]; }
  /// The walking speed learnt at the fixes (PedestrianConfig::walking_speed), m/s; 0 before any.
  S walkingSpeedMps() const { return s_.pedestrian.walking_speed_mps; }
  /// The walking direction learnt in the body frame (unit), and the fixes that taught it (0: none yet).
  const Vec3<S>& walkingDirectionB() const { return s_.pedestrian.walk_dir_b; }
  std::int32_t walkingDirectionFixes() const { return s_.pedestrian.direction_samples; }
  /// The fixes' learnt variance over their stated one (fix_noise.hpp; 1 until learnt or when off).
  S fixNoiseScale2() const { return s_.fix_noise.scale2; }
  /// Pedestrian updates skipped because the phone rotated faster than max_gyro_rms_radps.
  std::uint32_t pedestrianPaused() const { return s_.pedestrian.paused; }
  /// The carrying mode detected (kUnknown unless PedestrianConfig::by_mode sets anything).
  CarryingMode carryingMode() const { return s_.pedestrian.carrying.mode; }
  /// The gyro's rms rate over the activity window, rad/s (pedestrian constraints on; 0 otherwise).
  S gyroRmsRadps() const { return std::sqrt(s_.pedestrian.gyro_power_radps2); }

  /// A restore point of everything but the configuration. Restoring it into a filter of the same
  /// configuration continues bit for bit as this filter would.
  void save(FilterSnapshot<S>& out) const;
  void restore(const FilterSnapshot<S>& in);

 private:
  void flushBlock();
  void accumulate(const NavState<S>& before, hal::Status st, const hal::ImuSample& sample);
  /// Across a gap, the coasted horizontal position at the walking speed's window velocity (when it has one).
  void coastAtWalkingVelocity(const NavState<S>& before, hal::DurationUs gap_us);
  /// The one update: gates and fuses m through fuseMeasurement, counted in the source's status, and injects.
  template <typename M>
  UpdateResult fuse(AidId id, const M& m, const AidGate& gate);
  void inject(const Vec15<S>& dx);
  /// The attitude to q_nb ± σ and the velocity to its initial σ, both uncorrelated (attitude_reset_on_lockout).
  void resetAttitude(const Quat<S>& q_nb, S sigma_rad);
  void applyPedestrian();
  void symmetrise();

  FilterConfig config_;
  FilterState<S> s_;
  Mat15<S> p_ = Mat15<S>::Zero();
};

}  // namespace irbnav::core
