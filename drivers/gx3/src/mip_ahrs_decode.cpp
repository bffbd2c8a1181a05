#include "irbnav/drivers/gx3/mip_ahrs_decode.hpp"

#include <cmath>
#include <cstring>

namespace irbnav::drivers::gx3 {

namespace {

std::uint32_t readU32(const std::uint8_t* p) {
  return (static_cast<std::uint32_t>(p[0]) << 24) | (static_cast<std::uint32_t>(p[1]) << 16) |
         (static_cast<std::uint32_t>(p[2]) << 8) | static_cast<std::uint32_t>(p[3]);
}

float readF32(const std::uint8_t* p) {
  const std::uint32_t bits = readU32(p);
  float f;
  std::memcpy(&f, &bits, sizeof f);  // IEEE-754 single, big-endian on the wire (DCP p. 14)
  return f;
}

template <std::size_t N>
bool readFloats(const MipField& f, std::array<float, N>& out) {
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = readF32(f.data.data() + 4 * i);
    if (!std::isfinite(out[i])) return false;
  }
  return true;
}

/// Data length (field length - 2) of each known field; 0 for unknown.
std::size_t expectedDataLength(std::uint8_t descriptor) {
  switch (descriptor) {
    case kFieldScaledAccel:
    case kFieldScaledGyro:
    case kFieldScaledMag:
    case kFieldDeltaTheta:
    case kFieldDeltaVelocity:
    case kFieldEuler: return 12;
    case kFieldQuaternion: return 16;
    case kFieldInternalTimestamp: return 4;
    default: return 0;
  }
}

}  // namespace

AhrsDecodeStatus decodeAhrs(const MipPacketView& packet, AhrsPacket& out) {
  out = AhrsPacket{};
  if (packet.descriptor_set != kDataSetAhrs) return AhrsDecodeStatus::kNotAhrs;
  MipFieldIterator it(packet.payload);
  MipField f;
  while (it.next(f)) {
    const std::size_t want = expectedDataLength(f.descriptor);
    if (want == 0) {
      ++out.unknown_fields;
      continue;
    }
    if (f.data.size() != want) return AhrsDecodeStatus::kMalformedField;
    bool finite = true;
    switch (f.descriptor) {
      case kFieldScaledAccel: finite = readFloats(f, out.accel_g); out.fields |= kHasAccel; break;
      case kFieldScaledGyro: finite = readFloats(f, out.gyro_radps); out.fields |= kHasGyro; break;
      case kFieldScaledMag: finite = readFloats(f, out.mag_gauss); out.fields |= kHasMag; break;
      case kFieldDeltaTheta: finite = readFloats(f, out.delta_theta_rad); out.fields |= kHasDeltaTheta; break;
      case kFieldDeltaVelocity: finite = readFloats(f, out.delta_velocity_gs); out.fields |= kHasDeltaVelocity; break;
      case kFieldQuaternion: finite = readFloats(f, out.q); out.fields |= kHasQuaternion; break;
      case kFieldEuler: finite = readFloats(f, out.euler_rad); out.fields |= kHasEuler; break;
      case kFieldInternalTimestamp:
        out.timestamp_ticks = readU32(f.data.data());
        out.fields |= kHasTimestamp;
        break;
      default: break;
    }
    if (!finite) return AhrsDecodeStatus::kNonFinite;
  }
  return AhrsDecodeStatus::kOk;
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

}  // namespace irbnav::drivers::gx3
