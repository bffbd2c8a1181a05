#pragma once
/// @file
/// The error-state filter's aiding sources (error_state_filter.hpp), each a small unit that turns what it
/// knows into a measurement of the error state for the one gated Joseph-form update (measurement_update.hpp),
/// with its own gate; docs/eskf.md has what each does on the real walks.
///   position fix:  H = [I 0 0 0 0], r = p_fix - p̂_n, σ = max(σ_fix, min_sigma_pos_m), χ² gate;
///   attitude fix:  H = [0 0 I 0 0], r = Log(q_fix ⊗ q̂_nb⁻¹) (the navigation-frame attitude error, Solà
///                  §7.2), σ = max(σ_fix, min_sigma_att_rad), χ² gate;
///   level walking: h δx = δv_u, r = -v̂_u, σ = vertical_sigma_mps (a floor, no stairs), no gate;
///   walking speed: h δx = (v̄_h / |v̄_h|) · δv_h, r = s - |v̄_h|, σ = speed_sigma_mps, no gate, s learnt at
///                  the position fixes (learnWalkingSpeed); only once 3 are in and while |v̄_h| > 0.2 m/s.
///                  v̄_h is the instantaneous v̂_h, or (speed_window_us > 0) the mean velocity over the
///                  window: the propagation's travel over its pedestrian periods (fixes and other updates
///                  excluded) divided by their length, its error taken as δv_h's (the error constant over
///                  the window: each injected δv_h is added to the travel of every period in it);
///   standstill:    H = [0 I 0 0 0], r = -v̂_n, σ = standstill_sigma_mps, no gate, while the specific force's
///                  magnitude is steady (standing: no steps), whatever the phone's rotation.
///   walking direction: w = the horizontal part of R̂_nb d_b (d_b the walking direction learnt in the body
///                  frame, learnWalkingDirection), over the window like v̄_h or instantaneous; the velocity
///                  across it, c = (w × v̄_h)_u / |w|, is 0: r = -c, h δx = (-w_y δv_x + w_x δv_y -
///                  (w · v̄_h) δθ_u) / |w| (δw = δθ × w, the navigation-frame attitude error, Solà §7.2;
///                  its tilt part left out), σ = direction_sigma_mps, no gate; once 3 fixes taught d_b,
///                  while |w| > 0.3 (d_b not turned vertical) and the walker does not stand.
/// The pedestrian sources share a schedule (every period_us of prediction) and an activity check: while the
/// gyro's rms rate exceeds max_gyro_rms_radps the phone is swinging in the hand, and the walking sources
/// pause (counted); standstill is checked first, and a standing walker gets no walking-speed update.
/// When PedestrianConfig::by_mode sets anything, the carrying mode is detected from every sample
/// (carrying_mode.hpp) and the standstill's threshold and the walking speed's and direction's σ are the
/// detected mode's (0: the source is off in that mode).
/// All state is plain (PedestrianState: part of the filter's state and checkpoints). Never allocates.

#include <array>
#include <cstdint>

#include "irbnav/core/carrying_mode.hpp"
#include "irbnav/core/filter_config.hpp"
#include "irbnav/core/measurement_update.hpp"
#include "irbnav/core/nav_state.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::core {

/// The aiding sources, indexing the filter's AidStatus array.
enum class AidId : std::uint8_t {
  kPositionFix,
  kAttitudeFix,
  kLevelWalking,
  kWalkingSpeed,
  kStandstill,
  kWalkingDirection
};
inline constexpr std::size_t kAidCount = 6;
/// A source's name, for reports ("position-fix", ...).
const char* aidName(AidId id);

/// The most pedestrian periods the walking speed's window holds (1 s at 250 ms).
inline constexpr int kSpeedWindowSlots = 4;

/// The pedestrian sources' memory.
template <typename S>
struct PedestrianState {
  using Travel = Eigen::Matrix<S, 2, kSpeedWindowSlots>;
  Travel travel_n_m = Travel::Zero();              ///< Horizontal travel of the last periods (ring).
  Eigen::Matrix<S, 2, 1> travel_now_n_m = Eigen::Matrix<S, 2, 1>::Zero();  ///< Of the current period.
  std::int8_t travel_head = 0;                     ///< The slot the next period goes into.
  std::int8_t travel_filled = 0;
  hal::DurationUs since_update_us = 0;  ///< Prediction since the last pedestrian update.
  S walking_speed_mps = S(0);           ///< Learnt at the fixes.
  S gyro_power_radps2 = S(0);           ///< |ω|², exponential mean over activity_tau_us.
  std::uint32_t paused = 0;             ///< Updates skipped for a swinging phone.
  std::int32_t speed_samples = 0;       ///< Fixes that taught the walking speed.
  S accel_mean_mps2 = S(0);             ///< |f|, exponential mean over standstill_tau_us (standstill on).
  S accel_var_mps4 = S(-1);             ///< Its variance about that mean; < 0 before the first sample.
  Travel heading_n = Travel::Zero();    ///< Σ dt · (R̂_nb d_b)_h of the last periods, s (ring, as travel).
  Eigen::Matrix<S, 2, 1> heading_now_n = Eigen::Matrix<S, 2, 1>::Zero();  ///< Of the current period.
  Vec3<S> walk_dir_b = Vec3<S>::Zero();  ///< The walking direction in the body frame (unit), learnt.
  std::int32_t direction_samples = 0;    ///< Fixes that taught it.
  CarryingModeWindow<S> carrying{};      ///< The carrying mode's window (PedestrianConfig::by_mode set).
};

/// Whether any carrying mode has constraints of its own (then the mode is detected).
bool modesOn(const PedestrianConfig& pc);
/// by_mode's index of a mode; -1 for kUnknown.
int modeIndex(CarryingMode m);
/// The value the detected mode gives the field (by_mode), or `base` while the mode is unknown or leaves
/// the field (< 0).
template <typename S>
double modeValue(const PedestrianState<S>& ped, const PedestrianConfig& pc, float ModeConstraints::*field,
                 double base);

AidGate positionFixGate(const FilterConfig& c);
AidGate attitudeFixGate(const FilterConfig& c);

template <typename S>
BlockMeasurement<S> positionFixMeasurement(const NavState<S>& x, const Vec3<S>& p_n_m, double sigma_m,
                                           const FilterConfig& c);
template <typename S>
BlockMeasurement<S> attitudeFixMeasurement(const NavState<S>& x, const Quat<S>& q_nb, double sigma_rad,
                                           const FilterConfig& c);

/// Whether the pedestrian sources run at all.
inline bool pedestrianOn(const PedestrianConfig& pc) {
  return pc.level_walking || pc.walking_speed || pc.standstill || pc.walking_direction;
}
/// The number of periods in the walking speed's window (0: instantaneous speed).
int speedWindowSlots(const PedestrianConfig& pc);
/// Adds one propagation step's horizontal travel to the current period (speed window on).
template <typename S>
void addTravel(PedestrianState<S>& ped, const Vec3<S>& dp_n_m, const PedestrianConfig& pc);
/// Adds one propagation step's walking direction, dt · (R_nb d_b)_h at the attitude q_nb at its start
/// (walking direction on, d_b learnt, speed window on).
template <typename S>
void addHeading(PedestrianState<S>& ped, const Quat<S>& q_nb, S dt_s, const PedestrianConfig& pc);
/// Turns the window's summed walking directions with a heading correction δθ_u, rad.
template <typename S>
void correctHeading(PedestrianState<S>& ped, S dtheta_u_rad);
/// Empties the window (after a gap in the samples: the coasted travel was not measured).
template <typename S>
void clearTravel(PedestrianState<S>& ped) {
  ped.travel_n_m.setZero();
  ped.travel_now_n_m.setZero();
  ped.heading_n.setZero();
  ped.heading_now_n.setZero();
  ped.travel_head = 0;
  ped.travel_filled = 0;
}
/// An injected velocity correction, as if it had held over the window (speed window on).
template <typename S>
void correctTravel(PedestrianState<S>& ped, const Vec3<S>& dv_n_mps, const PedestrianConfig& pc);
/// The mean horizontal velocity over the full window, m/s; false without a window or until it has filled.
template <typename S>
bool walkingVelocity(const PedestrianState<S>& ped, const PedestrianConfig& pc, Eigen::Matrix<S, 2, 1>& v);
/// Feeds the activity check with one integrated interval (the sample's raw rate: the bias is far below
/// the threshold) and advances the schedule; true when the pedestrian updates are due.
template <typename S>
bool pedestrianDue(PedestrianState<S>& ped, const hal::ImuSample& sample, hal::DurationUs dt_us,
                   const PedestrianConfig& pc);
/// True while the walker stands (standstill on, the specific force's magnitude steady).
template <typename S>
bool standing(const PedestrianState<S>& ped, const PedestrianConfig& pc);
template <typename S>
BlockMeasurement<S> standstillMeasurement(const NavState<S>& x, const PedestrianConfig& pc);
/// False (and counted) while the phone swings.
template <typename S>
bool pedestrianSteady(PedestrianState<S>& ped, const PedestrianConfig& pc);

template <typename S>
RowMeasurement<S> levelWalkingMeasurement(const NavState<S>& x, const PedestrianConfig& pc);
/// False when the source has nothing to say (speed not learnt yet, or standing).
template <typename S>
bool walkingSpeedMeasurement(const NavState<S>& x, const PedestrianState<S>& ped, const PedestrianConfig& pc,
                             RowMeasurement<S>& out);
/// False when the source has nothing to say (direction not learnt yet, window not full, d_b turned vertical).
template <typename S>
bool walkingDirectionMeasurement(const NavState<S>& x, const PedestrianState<S>& ped, const PedestrianConfig& pc,
                                 RowMeasurement<S>& out);
/// After a fused position fix: learns the walking direction in the body frame from the filter's own
/// horizontal velocity (the window's mean, or instantaneous), under learnWalkingSpeed's conditions and above
/// 0.3 m/s.
template <typename S>
void learnWalkingDirection(const NavState<S>& x, const Mat15<S>& p, PedestrianState<S>& ped,
                           const PedestrianConfig& pc);
/// After a fused position fix: learns the walking speed from the filter's own horizontal speed, when its
/// horizontal velocity σ (from the covariance p) is below speed_learning_max_sigma_mps.
template <typename S>
void learnWalkingSpeed(const NavState<S>& x, const Mat15<S>& p, PedestrianState<S>& ped, const PedestrianConfig& pc);

}  // namespace irbnav::core
