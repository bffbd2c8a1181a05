#include "irbnav/core/synthetic_motion.hpp"

#include <cmath>

#include "irbnav/core/gravity.hpp"

namespace irbnav::core {

double Harmonic::value(double t) const {
  return c0 + c1 * t + c2 * t * t + amp * std::sin(w_radps * t + phase_rad) + amp2 * std::sin(w2_radps * t + phase2_rad);
}
double Harmonic::rate(double t) const {
  return c1 + 2.0 * c2 * t + amp * w_radps * std::cos(w_radps * t + phase_rad) +
         amp2 * w2_radps * std::cos(w2_radps * t + phase2_rad);
}
double Harmonic::accel(double t) const {
  return 2.0 * c2 - amp * w_radps * w_radps * std::sin(w_radps * t + phase_rad) -
         amp2 * w2_radps * w2_radps * std::sin(w2_radps * t + phase2_rad);
}

SyntheticMotion::SyntheticMotion(const Harmonic (&p)[3], const Harmonic (&euler_ypr)[3]) {
  for (int i = 0; i < 3; ++i) {
    p_[i] = p[i];
    euler_[i] = euler_ypr[i];
  }
}

SyntheticMotion SyntheticMotion::stationary(double yaw_rad, double pitch_rad, double roll_rad,
                                            const Eigen::Vector3d& p_n_m) {
  const Harmonic p[3] = {{p_n_m.x()}, {p_n_m.y()}, {p_n_m.z()}};
  const Harmonic e[3] = {{yaw_rad}, {pitch_rad}, {roll_rad}};
  return SyntheticMotion(p, e);
}

SyntheticMotion SyntheticMotion::constantYawRate(double yaw_rate_radps) {
  const Harmonic p[3] = {};
  const Harmonic e[3] = {{0.0, yaw_rate_radps}, {}, {}};
  return SyntheticMotion(p, e);
}

SyntheticMotion SyntheticMotion::constantAcceleration(const Eigen::Vector3d& a, const Eigen::Vector3d& v0) {
  const Harmonic p[3] = {{0.0, v0.x(), a.x() / 2.0}, {0.0, v0.y(), a.y() / 2.0}, {0.0, v0.z(), a.z() / 2.0}};
  const Harmonic e[3] = {{0.3}, {0.1}, {-0.2}};
  return SyntheticMotion(p, e);
}

SyntheticMotion SyntheticMotion::circle(double radius_m, double speed_mps) {
  const double w = speed_mps / radius_m;
  const double half_pi = std::acos(0.0);
  // e = R cos(wt) = R sin(wt + π/2), n = R sin(wt); heading ψ = wt + π/2 (tangent, counter-clockwise).
  const Harmonic p[3] = {{0.0, 0.0, 0.0, radius_m, w, half_pi}, {0.0, 0.0, 0.0, radius_m, w, 0.0}, {}};
  const Harmonic e[3] = {{half_pi, w}, {}, {}};
  return SyntheticMotion(p, e);
}

SyntheticMotion SyntheticMotion::coning(double half_angle_rad, double rate_radps) {
  SyntheticMotion m;
  m.attitude_ = Attitude::kConing;
  m.cone_half_angle_rad_ = half_angle_rad;
  m.cone_rate_radps_ = rate_radps;
  return m;
}

SyntheticMotion SyntheticMotion::handheldWalk() {
  const double two_pi = 4.0 * std::acos(0.0);
  const Harmonic p[3] = {{0.0, 0.0, 0.0, 5.0, 0.2, 0.0},            // east: ±5 m, 1 m/s peak
                         {0.0, 0.0, 0.0, 3.0, 0.3, 0.4},            // north: ±3 m, 0.9 m/s peak
                         {1.2, 0.0, 0.0, 0.02, two_pi * 1.8, 0.0}};  // up: 2 cm bounce at 1.8 steps/s
  const Harmonic e[3] = {{0.2, 0.05, 0.0, 0.6, 0.25, 0.0},   // yaw: drift plus ±34° swing
                         {0.05, 0.0, 0.0, 0.15, 1.1, 0.3},   // pitch: ±9°
                         {-0.03, 0.0, 0.0, 0.25, 0.7, 0.5}};  // roll: ±14°
  return SyntheticMotion(p, e);
}

SyntheticMotion SyntheticMotion::courtyardWalk() {
  const double two_pi = 4.0 * std::acos(0.0);
  const double a = 15.0, b = 10.0;     // semi-axes, m
  const double w = two_pi / 66.0;      // one lap in 66 s: mean speed 79.3 m / 66 s = 1.2 m/s
  const double step = two_pi * 1.8;    // steps per second
  const double eps = (a - b) / (a + b);  // heading of the ellipse ≈ ωt − ε sin 2ωt
  // e = a sin ωt, n = b − b cos ωt = b + b sin(ωt − π/2): starts at the origin heading east.
  const Harmonic p[3] = {{0.0, 0.0, 0.0, a, w, 0.0, 0.01, step, 0.0},
                         {b, 0.0, 0.0, b, w, -two_pi / 4.0, 0.01, step, 1.0},
                         {1.3, 0.0, 0.0, 0.025, step, 0.0}};
  const Harmonic e[3] = {{0.0, w, 0.0, -eps, 2.0 * w, 0.0, 0.05, step / 2.0, 0.3},  // yaw: path + arm sway ±3°
                         {0.2, 0.0, 0.0, 0.03, step, 0.5},                           // pitch: 11° down, ±2° nod
                         {0.02, 0.0, 0.0, 0.04, step / 2.0, 0.0}};                   // roll: ±2° sway
  return SyntheticMotion(p, e);
}

MotionTruth SyntheticMotion::at(double t, double g) const {
  MotionTruth out;
  out.t_s = t;
  for (int i = 0; i < 3; ++i) {
    out.p_n_m[i] = p_[i].value(t);
    out.v_n_mps[i] = p_[i].rate(t);
    out.a_n_mps2[i] = p_[i].accel(t);
  }
  if (attitude_ == Attitude::kEuler) {
    const double psi = euler_[0].value(t);
    const double th = euler_[1].value(t);
    const double ph = euler_[2].value(t);
    const double dpsi = euler_[0].rate(t);
    const double dth = euler_[1].rate(t);
    const double dph = euler_[2].rate(t);
    out.q_nb = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(th, Eigen::Vector3d::UnitY()) *
               Eigen::AngleAxisd(ph, Eigen::Vector3d::UnitX());
    out.omega_b_radps = Eigen::Vector3d(dph - dpsi * std::sin(th),
                                        dth * std::cos(ph) + dpsi * std::sin(ph) * std::cos(th),
                                        -dth * std::sin(ph) + dpsi * std::cos(ph) * std::cos(th));
  } else {
    const double a = cone_half_angle_rad_;
    const double w = cone_rate_radps_;
    const Eigen::Quaterniond rz(Eigen::AngleAxisd(w * t, Eigen::Vector3d::UnitZ()));
    out.q_nb = rz * Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX())) * rz.conjugate();
    out.omega_b_radps = w * (rz * Eigen::Vector3d(0.0, std::sin(a), std::cos(a) - 1.0));
  }
  out.q_nb.normalize();
  const Eigen::Vector3d g_n(0.0, 0.0, -g);
  out.f_b_mps2 = out.q_nb.conjugate() * (out.a_n_mps2 - g_n);
  return out;
}

SyntheticImu::SyntheticImu(const SyntheticMotion& motion, hal::DurationUs period_us, hal::ImuKind kind,
                           double g_mps2, hal::TimeUs t0_us)
    : motion_(motion), period_us_(period_us), kind_(kind), g_mps2_(g_mps2), t0_us_(t0_us) {}

MotionTruth SyntheticImu::truth(std::int64_t k) const {
  return motion_.at(hal::durationToSeconds(timeOf(k)), g_mps2_);
}

hal::ImuSample SyntheticImu::sample(std::int64_t k) const {
  hal::ImuSample s;
  s.t_meas_us = timeOf(k);
  s.t_rx_us = s.t_meas_us;
  s.kind = kind_;
  if (kind_ == hal::ImuKind::kRate) {
    const MotionTruth tr = truth(k);
    for (int i = 0; i < 3; ++i) {
      s.f_b_mps2[static_cast<unsigned>(i)] = tr.f_b_mps2[i];
      s.omega_b_radps[static_cast<unsigned>(i)] = tr.omega_b_radps[i];
    }
    return s;
  }
  constexpr int kPanels = 16;  // even, for Simpson's rule
  const double t1 = hal::durationToSeconds(timeOf(k));
  const double t0 = hal::durationToSeconds(timeOf(k - 1));
  const double h = (t1 - t0) / kPanels;
  Eigen::Vector3d sum_f = Eigen::Vector3d::Zero();
  Eigen::Vector3d sum_w = Eigen::Vector3d::Zero();
  for (int i = 0; i <= kPanels; ++i) {
    const double wgt = (i == 0 || i == kPanels) ? 1.0 : ((i % 2 == 1) ? 4.0 : 2.0);
    const MotionTruth tr = motion_.at(t0 + i * h, g_mps2_);
    sum_f += wgt * tr.f_b_mps2;
    sum_w += wgt * tr.omega_b_radps;
  }
  for (int i = 0; i < 3; ++i) {
    s.dv_b_mps[static_cast<unsigned>(i)] = sum_f[i] * h / 3.0;
    s.dtheta_b_rad[static_cast<unsigned>(i)] = sum_w[i] * h / 3.0;
  }
  s.dt_us = period_us_;
  return s;
}

hal::AbsoluteFix exactFixOf(const SyntheticMotion& motion, hal::TimeUs t_capture_us, hal::DurationUs latency_us) {
  const MotionTruth tr = motion.at(hal::durationToSeconds(t_capture_us), kStandardGravityMps2);
  hal::AbsoluteFix f;
  f.t_meas_us = t_capture_us;
  f.t_rx_us = t_capture_us + latency_us;
  f.p_n_m = {tr.p_n_m.x(), tr.p_n_m.y(), tr.p_n_m.z()};
  f.q_nb = {tr.q_nb.w(), tr.q_nb.x(), tr.q_nb.y(), tr.q_nb.z()};
  f.has_attitude = true;
  return f;
}

}  // namespace irbnav::core
