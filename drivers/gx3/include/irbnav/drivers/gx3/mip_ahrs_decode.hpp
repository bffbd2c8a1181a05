#pragma once
/// @file
/// Decode of the GX3-35 AHRS data set 0x80 (../shared/docs/mip-gx3-35.md §2.4; DCP pp. 72-82): pure
/// functions from a framed packet to typed values, then one visible conversion to hal::ImuSample in SI.
///
/// Big-endian IEEE-754 floats (DCP p. 14). Fields and their exact lengths (field length byte included):
///   0x04 scaled accel, 3 floats, g (14)        0x05 scaled gyro, 3 floats, rad/s (14)
///   0x06 scaled mag, 3 floats, Gauss (14)      0x07 delta theta, 3 floats, rad (14)
///   0x08 delta velocity, 3 floats, g·s (14)    0x0A quaternion q0..q3, q0 scalar (18)
///   0x0C Euler roll, pitch, yaw, rad (14)      0x0E internal timestamp, U32 of 16 µs ticks (6)
/// A known field with another length makes the packet malformed (rejected, counted by the caller); a
/// non-finite float (the DCP's own example G34 holds a NaN, erratum E2) rejects it too. Unknown fields are
/// skipped by length and counted. Never allocates.

#include <array>
#include <cstdint>

#include "irbnav/drivers/gx3/mip_parser.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::gx3 {

inline constexpr std::uint8_t kDataSetAhrs = 0x80;          ///< AHRS data set (DCP p. 72).
inline constexpr std::uint8_t kFieldScaledAccel = 0x04;     ///< Scaled Accelerometer Vector (p. 73).
inline constexpr std::uint8_t kFieldScaledGyro = 0x05;      ///< Scaled Gyro Vector (p. 73).
inline constexpr std::uint8_t kFieldScaledMag = 0x06;       ///< Scaled Magnetometer Vector (p. 74).
inline constexpr std::uint8_t kFieldDeltaTheta = 0x07;      ///< Delta Theta Vector (p. 74).
inline constexpr std::uint8_t kFieldDeltaVelocity = 0x08;   ///< Delta Velocity Vector (p. 75).
inline constexpr std::uint8_t kFieldQuaternion = 0x0A;      ///< Quaternion (p. 76).
inline constexpr std::uint8_t kFieldEuler = 0x0C;           ///< Euler Angles (p. 77).
inline constexpr std::uint8_t kFieldInternalTimestamp = 0x0E;  ///< Internal Timestamp (p. 78).

/// g to m/s² (the DCP's own factor, §2.4).
inline constexpr double kGx3GravityMps2 = 9.80665;

enum class AhrsDecodeStatus : std::uint8_t { kOk, kNotAhrs, kMalformedField, kNonFinite };

enum AhrsFieldBits : std::uint16_t {
  kHasAccel = 1u << 0,
  kHasGyro = 1u << 1,
  kHasMag = 1u << 2,
  kHasDeltaTheta = 1u << 3,
  kHasDeltaVelocity = 1u << 4,
  kHasQuaternion = 1u << 5,
  kHasEuler = 1u << 6,
  kHasTimestamp = 1u << 7,
};

/// The fields of one AHRS packet, in the device's units.
struct AhrsPacket {
  std::uint16_t fields = 0;               ///< AhrsFieldBits present.
  std::array<float, 3> accel_g{};
  std::array<float, 3> gyro_radps{};
  std::array<float, 3> mag_gauss{};
  std::array<float, 3> delta_theta_rad{};
  std::array<float, 3> delta_velocity_gs{};
  std::array<float, 4> q{};               ///< q0 (scalar) .. q3: V_sensor = Q⁻¹ V_earth Q (DCP p. 76).
  std::array<float, 3> euler_rad{};       ///< roll, pitch, yaw.
  std::uint32_t timestamp_ticks = 0;      ///< 62,500 per second, wraps at 2³² (tick_unwrapper.hpp).
  std::uint32_t unknown_fields = 0;       ///< Skipped by length.
};

/// Decodes an AHRS packet. kNotAhrs for another descriptor set (the caller routes by set).
AhrsDecodeStatus decodeAhrs(const MipPacketView& packet, AhrsPacket& out);

/// The one conversion to SI: an IMU sample from an AHRS packet that has accel and gyro (kRate) or delta
/// theta and delta velocity (kIncrement, prefer_increments or no rates; dt_us = the data period).
/// False when the packet has neither pair.
bool toImuSample(const AhrsPacket& p, hal::TimeUs t_meas_us, hal::TimeUs t_rx_us, hal::DurationUs period_us,
                 bool prefer_increments, hal::ImuSample& out);

}  // namespace irbnav::drivers::gx3
