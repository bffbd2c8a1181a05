#include "irbnav/tools/gx3_sources.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "irbnav/core/local_geodetic.hpp"
#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "irbnav/platform/replay/capture_reader.hpp"

namespace irbnav::tools {

namespace {

namespace gx3 = drivers::gx3;

constexpr double kG = gx3::kGx3GravityMps2;

// ENU → NED: (x, y, z) → (y, x, −z), the rotation of 180° about (1, 1, 0)/√2.
Eigen::Quaterniond qNedEnu() { return Eigen::Quaterniond(0.0, M_SQRT1_2, M_SQRT1_2, 0.0); }

template <std::size_t N>
void put(std::array<float, N>& out, const Eigen::Matrix<double, static_cast<int>(N), 1>& v, double scale = 1.0) {
  for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<float>(v(static_cast<Eigen::Index>(i)) * scale);
}

}  // namespace

void SyntheticGx3Source::ahrs(hal::TimeUs t_us, hal::DurationUs period_us, gx3::AhrsPacket& out) {
  const double t_s = hal::durationToSeconds(t_us - t0_us_);
  const core::MotionTruth truth = motion_.at(t_s, core::kStandardGravityMps2);
  put(out.accel_g, truth.f_b_mps2, 1.0 / kG);
  put(out.gyro_radps, truth.omega_b_radps);
  if (period_us > 0) {
    const core::SyntheticImu inc(motion_, period_us, hal::ImuKind::kIncrement, core::kStandardGravityMps2,
                                 t_us - t0_us_ - period_us);
    const hal::ImuSample s = inc.sample(1);
    for (std::size_t i = 0; i < 3; ++i) {
      out.delta_theta_rad[i] = static_cast<float>(s.dtheta_b_rad[i]);
      out.delta_velocity_gs[i] = static_cast<float>(s.dv_b_mps[i] / kG);
    }
  }
  const Eigen::Quaterniond q = (qNedEnu() * truth.q_nb).normalized();  // sensor → device NED frame
  out.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z())};
  const Eigen::Matrix3d r_ned_b = q.toRotationMatrix();
  const Eigen::Matrix3d m = r_ned_b.transpose();  // V_sensor = M · V_earth (DCP p. 75)
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.m[static_cast<std::size_t>(3 * i + j)] = static_cast<float>(m(i, j));
  }
  const Eigen::Vector3d ypr = r_ned_b.eulerAngles(2, 1, 0);
  out.euler_rad = {static_cast<float>(ypr(2)), static_cast<float>(ypr(1)), static_cast<float>(ypr(0))};
  const Eigen::Vector3d mag_ned(0.23, 0.0, 0.40);
  put(out.mag_gauss, Eigen::Vector3d(m * mag_ned));
  put(out.stab_mag_gauss, mag_ned);
  put(out.stab_accel_g, Eigen::Vector3d(0.0, 0.0, -1.0));
  out.gps_time.time_of_week_s = std::fmod(origin_.time_of_week_s + t_s, gx3::kGpsSecondsPerWeek);
  out.gps_time.week = origin_.week;
  out.gps_time.flags = 0x07;  // PPS good, refreshed, initialised
}

void SyntheticGx3Source::gps(hal::TimeUs t_us, gx3::GpsPacket& out) {
  const double t_s = hal::durationToSeconds(t_us - t0_us_);
  const core::MotionTruth truth = motion_.at(t_s, core::kStandardGravityMps2);
  const core::GeodeticPoint llh = core::enuToGeodetic({origin_.lat_deg, origin_.lon_deg, origin_.h_m},
                                                      truth.p_n_m.x(), truth.p_n_m.y(), truth.p_n_m.z());
  out.llh.lat_deg = llh.lat_deg;
  out.llh.lon_deg = llh.lon_deg;
  out.llh.h_ellipsoid_m = llh.h_m;
  out.llh.h_msl_m = out.llh.h_ellipsoid_m - 48.0;
  out.llh.horizontal_accuracy_m = 2.5f;
  out.llh.vertical_accuracy_m = 4.0f;
  out.llh.valid = 0x1F;
  const Eigen::Vector3d v_ned(truth.v_n_mps.y(), truth.v_n_mps.x(), -truth.v_n_mps.z());
  put(out.ned_velocity.v_mps, v_ned);
  out.ned_velocity.speed_mps = static_cast<float>(v_ned.norm());
  out.ned_velocity.ground_speed_mps = static_cast<float>(v_ned.head<2>().norm());
  out.ned_velocity.heading_deg = static_cast<float>(std::atan2(v_ned.y(), v_ned.x()) * 180.0 / M_PI);
  out.ned_velocity.speed_accuracy_mps = 0.1f;
  out.ned_velocity.heading_accuracy_deg = 1.0f;
  out.ned_velocity.valid = 0x3F;
  out.gps_time.time_of_week_s = std::fmod(origin_.time_of_week_s + t_s, gx3::kGpsSecondsPerWeek);
  out.gps_time.week = origin_.week;
  out.gps_time.flags = 0x03;
  out.fix = {0, 9, 0, 0x03};
  out.utc = {2026, 12, 13, 12, 0, 0, 0, 0x01};
  out.hardware = {1, 4, 1, 0x07};
}

namespace {
struct Collect final : gx3::Gx3Listener {
  std::vector<gx3::AhrsPacket>* ahrs;
  std::vector<gx3::GpsPacket>* gps;
  void onAhrs(const gx3::AhrsPacket& p, hal::TimeUs, const gx3::MipPacketView&) override { ahrs->push_back(p); }
  void onGps(const gx3::GpsPacket& p, hal::TimeUs, const gx3::MipPacketView&) override { gps->push_back(p); }
};
}  // namespace

bool CaptureGx3Source::load(const std::string& path, std::string& error) {
  platform::replay::CaptureReplayStream in;
  if (!in.open(path, error)) return false;
  Collect c;
  c.ahrs = &ahrs_;
  c.gps = &gps_;
  gx3::Gx3StreamDecoder d;
  std::array<std::uint8_t, 4096> buf{};
  hal::ReadResult r;
  while ((r = in.read(buf, 0)).count > 0) d.feed(std::span<const std::uint8_t>(buf.data(), r.count), r.t_rx_us, c);
  d.finish(c);
  // Keep the packets that carry a full IMU sample when there are any (a capture may interleave mag-only ones).
  std::vector<gx3::AhrsPacket> full;
  for (const gx3::AhrsPacket& p : ahrs_) {
    if (((p.fields & gx3::kHasAccel) && (p.fields & gx3::kHasGyro)) ||
        ((p.fields & gx3::kHasDeltaTheta) && (p.fields & gx3::kHasDeltaVelocity))) {
      full.push_back(p);
    }
  }
  if (!full.empty()) ahrs_.swap(full);
  if (ahrs_.empty()) {
    error = path + ": no AHRS packet to replay (" + std::to_string(d.framing().packets) + " MIP packets in " +
            std::to_string(in.bytesRead()) + " bytes)";
    return false;
  }
  return true;
}

void CaptureGx3Source::ahrs(hal::TimeUs, hal::DurationUs, gx3::AhrsPacket& out) {
  out = ahrs_[next_ahrs_];
  next_ahrs_ = (next_ahrs_ + 1) % ahrs_.size();
}

void CaptureGx3Source::gps(hal::TimeUs, gx3::GpsPacket& out) {
  if (gps_.empty()) return;  // no fix: every valid flag clear
  out = gps_[next_gps_];
  next_gps_ = (next_gps_ + 1) % gps_.size();
}

void RecordedGx3Source::ratesAt(hal::TimeUs t_us, Eigen::Vector3d& f, Eigen::Vector3d& w) const {
  const auto later = std::upper_bound(samples_.begin(), samples_.end(), t_us,
                                      [](hal::TimeUs t, const hal::ImuSample& s) { return t < s.t_meas_us; });
  const hal::ImuSample& b = later == samples_.end() ? samples_.back() : *later;
  const hal::ImuSample& a = later == samples_.begin() ? b : *(later - 1);
  const double span = static_cast<double>(b.t_meas_us - a.t_meas_us);
  const double r = span > 0 ? static_cast<double>(t_us - a.t_meas_us) / span : 0.0;
  for (int i = 0; i < 3; ++i) {
    const auto k = static_cast<std::size_t>(i);
    f(i) = a.f_b_mps2[k] + (b.f_b_mps2[k] - a.f_b_mps2[k]) * r;
    w(i) = a.omega_b_radps[k] + (b.omega_b_radps[k] - a.omega_b_radps[k]) * r;
  }
}

void RecordedGx3Source::ahrs(hal::TimeUs t_us, hal::DurationUs period_us, gx3::AhrsPacket& out) {
  const hal::TimeUs t_walk = samples_.front().t_meas_us + (t_us - t0_us_);
  Eigen::Vector3d f, w;
  ratesAt(t_walk, f, w);
  put(out.accel_g, f, 1.0 / kG);
  put(out.gyro_radps, w);
  if (period_us > 0) {
    Eigen::Vector3d f0, w0;
    ratesAt(t_walk - period_us, f0, w0);
    const double dt_s = hal::durationToSeconds(period_us);
    put(out.delta_theta_rad, Eigen::Vector3d((w0 + w) * (dt_s / 2.0)));
    put(out.delta_velocity_gs, Eigen::Vector3d((f0 + f) * (dt_s / 2.0)), 1.0 / kG);
  }
  out.q = {1.0f, 0.0f, 0.0f, 0.0f};
  out.m = {1.0f, 0.0f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f, 0.0f, 1.0f};
  out.euler_rad = {0.0f, 0.0f, 0.0f};
  const Eigen::Vector3d mag_ned(0.23, 0.0, 0.40);
  put(out.mag_gauss, mag_ned);
  put(out.stab_mag_gauss, mag_ned);
  put(out.stab_accel_g, Eigen::Vector3d(0.0, 0.0, -1.0));
}

void RecordedGx3Source::gps(hal::TimeUs, gx3::GpsPacket&) {}  // no fix: every valid flag clear

}  // namespace irbnav::tools
