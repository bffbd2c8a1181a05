#include "irbnav/drivers/gx3/mip_ahrs_decode.hpp"

#include <cmath>

#include "irbnav/drivers/gx3/mip_serialization.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::drivers::gx3 {

namespace {

template <std::size_t N>
bool readFloats(BeReader& r, std::array<float, N>& out) {
  bool finite = true;
  for (float& v : out) {
    v = r.f32();
    finite = finite && std::isfinite(v);
  }
  return finite;
}

/// Data length (field length - 2) of each known field; 0 for unknown (DCP pp. 72-82).
std::size_t expectedDataLength(std::uint8_t descriptor) {
  switch (descriptor) {
    case kFieldScaledAccel:
    case kFieldScaledGyro:
    case kFieldScaledMag:
    case kFieldDeltaTheta:
    case kFieldDeltaVelocity:
    case kFieldEuler:
    case kFieldStabilizedMag:
    case kFieldStabilizedAccel: return 12;
    case kFieldOrientationMatrix: return 36;
    case kFieldQuaternion: return 16;
    case kFieldInternalTimestamp: return 4;
    case kFieldBeaconedTimestamp: return 9;
    case kFieldGpsCorrelationTimestamp: return 12;
    default: return 0;
  }
}

AhrsDecodeStatus decodeField(const MipField& f, AhrsPacket& out) {
  BeReader r(f.data);
  bool finite = true;
  switch (f.descriptor) {
    case kFieldScaledAccel: finite = readFloats(r, out.accel_g); out.fields |= kHasAccel; break;
    case kFieldScaledGyro: finite = readFloats(r, out.gyro_radps); out.fields |= kHasGyro; break;
    case kFieldScaledMag: finite = readFloats(r, out.mag_gauss); out.fields |= kHasMag; break;
    case kFieldDeltaTheta: finite = readFloats(r, out.delta_theta_rad); out.fields |= kHasDeltaTheta; break;
    case kFieldDeltaVelocity: finite = readFloats(r, out.delta_velocity_gs); out.fields |= kHasDeltaVelocity; break;
    case kFieldOrientationMatrix: finite = readFloats(r, out.m); out.fields |= kHasOrientationMatrix; break;
    case kFieldQuaternion: finite = readFloats(r, out.q); out.fields |= kHasQuaternion; break;
    case kFieldEuler: finite = readFloats(r, out.euler_rad); out.fields |= kHasEuler; break;
    case kFieldStabilizedMag: finite = readFloats(r, out.stab_mag_gauss); out.fields |= kHasStabilizedMag; break;
    case kFieldStabilizedAccel: finite = readFloats(r, out.stab_accel_g); out.fields |= kHasStabilizedAccel; break;
    case kFieldInternalTimestamp:
      out.timestamp_ticks = r.u32();
      out.fields |= kHasTimestamp;
      break;
    case kFieldBeaconedTimestamp:
      out.beaconed.status = r.u8();
      out.beaconed.seconds = r.u32();
      out.beaconed.nanoseconds = r.u32();
      out.fields |= kHasBeaconedTimestamp;
      if (out.beaconed.nanoseconds >= 1'000'000'000u) return AhrsDecodeStatus::kOutOfRange;
      break;
    case kFieldGpsCorrelationTimestamp:
      out.gps_time.time_of_week_s = r.f64();
      out.gps_time.week = r.u16();
      out.gps_time.flags = r.u16();
      out.fields |= kHasGpsCorrelation;
      if (!std::isfinite(out.gps_time.time_of_week_s)) return AhrsDecodeStatus::kNonFinite;
      if (out.gps_time.time_of_week_s < 0.0 || out.gps_time.time_of_week_s >= kGpsSecondsPerWeek) {
        return AhrsDecodeStatus::kOutOfRange;
      }
      break;
    default: break;
  }
  return finite ? AhrsDecodeStatus::kOk : AhrsDecodeStatus::kNonFinite;
}

}  // namespace

bool isKnownAhrsField(std::uint8_t descriptor) { return expectedDataLength(descriptor) != 0; }

std::size_t ahrsFieldDataLength(std::uint8_t descriptor) { return expectedDataLength(descriptor); }

AhrsDecodeStatus decodeAhrs(const MipPacketView& packet, AhrsPacket& out) {
  return decodeDataFields(packet, kDataSetAhrs, out, expectedDataLength, decodeField);
}

hal::ImuCheck checkAhrsRange(const AhrsPacket& p, hal::DurationUs period_us, const hal::ImuLimits& limits) {
  const auto si = [](const std::array<float, 3>& v, double scale) {
    return std::array<double, 3>{static_cast<double>(v[0]) * scale, static_cast<double>(v[1]) * scale,
                                 static_cast<double>(v[2]) * scale};
  };
  const double dt_s = hal::durationToSeconds(period_us);
  if ((p.fields & kHasAccel) && !hal::withinRange(si(p.accel_g, kGx3GravityMps2), limits.accel_max_mps2)) {
    return hal::ImuCheck::kAccelBeyondRange;
  }
  if ((p.fields & kHasGyro) && !hal::withinRange(si(p.gyro_radps, 1.0), limits.gyro_max_radps)) {
    return hal::ImuCheck::kGyroBeyondRange;
  }
  if ((p.fields & kHasDeltaVelocity) &&
      !hal::withinRange(si(p.delta_velocity_gs, kGx3GravityMps2), limits.accel_max_mps2 * dt_s)) {
    return hal::ImuCheck::kAccelBeyondRange;
  }
  if ((p.fields & kHasDeltaTheta) && !hal::withinRange(si(p.delta_theta_rad, 1.0), limits.gyro_max_radps * dt_s)) {
    return hal::ImuCheck::kGyroBeyondRange;
  }
  return hal::ImuCheck::kPlausible;
}

bool toImuSample(const AhrsPacket& p, hal::TimeUs t_meas_us, hal::TimeUs t_rx_us, hal::DurationUs period_us,
                 bool prefer_increments, hal::ImuSample& out) {
  const bool rates = (p.fields & kHasAccel) && (p.fields & kHasGyro);
  const bool increments = (p.fields & kHasDeltaTheta) && (p.fields & kHasDeltaVelocity);
  if (!rates && !increments) return false;
  out = hal::ImuSample{};
  out.t_meas_us = t_meas_us;
  out.t_rx_us = t_rx_us;
  if (increments && (prefer_increments || !rates)) {
    out.kind = hal::ImuKind::kIncrement;
    out.dt_us = period_us;
    for (std::size_t i = 0; i < 3; ++i) {
      out.dtheta_b_rad[i] = static_cast<double>(p.delta_theta_rad[i]);
      out.dv_b_mps[i] = static_cast<double>(p.delta_velocity_gs[i]) * kGx3GravityMps2;  // g·s → m/s
    }
  } else {
    out.kind = hal::ImuKind::kRate;
    for (std::size_t i = 0; i < 3; ++i) {
      out.f_b_mps2[i] = static_cast<double>(p.accel_g[i]) * kGx3GravityMps2;  // g → m/s²
      out.omega_b_radps[i] = static_cast<double>(p.gyro_radps[i]);
    }
  }
  return true;
}

namespace {

// Shepperd's method: the quaternion of a rotation matrix R (body → earth), choosing the largest pivot.
std::array<double, 4> quaternionFromMatrix(const double (&r)[3][3]) {
  const double tr = r[0][0] + r[1][1] + r[2][2];
  std::array<double, 4> q{};
  if (tr >= r[0][0] && tr >= r[1][1] && tr >= r[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + tr);
    q = {0.25 * s, (r[2][1] - r[1][2]) / s, (r[0][2] - r[2][0]) / s, (r[1][0] - r[0][1]) / s};
  } else if (r[0][0] >= r[1][1] && r[0][0] >= r[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + r[0][0] - r[1][1] - r[2][2]);
    q = {(r[2][1] - r[1][2]) / s, 0.25 * s, (r[0][1] + r[1][0]) / s, (r[0][2] + r[2][0]) / s};
  } else if (r[1][1] >= r[2][2]) {
    const double s = 2.0 * std::sqrt(1.0 + r[1][1] - r[0][0] - r[2][2]);
    q = {(r[0][2] - r[2][0]) / s, (r[0][1] + r[1][0]) / s, 0.25 * s, (r[1][2] + r[2][1]) / s};
  } else {
    const double s = 2.0 * std::sqrt(1.0 + r[2][2] - r[0][0] - r[1][1]);
    q = {(r[1][0] - r[0][1]) / s, (r[0][2] + r[2][0]) / s, (r[1][2] + r[2][1]) / s, 0.25 * s};
  }
  return q;
}

}  // namespace

bool toAttitudeSample(const AhrsPacket& p, hal::TimeUs t_meas_us, hal::TimeUs t_rx_us, hal::AttitudeSample& out) {
  std::array<double, 4> q{};
  if (p.fields & kHasQuaternion) {
    for (std::size_t i = 0; i < 4; ++i) q[i] = static_cast<double>(p.q[i]);
  } else if (p.fields & kHasOrientationMatrix) {
    double r[3][3];  // R_body→earth = Mᵀ
    for (std::size_t i = 0; i < 3; ++i) {
      for (std::size_t j = 0; j < 3; ++j) r[i][j] = static_cast<double>(p.m[3 * j + i]);
    }
    q = quaternionFromMatrix(r);
  } else {
    return false;
  }
  double n = 0.0;
  if (!hal::isUnitQuaternion(q, &n)) return false;  // also rejects a matrix that is not a rotation
  const double sign = q[0] < 0.0 ? -1.0 : 1.0;
  out = hal::AttitudeSample{};
  out.t_meas_us = t_meas_us;
  out.t_rx_us = t_rx_us;
  for (std::size_t i = 0; i < 4; ++i) out.q_nb[i] = sign * q[i] / n;
  return true;
}

}  // namespace irbnav::drivers::gx3
