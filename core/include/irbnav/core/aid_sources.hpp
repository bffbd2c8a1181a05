#pragma once
/// @file
/// The error-state filter's aiding sources (error_state_filter.hpp), each a small unit that turns what it
/// knows into a measurement of the error state for the one gated Joseph-form update (measurement_update.hpp),
/// with its own gate; docs/eskf.md has what each does on the real walks.
///   position fix:  H = [I 0 0 0 0], r = p_fix - p̂_n, σ = max(σ_fix, min_sigma_pos_m), χ² gate;
///   attitude fix:  H = [0 0 I 0 0], r = Log(q_fix ⊗ q̂_nb⁻¹) (the navigation-frame attitude error, Solà
///                  §7.2), σ = max(σ_fix, min_sigma_att_rad), χ² gate;
///   level walking: h δx = δv_u, r = -v̂_u, σ = vertical_sigma_mps (a floor, no stairs), no gate;
///   walking speed: h δx = (v̂_h / |v̂_h|) · δv_h, r = s - |v̂_h|, σ = speed_sigma_mps, no gate, s learnt at
///                  the position fixes (learnWalkingSpeed); only once 3 are in and while |v̂_h| > 0.2 m/s.
/// The pedestrian sources share a schedule (every period_us of prediction) and an activity check: while the
/// gyro's rms rate exceeds max_gyro_rms_radps the phone is swinging in the hand, and both pause (counted).
/// All state is plain (PedestrianState: part of the filter's state and checkpoints). Never allocates.

#include <array>
#include <cstdint>

#include "irbnav/core/filter_config.hpp"
#include "irbnav/core/measurement_update.hpp"
#include "irbnav/core/nav_state.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::core {

/// The aiding sources, indexing the filter's AidStatus array.
enum class AidId : std::uint8_t { kPositionFix, kAttitudeFix, kLevelWalking, kWalkingSpeed };
inline constexpr std::size_t kAidCount = 4;
/// A source's name, for reports ("position-fix", ...).
const char* aidName(AidId id);

/// The pedestrian sources' memory.
template <typename S>
struct PedestrianState {
  hal::DurationUs since_update_us = 0;  ///< Prediction since the last pedestrian update.
  S walking_speed_mps = S(0);           ///< Learnt at the fixes.
  S gyro_power_radps2 = S(0);           ///< |ω|², exponential mean over activity_tau_us.
  std::uint32_t paused = 0;             ///< Updates skipped for a swinging phone.
  std::int32_t speed_samples = 0;       ///< Fixes that taught the walking speed.
};

AidGate positionFixGate(const FilterConfig& c);
AidGate attitudeFixGate(const FilterConfig& c);

template <typename S>
BlockMeasurement<S> positionFixMeasurement(const NavState<S>& x, const Vec3<S>& p_n_m, double sigma_m,
                                           const FilterConfig& c);
template <typename S>
BlockMeasurement<S> attitudeFixMeasurement(const NavState<S>& x, const Quat<S>& q_nb, double sigma_rad,
                                           const FilterConfig& c);

/// Whether the pedestrian sources run at all.
inline bool pedestrianOn(const PedestrianConfig& pc) { return pc.level_walking || pc.walking_speed; }
/// Feeds the activity check with one integrated interval (the sample's raw rate: the bias is far below
/// the threshold) and advances the schedule; true when the pedestrian updates are due.
template <typename S>
bool pedestrianDue(PedestrianState<S>& ped, const hal::ImuSample& sample, hal::DurationUs dt_us,
                   const PedestrianConfig& pc);
/// False (and counted) while the phone swings.
template <typename S>
bool pedestrianSteady(PedestrianState<S>& ped, const PedestrianConfig& pc);

template <typename S>
RowMeasurement<S> levelWalkingMeasurement(const NavState<S>& x, const PedestrianConfig& pc);
/// False when the source has nothing to say (speed not learnt yet, or standing).
template <typename S>
bool walkingSpeedMeasurement(const NavState<S>& x, const PedestrianState<S>& ped, const PedestrianConfig& pc,
                             RowMeasurement<S>& out);
/// After a fused position fix: learns the walking speed from the filter's own horizontal speed, when its
/// horizontal velocity σ (from the covariance p) is below speed_learning_max_sigma_mps.
template <typename S>
void learnWalkingSpeed(const NavState<S>& x, const Mat15<S>& p, PedestrianState<S>& ped, const PedestrianConfig& pc);

}  // namespace irbnav::core
