#pragma once
/// @file
/// Data sources for the emulated GX3-35 (drivers/gx3/gx3_device_model.hpp):
///  - SyntheticGx3Source: a closed-form motion of core/synthetic_motion.hpp, so a bench test knows the truth.
///    Accel = specific force / 9.80665 (g), gyro and Δθ in rad/s and rad, Δv in g·s (the DCP's units, §2.4);
///    the quaternion maps the sensor to the device's NED frame: q = q_ned←enu ⊗ q_nb; the magnetometer reads
///    a fixed NED field (0.23, 0, 0.40) Gauss rotated into the sensor frame; GPS positions are the ENU truth
///    around an origin (default 45.0625° N, 7.6625° E, 300 m: Turin, where the paper's walks were made) on a
///    local flat-earth approximation (metres to degrees by the WGS-84 radii of curvature at the origin),
///    NED velocity, GPS time = origin time of week + elapsed time.
///  - CaptureGx3Source: the AHRS values of a recorded capture, replayed in order and cycled at its end.
///  - RecordedGx3Source: a recorded walk's rate samples (another IMU's or a phone's: body frame, SI units), as
///    the device's AHRS values at its times (t0_us ↔ the first sample): accel (g) and gyro linearly
///    interpolated, Δθ and Δv the trapezoid of the interpolated values over the period; the last sample held
///    after the end. The walk carries no device attitude: the quaternion, matrix and Euler fields are the
///    identity's, the magnetometer's fixed field and the GPS packet are left without a fix.

#include <string>
#include <utility>
#include <vector>

#include "irbnav/core/gravity.hpp"
#include "irbnav/core/synthetic_motion.hpp"
#include "irbnav/drivers/gx3/gx3_device_model.hpp"

namespace irbnav::tools {

struct GeoOrigin {
  double lat_deg = 45.0625, lon_deg = 7.6625, h_m = 300.0;
  double time_of_week_s = 345'600.0;
  std::uint16_t week = 2448;
};

class SyntheticGx3Source final : public drivers::gx3::Gx3ModelSource {
 public:
  SyntheticGx3Source(const core::SyntheticMotion& motion, const GeoOrigin& origin = GeoOrigin{}, hal::TimeUs t0_us = 0)
      : motion_(motion), origin_(origin), t0_us_(t0_us) {}
  void ahrs(hal::TimeUs t_us, hal::DurationUs period_us, drivers::gx3::AhrsPacket& out) override;
  void gps(hal::TimeUs t_us, drivers::gx3::GpsPacket& out) override;

 private:
  core::SyntheticMotion motion_;
  GeoOrigin origin_;
  hal::TimeUs t0_us_;
};

class CaptureGx3Source final : public drivers::gx3::Gx3ModelSource {
 public:
  /// Decodes `path` (raw or timestamped); false with `error` if it holds no AHRS packet.
  bool load(const std::string& path, std::string& error);
  void ahrs(hal::TimeUs t_us, hal::DurationUs period_us, drivers::gx3::AhrsPacket& out) override;
  void gps(hal::TimeUs t_us, drivers::gx3::GpsPacket& out) override;
  std::size_t packets() const { return ahrs_.size(); }

 private:
  std::vector<drivers::gx3::AhrsPacket> ahrs_;
  std::vector<drivers::gx3::GpsPacket> gps_;
  std::size_t next_ahrs_ = 0, next_gps_ = 0;
};

class RecordedGx3Source final : public drivers::gx3::Gx3ModelSource {
 public:
  /// `samples`: rate samples (hal::ImuKind::kRate) in increasing time; at least one.
  RecordedGx3Source(std::vector<hal::ImuSample> samples, hal::TimeUs t0_us)
      : samples_(std::move(samples)), t0_us_(t0_us) {}
  void ahrs(hal::TimeUs t_us, hal::DurationUs period_us, drivers::gx3::AhrsPacket& out) override;
  void gps(hal::TimeUs t_us, drivers::gx3::GpsPacket& out) override;

 private:
  // The rates at the walk's time t_us (interpolated; held before the first sample and after the last).
  void ratesAt(hal::TimeUs t_us, Eigen::Vector3d& f_b_mps2, Eigen::Vector3d& omega_b_radps) const;

  std::vector<hal::ImuSample> samples_;
  hal::TimeUs t0_us_;
};

}  // namespace irbnav::tools
