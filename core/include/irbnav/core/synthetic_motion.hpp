#pragma once
/// @file
/// Closed-form synthetic motion and the ideal IMU samples it produces: the truth for the strapdown tests,
/// `irbnav selfcheck` and the firmware self-test (which is why it lives in the core and obeys its rules:
/// fixed size, no allocation, no I/O; docs/decisions/0004-synthetic-motion-in-core.md).
///
/// A motion is position p_n(t) (each ENU axis c0 + c1 t + c2 t² + A sin(w t + φ)) and attitude either
/// from ZYX Euler angles (yaw ψ, pitch θ, roll φ, each c0 + c1 t + A sin(w t + φ); C_nb = Rz(ψ)Ry(θ)Rx(φ))
/// or a coning motion q_nb(t) = Rz(Ωt) Rx(α) Rz(-Ωt). Every derivative is analytic:
///   ω_b = (φ' - ψ' sinθ, θ' cosφ + ψ' sinφ cosθ, -θ' sinφ + ψ' cosφ cosθ)      (ZYX Euler kinematics)
///   ω_b = Ω Rz(Ωt) (0, sin α, cos α - 1)                                      (coning)
///   f_b = C_nbᵀ (a_n - g_n), with g_n = (0, 0, -g)
/// Computed in double whatever the core's scalar, so the truth is never the limiting precision.

#include <cstdint>

#include "irbnav/core/types.hpp"
#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

/// x(t) = c0 + c1 t + c2 t² + amp sin(w t + phase) + amp2 sin(w2 t + phase2), with its first two derivatives.
struct Harmonic {
  double c0 = 0.0;
  double c1 = 0.0;
  double c2 = 0.0;
  double amp = 0.0;
  double w_radps = 0.0;
  double phase_rad = 0.0;
  double amp2 = 0.0;  ///< A second sine (step dynamics on top of a path).
  double w2_radps = 0.0;
  double phase2_rad = 0.0;
  double value(double t_s) const;
  double rate(double t_s) const;
  double accel(double t_s) const;
};

/// The true state and the ideal sensor outputs at one instant.
struct MotionTruth {
  double t_s = 0.0;
  Eigen::Vector3d p_n_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_n_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_n_mps2 = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_b_radps = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_b_mps2 = Eigen::Vector3d::Zero();
};

class SyntheticMotion {
 public:
  enum class Attitude : std::uint8_t { kEuler, kConing };

  /// At rest at `p_n_m` with a fixed (possibly tilted) attitude from yaw, pitch, roll.
  static SyntheticMotion stationary(double yaw_rad, double pitch_rad, double roll_rad,
                                    const Eigen::Vector3d& p_n_m);
  /// At rest, yaw turning at a constant rate.
  static SyntheticMotion constantYawRate(double yaw_rate_radps);
  /// Constant ENU acceleration from an initial velocity, with a fixed tilted attitude.
  static SyntheticMotion constantAcceleration(const Eigen::Vector3d& a_n_mps2, const Eigen::Vector3d& v0_n_mps);
  /// Counter-clockwise level circle about the origin, body x along the velocity.
  static SyntheticMotion circle(double radius_m, double speed_mps);
  /// Classical coning at the origin: half-angle α, precession rate Ω.
  static SyntheticMotion coning(double half_angle_rad, double rate_radps);
  /// A handheld-like walk: Lissajous path at ~1 m/s, 2 cm step bounce, swinging yaw, pitch and roll.
  static SyntheticMotion handheldWalk();
  /// The simulator's walk (`irbnav sim`): a courtyard-sized elliptic loop (30 m × 20 m, counter-clockwise
  /// from the origin heading east, 0.95-1.42 m/s, one lap in 66 s) with step dynamics at 1.8 steps/s (2.5 cm
  /// bounce, 1 cm surge and sway (±0.11 m/s), pitch nod) and the arm's sway at half that rate in yaw and roll; the
  /// phone is held pitched 11° down with body x along the walking direction (heading approximated to
  /// within 1°: ψ = ωt − ε sin 2ωt).
  static SyntheticMotion courtyardWalk();

  SyntheticMotion() = default;
  SyntheticMotion(const Harmonic (&p)[3], const Harmonic (&euler_ypr)[3]);

  /// The truth at time t_s, with gravity of magnitude g_mps2.
  MotionTruth at(double t_s, double g_mps2) const;

 private:
  Harmonic p_[3]{};
  Harmonic euler_[3]{};  // yaw, pitch, roll
  Attitude attitude_ = Attitude::kEuler;
  double cone_half_angle_rad_ = 0.0;
  double cone_rate_radps_ = 0.0;
};

/// Ideal samples of a motion at a fixed period: rate samples (f, ω at t_k) or increment samples
/// (∫f dt, ∫ω dt over (t_{k-1}, t_k], by 16-panel composite Simpson: error < 1e-12 for these motions).
class SyntheticImu {
 public:
  SyntheticImu(const SyntheticMotion& motion, hal::DurationUs period_us, hal::ImuKind kind, double g_mps2,
               hal::TimeUs t0_us = 0);
  hal::TimeUs timeOf(std::int64_t k) const { return t0_us_ + k * period_us_; }
  /// Sample k (t_meas_us = timeOf(k)); for increments k ≥ 1. t_rx_us = t_meas_us (no latency).
  hal::ImuSample sample(std::int64_t k) const;
  MotionTruth truth(std::int64_t k) const;
  const SyntheticMotion& motion() const { return motion_; }
  hal::ImuKind kind() const { return kind_; }
  hal::DurationUs periodUs() const { return period_us_; }

 private:
  SyntheticMotion motion_;
  hal::DurationUs period_us_;
  hal::ImuKind kind_;
  double g_mps2_;
  hal::TimeUs t0_us_;
};

/// An exact fix of `motion` (position and attitude, no σ given) captured at t_capture_us and arriving
/// latency_us later; standard gravity. For benchmarks and the target's self-tests.
hal::AbsoluteFix exactFixOf(const SyntheticMotion& motion, hal::TimeUs t_capture_us, hal::DurationUs latency_us);

}  // namespace irbnav::core
