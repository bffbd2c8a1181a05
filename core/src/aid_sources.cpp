// The error-state filter's aiding sources (aid_sources.hpp has the measurement models).
#include "irbnav/core/aid_sources.hpp"

#include <cmath>

#include "irbnav/core/so3.hpp"

namespace irbnav::core {

namespace {

constexpr int kP = 0;   // δp rows of the error state
constexpr int kV = 3;   // δv
constexpr int kTh = 6;  // δθ

/// |x|² of one of a sample's readings (raw): the rate itself, or the increment over its interval (the
/// integrated interval dt_us when the sample states none).
double squaredReading(const hal::ImuSample& sample, const std::array<double, 3>& rate,
                      const std::array<double, 3>& increment, hal::DurationUs dt_us) {
  double sum = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double x = sample.kind == hal::ImuKind::kRate
                         ? rate[i]
                         : increment[i] / hal::durationToSeconds(sample.dt_us > 0 ? sample.dt_us : dt_us);
    sum += x * x;
  }
  return sum;
}

/// Feeds the carrying mode's window with the sample's raw specific force and rate.
template <typename S>
void updateMode(PedestrianState<S>& ped, const hal::ImuSample& sample, hal::DurationUs dt_us) {
  Vec3<S> f = toVec3<S>(sample.f_b_mps2);
  Vec3<S> w = toVec3<S>(sample.omega_b_radps);
  if (sample.kind == hal::ImuKind::kIncrement) {
    const S inv_dt = S(1) / static_cast<S>(hal::durationToSeconds(sample.dt_us > 0 ? sample.dt_us : dt_us));
    f = toVec3<S>(sample.dv_b_mps) * inv_dt;
    w = toVec3<S>(sample.dtheta_b_rad) * inv_dt;
  }
  updateCarryingMode(ped.carrying, f, w, dt_us, CarryingModeConfig{});
}

}  // namespace

const char* aidName(AidId id) {
  switch (id) {
    case AidId::kPositionFix: return "position-fix";
    case AidId::kAttitudeFix: return "attitude-fix";
    case AidId::kLevelWalking: return "level-walking";
    case AidId::kWalkingSpeed: return "walking-speed";
    case AidId::kStandstill: return "standstill";
    case AidId::kWalkingDirection: return "walking-direction";
  }
  return "?";
}

AidGate positionFixGate(const FilterConfig& c) {
  return AidGate{c.gate_chi2, c.gate_floor_pos_m, c.gate_lockout, false, c.fix_huber_k};
}
AidGate attitudeFixGate(const FilterConfig& c) {
  return AidGate{c.gate_chi2, c.gate_floor_att_rad, c.gate_lockout, c.attitude_reset_on_lockout, c.fix_huber_k};
}

template <typename S>
BlockMeasurement<S> positionFixMeasurement(const NavState<S>& x, const Vec3<S>& p_n_m, double sigma_m,
                                           const FilterConfig& c) {
  return BlockMeasurement<S>{kP, p_n_m - x.p_n_m, static_cast<S>(std::fmax(sigma_m, c.min_sigma_pos_m))};
}

template <typename S>
BlockMeasurement<S> attitudeFixMeasurement(const NavState<S>& x, const Quat<S>& q_nb, double sigma_rad,
                                           const FilterConfig& c) {
  return BlockMeasurement<S>{kTh, logQuat<S>(q_nb.normalized() * x.q_nb.conjugate()),
                             static_cast<S>(std::fmax(sigma_rad, c.min_sigma_att_rad))};
}

bool modesOn(const PedestrianConfig& pc) {
  for (const ModeConstraints& m : pc.by_mode) {
    if (m.any()) return true;
  }
  return false;
}

int modeIndex(CarryingMode m) {
  switch (m) {
    case CarryingMode::kSteady: return 0;
    case CarryingMode::kAtEar: return 1;
    case CarryingMode::kSwinging: return 2;
    case CarryingMode::kUnknown: break;
  }
  return -1;
}

template <typename S>
double modeValue(const PedestrianState<S>& ped, const PedestrianConfig& pc, float ModeConstraints::*field,
                 double base) {
  const int i = modeIndex(ped.carrying.mode);
  if (i < 0) return base;
  const float v = pc.by_mode[static_cast<std::size_t>(i)].*field;
  return v >= 0.0f ? static_cast<double>(v) : base;
}

int speedWindowSlots(const PedestrianConfig& pc) {
  if (pc.speed_window_us <= 0 || pc.period_us <= 0) return 0;
  const hal::DurationUs n = (pc.speed_window_us + pc.period_us / 2) / pc.period_us;
  return static_cast<int>(n < 1 ? 1 : (n > kSpeedWindowSlots ? kSpeedWindowSlots : n));
}

template <typename S>
void addTravel(PedestrianState<S>& ped, const Vec3<S>& dp_n_m, const PedestrianConfig& pc) {
  if (speedWindowSlots(pc) > 0) ped.travel_now_n_m += dp_n_m.template head<2>();
}

template <typename S>
void correctTravel(PedestrianState<S>& ped, const Vec3<S>& dv_n_mps, const PedestrianConfig& pc) {
  if (speedWindowSlots(pc) == 0) return;
  const Eigen::Matrix<S, 2, 1> dv = dv_n_mps.template head<2>();
  const S period_s = static_cast<S>(hal::durationToSeconds(pc.period_us));
  for (int i = 0; i < ped.travel_filled; ++i) ped.travel_n_m.col(i) += dv * period_s;
  ped.travel_now_n_m += dv * static_cast<S>(hal::durationToSeconds(ped.since_update_us));
}

template <typename S>
void addHeading(PedestrianState<S>& ped, const Quat<S>& q_nb, S dt_s, const PedestrianConfig& pc) {
  if (!pc.walking_direction || ped.direction_samples == 0 || speedWindowSlots(pc) == 0) return;
  ped.heading_now_n += dt_s * (q_nb * ped.walk_dir_b).template head<2>();
}

template <typename S>
void correctHeading(PedestrianState<S>& ped, S dtheta_u_rad) {
  // A heading correction turns every direction summed over the window with it (small angle: w += δθ_u u × w).
  const auto turn = [dtheta_u_rad](Eigen::Matrix<S, 2, 1> w) {
    return Eigen::Matrix<S, 2, 1>(w.x() - dtheta_u_rad * w.y(), w.y() + dtheta_u_rad * w.x());
  };
  for (int i = 0; i < ped.travel_filled; ++i) ped.heading_n.col(i) = turn(ped.heading_n.col(i));
  ped.heading_now_n = turn(ped.heading_now_n);
}

/// The mean horizontal velocity over the full window; false until the window has filled.
template <typename S>
bool walkingVelocity(const PedestrianState<S>& ped, const PedestrianConfig& pc, Eigen::Matrix<S, 2, 1>& v) {
  const int n = speedWindowSlots(pc);
  if (n == 0 || ped.travel_filled < n) return false;
  v = ped.travel_n_m.leftCols(n).rowwise().sum() / static_cast<S>(n * hal::durationToSeconds(pc.period_us));
  return true;
}

template <typename S>
bool pedestrianDue(PedestrianState<S>& ped, const hal::ImuSample& sample, hal::DurationUs dt_us,
                   const PedestrianConfig& pc) {
  if (pc.max_gyro_rms_radps > 0.0) {
    const double w2 = squaredReading(sample, sample.omega_b_radps, sample.dtheta_b_rad, dt_us);
    const S a = static_cast<S>(std::fmin(1.0, static_cast<double>(dt_us) / static_cast<double>(pc.activity_tau_us)));
    ped.gyro_power_radps2 += a * (static_cast<S>(w2) - ped.gyro_power_radps2);
  }
  if (pc.standstill) {
    const S f = static_cast<S>(std::sqrt(squaredReading(sample, sample.f_b_mps2, sample.dv_b_mps, dt_us)));
    if (ped.accel_var_mps4 < S(0)) {
      ped.accel_mean_mps2 = f;
      ped.accel_var_mps4 = S(0);
    } else {
      const S a =
          static_cast<S>(std::fmin(1.0, static_cast<double>(dt_us) / static_cast<double>(pc.standstill_tau_us)));
      const S d = f - ped.accel_mean_mps2;
      ped.accel_mean_mps2 += a * d;
      ped.accel_var_mps4 += a * (d * d - ped.accel_var_mps4);
    }
  }
  if (dt_us > 0 && modesOn(pc)) updateMode(ped, sample, dt_us);
  ped.since_update_us += dt_us;
  if (ped.since_update_us < pc.period_us) return false;
  ped.since_update_us = 0;
  const int n = speedWindowSlots(pc);
  if (n > 0) {
    ped.travel_n_m.col(ped.travel_head) = ped.travel_now_n_m;
    ped.travel_now_n_m.setZero();
    ped.heading_n.col(ped.travel_head) = ped.heading_now_n;
    ped.heading_now_n.setZero();
    ped.travel_head = static_cast<std::int8_t>((ped.travel_head + 1) % n);
    if (ped.travel_filled < n) ++ped.travel_filled;
  }
  return true;
}

template <typename S>
bool standing(const PedestrianState<S>& ped, const PedestrianConfig& pc) {
  const double std = modeValue(ped, pc, &ModeConstraints::standstill_accel_std_mps2, pc.standstill_accel_std_mps2);
  return pc.standstill && ped.accel_var_mps4 >= S(0) && ped.accel_var_mps4 < static_cast<S>(std * std);
}

template <typename S>
BlockMeasurement<S> standstillMeasurement(const NavState<S>& x, const PedestrianConfig& pc) {
  return BlockMeasurement<S>{kV, -x.v_n_mps, static_cast<S>(pc.standstill_sigma_mps)};
}

template <typename S>
bool pedestrianSteady(PedestrianState<S>& ped, const PedestrianConfig& pc) {
  if (pc.max_gyro_rms_radps > 0.0 &&
      ped.gyro_power_radps2 > static_cast<S>(pc.max_gyro_rms_radps * pc.max_gyro_rms_radps)) {
    ++ped.paused;  // a swinging phone: its velocity is not the walker's
    return false;
  }
  return true;
}

template <typename S>
RowMeasurement<S> levelWalkingMeasurement(const NavState<S>& x, const PedestrianConfig& pc) {
  RowMeasurement<S> m;
  m.h(kV + 2) = S(1);
  m.r = -x.v_n_mps.z();
  m.sigma = static_cast<S>(pc.vertical_sigma_mps);
  return m;
}

template <typename S>
bool walkingSpeedMeasurement(const NavState<S>& x, const PedestrianState<S>& ped, const PedestrianConfig& pc,
                             RowMeasurement<S>& out) {
  if (ped.speed_samples < 3) return false;
  Eigen::Matrix<S, 2, 1> v = x.v_n_mps.template head<2>();
  if (speedWindowSlots(pc) > 0 && !walkingVelocity(ped, pc, v)) return false;
  const S speed = v.norm();
  if (!(speed > S(0.2))) return false;  // standing: no direction to constrain along
  out.h.setZero();
  out.h(kV) = v.x() / speed;
  out.h(kV + 1) = v.y() / speed;
  out.r = ped.walking_speed_mps - speed;
  out.sigma = static_cast<S>(modeValue(ped, pc, &ModeConstraints::speed_sigma_mps, pc.speed_sigma_mps));
  return true;
}

/// The horizontal velocity a fused fix teaches the walking speed and direction with (the window's mean, or
/// the instantaneous one); false while the filter's horizontal velocity σ is above the learning guard.
template <typename S>
bool teachingVelocity(const NavState<S>& x, const Mat15<S>& p, const PedestrianState<S>& ped,
                      const PedestrianConfig& pc, Eigen::Matrix<S, 2, 1>& v_h) {
  const S sigma_vh = std::sqrt(std::fmax(p(kV, kV), p(kV + 1, kV + 1)));
  if (!(sigma_vh < static_cast<S>(pc.speed_learning_max_sigma_mps))) return false;
  v_h = x.v_n_mps.template head<2>();
  return speedWindowSlots(pc) == 0 || walkingVelocity(ped, pc, v_h);
}

template <typename S>
bool walkingDirectionMeasurement(const NavState<S>& x, const PedestrianState<S>& ped, const PedestrianConfig& pc,
                                 RowMeasurement<S>& out) {
  if (ped.direction_samples < 3) return false;
  Eigen::Matrix<S, 2, 1> v = x.v_n_mps.template head<2>();
  Eigen::Matrix<S, 2, 1> w = (x.q_nb * ped.walk_dir_b).template head<2>();
  const int n = speedWindowSlots(pc);
  if (n > 0) {
    if (!walkingVelocity(ped, pc, v)) return false;
    w = ped.heading_n.leftCols(n).rowwise().sum() / static_cast<S>(n * hal::durationToSeconds(pc.period_us));
  }
  const S w_norm = w.norm();
  if (!(w_norm > S(0.3))) return false;  // d_b turned near the vertical: no horizontal direction
  out.h.setZero();
  out.h(kV) = -w.y() / w_norm;
  out.h(kV + 1) = w.x() / w_norm;
  out.h(kTh + 2) = -w.dot(v) / w_norm;
  out.r = -(w.x() * v.y() - w.y() * v.x()) / w_norm;
  out.sigma = static_cast<S>(modeValue(ped, pc, &ModeConstraints::direction_sigma_mps, pc.direction_sigma_mps));
  return true;
}

template <typename S>
void learnWalkingDirection(const NavState<S>& x, const Mat15<S>& p, PedestrianState<S>& ped,
                           const PedestrianConfig& pc) {
  Eigen::Matrix<S, 2, 1> v_h;
  if (!teachingVelocity(x, p, ped, pc, v_h)) return;
  const S v = v_h.norm();
  if (!(v > S(0.3))) return;  // too slow for a direction
  const Vec3<S> u_n(v_h.x() / v, v_h.y() / v, S(0));
  const Vec3<S> d_b = x.q_nb.conjugate() * u_n;
  if (ped.direction_samples == 0) {
    ped.walk_dir_b = d_b;
  } else {
    const Vec3<S> m = ped.walk_dir_b + static_cast<S>(pc.speed_learning_rate) * (d_b - ped.walk_dir_b);
    const S norm = m.norm();
    if (!(norm > S(1e-3))) return;  // the new direction opposes the learnt one: no mean to take
    ped.walk_dir_b = m / norm;
  }
  ++ped.direction_samples;
}

template <typename S>
void learnWalkingSpeed(const NavState<S>& x, const Mat15<S>& p, PedestrianState<S>& ped, const PedestrianConfig& pc) {
  Eigen::Matrix<S, 2, 1> v_h;
  if (!teachingVelocity(x, p, ped, pc, v_h)) return;
  const S v = v_h.norm();
  const S rate = static_cast<S>(pc.speed_learning_rate);
  ped.walking_speed_mps = ped.speed_samples == 0 ? v : ped.walking_speed_mps + rate * (v - ped.walking_speed_mps);
  ++ped.speed_samples;
}

#define IRBNAV_AID_SOURCES(S)                                                                                       \
  template double modeValue(const PedestrianState<S>&, const PedestrianConfig&, float ModeConstraints::*, double);  \
  template BlockMeasurement<S> positionFixMeasurement(const NavState<S>&, const Vec3<S>&, double,                \
                                                      const FilterConfig&);                                      \
  template BlockMeasurement<S> attitudeFixMeasurement(const NavState<S>&, const Quat<S>&, double,                \
                                                      const FilterConfig&);                                      \
  template bool pedestrianDue(PedestrianState<S>&, const hal::ImuSample&, hal::DurationUs, const PedestrianConfig&); \
  template bool pedestrianSteady(PedestrianState<S>&, const PedestrianConfig&);                                   \
  template bool standing(const PedestrianState<S>&, const PedestrianConfig&);                                     \
  template void addTravel(PedestrianState<S>&, const Vec3<S>&, const PedestrianConfig&);                          \
  template void correctTravel(PedestrianState<S>&, const Vec3<S>&, const PedestrianConfig&);                      \
  template void addHeading(PedestrianState<S>&, const Quat<S>&, S, const PedestrianConfig&);                      \
  template void correctHeading(PedestrianState<S>&, S);                                                          \
  template bool walkingDirectionMeasurement(const NavState<S>&, const PedestrianState<S>&, const PedestrianConfig&, \
                                            RowMeasurement<S>&);                                                 \
  template void learnWalkingDirection(const NavState<S>&, const Mat15<S>&, PedestrianState<S>&,                    \
                                      const PedestrianConfig&);                                                  \
  template bool walkingVelocity(const PedestrianState<S>&, const PedestrianConfig&, Eigen::Matrix<S, 2, 1>&);     \
  template BlockMeasurement<S> standstillMeasurement(const NavState<S>&, const PedestrianConfig&);                \
  template RowMeasurement<S> levelWalkingMeasurement(const NavState<S>&, const PedestrianConfig&);                \
  template bool walkingSpeedMeasurement(const NavState<S>&, const PedestrianState<S>&, const PedestrianConfig&,   \
                                        RowMeasurement<S>&);                                                     \
  template void learnWalkingSpeed(const NavState<S>&, const Mat15<S>&, PedestrianState<S>&, const PedestrianConfig&);
IRBNAV_AID_SOURCES(float)
IRBNAV_AID_SOURCES(double)
#undef IRBNAV_AID_SOURCES

}  // namespace irbnav::core
