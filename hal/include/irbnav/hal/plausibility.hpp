#pragma once
/// @file
/// Plausibility: what no sensor and no fix can produce, written once (docs/formats.md, "Plausibility
/// limits"). Every input door checks here and counts each refusal by its reason: the GX3-35 driver and the
/// phone readers (IMU samples beyond their sensor's range), irbnav's CSV readers, the fix link, the fix
/// queue and the core's sample recording (the widest limits, the last line of defence).
///
/// IMU sample: every field in use finite; |each axis of f_b| ≤ accel_max_mps2 and |each axis of ω_b| ≤
///   gyro_max_radps (an increment sample: |Δv| ≤ accel_max · dt and |Δθ| ≤ gyro_max · dt, dt in (0, 1 s]);
///   t_meas_us within ±kTimeLimitUs.
/// Fix: every field finite; t_meas_us and t_rx_us within ±kTimeLimitUs; each position axis within
///   ±max_position_m of the ENU origin (the working area); σ_pos 0 (not given) or in [1 mm, 1 km]; σ_att 0
///   (not given) or in [0.01°, 90°]; a quaternion within kQuatNormTolerance of unit norm (renormalised by the
///   reader or the queue). Arrival before capture and the latency are the fix queue's policy, not here.
/// Times: within ±2^52 µs (142 years) any time is exact as a double, and any difference of two such times
/// fits both an int64 and a double exactly, so nothing downstream can overflow.
/// Pure functions of plain values: never allocate, never throw.

#include <array>
#include <cmath>
#include <cstdint>

#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::hal {

inline constexpr TimeUs kTimeLimitUs = TimeUs{1} << 52;
/// A time on irbnav's time base that nothing downstream can overflow with (kTimeUnknownUs is not one).
constexpr bool isPlausibleTime(TimeUs t_us) { return t_us >= -kTimeLimitUs && t_us <= kTimeLimitUs; }

inline constexpr double kStandardGravityMps2 = 9.80665;
inline constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

/// A sensor's full-scale range, per axis.
struct ImuLimits {
  double accel_max_mps2 = 0.0;
  double gyro_max_radps = 0.0;
};

/// The 3DM-GX3-35's widest range options: ±18 g and ±1200 °/s.
inline constexpr ImuLimits kGx3ImuRange{18.0 * kStandardGravityMps2, 1200.0 * kRadPerDeg};
/// A phone's MEMS: ±16 g and ±35 rad/s (2000 °/s).
inline constexpr ImuLimits kPhoneImuRange{16.0 * kStandardGravityMps2, 35.0};
/// Any sensor irbnav reads (an IMU CSV names no sensor; the core's own check): the union of the two.
inline constexpr ImuLimits kAnyImuRange{18.0 * kStandardGravityMps2, 35.0};
/// Readings a little beyond full scale are still readings (a sensor's range is nominal); beyond this factor
/// they are not.
inline constexpr double kDefaultRangeMargin = 1.1;
/// The longest interval an increment sample may span.
inline constexpr DurationUs kMaxIncrementUs = kUsPerS;

constexpr ImuLimits withMargin(const ImuLimits& range, double margin) {
  return ImuLimits{range.accel_max_mps2 * margin, range.gyro_max_radps * margin};
}

enum class ImuCheck : std::uint8_t {
  kPlausible = 0,
  kNonFinite,        ///< A NaN or infinite field in use.
  kTimeOutOfRange,   ///< t_meas_us unknown or beyond ±kTimeLimitUs.
  kBadInterval,      ///< An increment's dt_us not in (0, kMaxIncrementUs], or an unknown kind.
  kAccelBeyondRange,
  kGyroBeyondRange,
  kCount,
};

constexpr const char* imuCheckName(ImuCheck c) {
  switch (c) {
    case ImuCheck::kPlausible: return "plausible";
    case ImuCheck::kNonFinite: return "non-finite";
    case ImuCheck::kTimeOutOfRange: return "time-out-of-range";
    case ImuCheck::kBadInterval: return "bad-interval";
    case ImuCheck::kAccelBeyondRange: return "accel-beyond-range";
    case ImuCheck::kGyroBeyondRange: return "gyro-beyond-range";
    case ImuCheck::kCount: break;
  }
  return "unknown";
}

namespace detail {
inline bool allFinite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
inline bool withinAbs(const std::array<double, 3>& v, double max) {
  return std::fabs(v[0]) <= max && std::fabs(v[1]) <= max && std::fabs(v[2]) <= max;
}
}  // namespace detail

/// The values alone (a driver that counts untimed samples on its own).
inline ImuCheck checkImuValues(const ImuSample& s, const ImuLimits& limits) {
  if (s.kind == ImuKind::kRate) {
    if (!detail::allFinite(s.f_b_mps2) || !detail::allFinite(s.omega_b_radps)) return ImuCheck::kNonFinite;
    if (!detail::withinAbs(s.f_b_mps2, limits.accel_max_mps2)) return ImuCheck::kAccelBeyondRange;
    if (!detail::withinAbs(s.omega_b_radps, limits.gyro_max_radps)) return ImuCheck::kGyroBeyondRange;
    return ImuCheck::kPlausible;
  }
  if (s.kind != ImuKind::kIncrement || s.dt_us <= 0 || s.dt_us > kMaxIncrementUs) return ImuCheck::kBadInterval;
  if (!detail::allFinite(s.dv_b_mps) || !detail::allFinite(s.dtheta_b_rad)) return ImuCheck::kNonFinite;
  const double dt_s = durationToSeconds(s.dt_us);
  if (!detail::withinAbs(s.dv_b_mps, limits.accel_max_mps2 * dt_s)) return ImuCheck::kAccelBeyondRange;
  if (!detail::withinAbs(s.dtheta_b_rad, limits.gyro_max_radps * dt_s)) return ImuCheck::kGyroBeyondRange;
  return ImuCheck::kPlausible;
}

/// The time, then the values.
inline ImuCheck checkImuSample(const ImuSample& s, const ImuLimits& limits) {
  if (!isPlausibleTime(s.t_meas_us)) return ImuCheck::kTimeOutOfRange;
  return checkImuValues(s, limits);
}

/// One reading of one sensor axis triple (a phone's accelerometer or gyroscope, before the merge).
inline bool withinRange(const std::array<double, 3>& v, double max) {
  return detail::allFinite(v) && detail::withinAbs(v, max);
}

/// Quaternion norms within this of 1 are renormalised; beyond it the quaternion is refused (fixes,
/// reference and trajectory files, the device's attitude).
inline constexpr double kQuatNormTolerance = 1e-2;

/// |q| of (w, x, y, z), and whether it is within kQuatNormTolerance of 1 (false for a non-finite one).
inline bool isUnitQuaternion(const std::array<double, 4>& q, double* norm = nullptr) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (norm != nullptr) *norm = n;
  // isfinite first: an ordered comparison with a NaN raises FE_INVALID.
  return std::isfinite(n) && std::fabs(n - 1.0) <= kQuatNormTolerance;
}

/// A horizontal 95 % radius (a trajectory's r95_m, the solution stream's), m: finite, ≥ 0 and within
/// 1,000 km. The estimators' integrity limits (a covariance within 10 km) keep a real one far below.
inline constexpr double kMaxRadiusM = 1e6;
inline bool isPlausibleRadius(double r_m) { return std::isfinite(r_m) && r_m >= 0.0 && r_m <= kMaxRadiusM; }

/// The widest working area, m: an ENU position axis beyond ± this of the origin is no place on Earth's surface
/// (a reference trajectory's rows, a trajectory's, and the most `--working-area-km` widens the fixes' limit to).
inline constexpr double kMaxWorkingAreaM = 2e7;
/// The fastest velocity axis a trajectory file may state, m/s: far beyond any vehicle's (the estimators'
/// integrity check stops a tracked state at 100 m/s).
inline constexpr double kMaxSpeedMps = 1e4;

struct FixLimits {
  double max_position_m = 100'000.0;  ///< Working area: each ENU axis within ± this of the origin.
  double min_sigma_pos_m = 1e-3, max_sigma_pos_m = 1e3;
  double min_sigma_att_rad = 0.01 * kRadPerDeg, max_sigma_att_rad = 90.0 * kRadPerDeg;
};

enum class FixCheck : std::uint8_t {
  kPlausible = 0,
  kNonFinite,
  kTimeOutOfRange,   ///< A capture or arrival time unknown or beyond ±kTimeLimitUs.
  kOutsideArea,      ///< A position axis beyond ±max_position_m.
  kSigmaOutOfRange,  ///< A σ given (non-zero) outside its interval, or negative.
  kBadQuaternion,    ///< |q| off 1 by more than kQuatNormTolerance.
  kCount,
};

constexpr const char* fixCheckName(FixCheck c) {
  switch (c) {
    case FixCheck::kPlausible: return "plausible";
    case FixCheck::kNonFinite: return "non-finite";
    case FixCheck::kTimeOutOfRange: return "time-out-of-range";
    case FixCheck::kOutsideArea: return "outside-area";
    case FixCheck::kSigmaOutOfRange: return "sigma-out-of-range";
    case FixCheck::kBadQuaternion: return "bad-quaternion";
    case FixCheck::kCount: break;
  }
  return "unknown";
}

/// A σ that is 0 (not given) or within [lo, hi].
inline bool sigmaInRange(double sigma, double lo, double hi) { return sigma == 0.0 || (sigma >= lo && sigma <= hi); }

inline FixCheck checkFix(const AbsoluteFix& f, const FixLimits& limits) {
  if (!isPlausibleTime(f.t_meas_us) || !isPlausibleTime(f.t_rx_us)) return FixCheck::kTimeOutOfRange;
  if (!detail::allFinite(f.p_n_m) || !std::isfinite(f.sigma_pos_m) || !std::isfinite(f.sigma_att_rad)) {
    return FixCheck::kNonFinite;
  }
  if (f.has_attitude) {
    for (double x : f.q_nb) {
      if (!std::isfinite(x)) return FixCheck::kNonFinite;
    }
  }
  if (!detail::withinAbs(f.p_n_m, limits.max_position_m)) return FixCheck::kOutsideArea;
  if (!sigmaInRange(f.sigma_pos_m, limits.min_sigma_pos_m, limits.max_sigma_pos_m)) return FixCheck::kSigmaOutOfRange;
  if (f.has_attitude && !sigmaInRange(f.sigma_att_rad, limits.min_sigma_att_rad, limits.max_sigma_att_rad)) {
    return FixCheck::kSigmaOutOfRange;
  }
  if (f.has_attitude && !isUnitQuaternion(f.q_nb)) return FixCheck::kBadQuaternion;
  return FixCheck::kPlausible;
}

}  // namespace irbnav::hal
