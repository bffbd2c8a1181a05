#pragma once
/// @file
/// Strapdown propagation of attitude, velocity and position in the local ENU frame: the paper's eq. 1
/// (attitude from the drift-corrected gyro) and eq. 2 (velocity and position from the bias-corrected
/// accelerometer rotated to the navigation frame, plus gravity) of Dabove, Ghinamo and Lingua (2015),
/// discretised to higher order as documented in docs/decisions/0003-strapdown-discretisation.md:
///
///   q_k = q_{k-1} ⊗ Exp(Δθ)                         exact exponential of the coning-corrected increment
///   v_k = v_{k-1} + C_nb(q_{k-1}) Δv_b + g_n Δt      Δv_b with rotation and sculling compensation
///   p_k = p_{k-1} + v_{k-1} Δt + C_nb(q_{k-1}) Δs_b + g_n Δt²/2      (kPolynomial, default)
///   p_k = p_{k-1} + (v_{k-1} + v_k) Δt / 2                           (kTrapezoidal)
///
/// Rate samples are modelled as linear in time between two samples; increment samples as constant-rate
/// over their interval, with the two-sample coning and sculling corrections of adjacent increments.
/// The accelerometer bias and gyro drift (body frame) are subtracted from the samples before integration.
/// Time base: int64 µs (hal/time.hpp); Δt is formed from integer differences, so no time drifts in float.
/// Templated on the scalar; float and double are instantiated in strapdown.cpp.
/// Never allocates, never throws, never reads a clock: the value type can be copied as a checkpoint.

#include <cstdint>

#include "irbnav/core/gravity.hpp"
#include "irbnav/core/nav_state.hpp"
#include "irbnav/core/types.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/status.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

enum class PositionIntegration : std::uint8_t {
  kPolynomial,   ///< Double integral of the linear sample model (exact for constant body f and ω).
  kTrapezoidal,  ///< Mean of the velocities at both ends (exact for constant navigation-frame acceleration).
};

struct StrapdownConfig {
  GravityConfig gravity{};
  PositionIntegration position = PositionIntegration::kPolynomial;
  hal::DurationUs max_gap_us = 200'000;  ///< Longer sample spacing is a gap: not integrated across.
  /// Across a gap (an unplug, a dropped stretch) the position coasts at the last velocity for up to this
  /// long, attitude and velocity held; the rest of a longer gap is held. 0: held throughout. A walker's
  /// velocity changes little over a second or two; beyond that, coasting can run further off than holding.
  hal::DurationUs max_coast_us = 2'000'000;
};

/// Motion of the body over one interval, expressed in the body frame at the interval's start.
template <typename S>
struct BodyIncrement {
  Vec3<S> dtheta_b_rad = Vec3<S>::Zero();  ///< Rotation vector of body(t1) relative to body(t0).
  Vec3<S> dv_b_mps = Vec3<S>::Zero();      ///< ∫ C_b0b(τ) f(τ) dτ.
  Vec3<S> ds_b_m = Vec3<S>::Zero();        ///< ∫ (Δt - τ) C_b0b(τ) f(τ) dτ (the double integral).
  S dt_s = S(0);
};

/// What a step computes. kAttitudeOnly advances the attitude alone (position and velocity are held, stale):
/// the drift estimator's iterations need nothing else. kBiasSensitivity also carries ∂v/∂b_a and ∂p/∂b_a,
/// the exact response of velocity and position to the accelerometer bias for the attitude sequence being
/// integrated (the step is affine in the bias), which the velocity/bias estimator's 6×6 system needs.
enum class StrapdownOutputs : std::uint8_t { kFull, kAttitudeOnly, kBiasSensitivity };

/// ∂v_n/∂b_a (m/s per m/s²) and ∂p_n/∂b_a (m per m/s²) since the last clearBiasSensitivity(), where b_a
/// is the body-frame bias subtracted from the accelerometer: v(b) = v(0) + dv_db · b, p likewise.
template <typename S>
struct BiasSensitivity {
  Mat3<S> dv_db = Mat3<S>::Zero();
  Mat3<S> dp_db = Mat3<S>::Zero();
};

/// The rotation-vector increment of linear rates over dt_s (Bortz coning term): the Δθ of incrementFromRates.
template <typename S>
Vec3<S> rotationFromRates(const Vec3<S>& omega0_radps, const Vec3<S>& omega1_radps, S dt_s);

/// Increment from rates at both ends of an interval, rates linear in between (bias-corrected inputs).
template <typename S>
BodyIncrement<S> incrementFromRates(const Vec3<S>& omega0_radps, const Vec3<S>& f0_mps2,
                                    const Vec3<S>& omega1_radps, const Vec3<S>& f1_mps2, S dt_s);

/// Increment from device increments (∫ω dt, ∫f dt) over dt_s; prev_* are the adjacent previous interval's
/// increments for the two-sample coning and sculling terms, or null when there is none.
template <typename S>
BodyIncrement<S> incrementFromDeltas(const Vec3<S>& dtheta_rad, const Vec3<S>& dv_mps, S dt_s,
                                     const Vec3<S>* prev_dtheta_rad, const Vec3<S>* prev_dv_mps);

/// One propagation of the navigation state by an increment; t_end_us becomes the new state time.
template <typename S>
NavState<S> propagate(const NavState<S>& state, const BodyIncrement<S>& inc, const Vec3<S>& g_n_mps2,
                      PositionIntegration position, hal::TimeUs t_end_us);

template <typename S>
class Strapdown {
 public:
  explicit Strapdown(const StrapdownConfig& config = StrapdownConfig{});

  /// Sets the navigation state. The sample memory is kept when the new time lies at or after the
  /// remembered sample (so a reset between two samples still interpolates), and dropped otherwise.
  void reset(const NavState<S>& state);
  void setCorrections(const ImuCorrections<S>& corrections) { corrections_ = corrections; }
  /// Drops the remembered sample: the next rate sample primes (or is held constant back to the state time).
  void forgetSamples() { has_prev_ = false; }
  /// Chooses what each step computes (default kFull; a copy keeps the choice).
  void setOutputs(StrapdownOutputs outputs) { outputs_ = outputs; }
  StrapdownOutputs outputs() const { return outputs_; }
  /// Restarts the bias sensitivity at zero (kBiasSensitivity only advances it; reset() keeps it).
  void clearBiasSensitivity() { sensitivity_ = BiasSensitivity<S>{}; }
  const BiasSensitivity<S>& biasSensitivity() const { return sensitivity_; }

  /// Propagates to sample.t_meas_us and remembers the sample. Returns kOk; kPrimed when the sample only
  /// seeded the memory (first sample, or one at the state's own time); kTimeNotIncreasing (ignored);
  /// kInvalidSample (ignored); kGap (not integrated across: the state time jumps to the sample's, the
  /// position coasts at the last velocity for up to max_coast_us, the rest is held, and the caller counts it).
  hal::Status step(const hal::ImuSample& sample);

  /// Propagates to t_end_us in (state time, next.t_meas_us], interpolating between the remembered sample
  /// and `next`, without consuming `next` (used to stop exactly at a fix's capture time).
  hal::Status stepTo(const hal::ImuSample& next, hal::TimeUs t_end_us);

  const NavState<S>& state() const { return state_; }
  const ImuCorrections<S>& corrections() const { return corrections_; }
  const StrapdownConfig& config() const { return config_; }
  /// Gravity vector in ENU, m/s² (0, 0, -g).
  const Vec3<S>& gravityN() const { return g_n_mps2_; }

 private:
  hal::Status integrate(const hal::ImuSample& next, hal::TimeUs t_end_us);
  hal::Status integrateRate(const hal::ImuSample& next, hal::TimeUs t_end_us);
  hal::Status integrateIncrement(const hal::ImuSample& next, hal::TimeUs t_end_us);
  void remember(const hal::ImuSample& sample);
  void advanceSensitivity(const Mat3<S>& j_dv, const Mat3<S>& j_ds, S dt_s);
  hal::Status coastAcrossGap(hal::TimeUs t_end_us);

  StrapdownConfig config_;
  StrapdownOutputs outputs_ = StrapdownOutputs::kFull;
  BiasSensitivity<S> sensitivity_{};
  Vec3<S> g_n_mps2_;
  NavState<S> state_{};
  ImuCorrections<S> corrections_{};
  // The previous sample, raw (uncorrected): rate → (ω, f); increment → (Δθ, Δv, dt).
  bool has_prev_ = false;
  hal::ImuKind prev_kind_ = hal::ImuKind::kRate;
  hal::TimeUs prev_t_us_ = hal::kTimeUnknownUs;
  hal::DurationUs prev_dt_us_ = 0;
  Vec3<S> prev_gyro_ = Vec3<S>::Zero();
  Vec3<S> prev_accel_ = Vec3<S>::Zero();
};

/// True when every field the sample's kind uses is finite (and dt_us > 0 for increments).
bool isValidSample(const hal::ImuSample& sample);

}  // namespace irbnav::core
