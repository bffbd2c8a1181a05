#pragma once
/// @file
/// Decode of the GX3-35 AHRS data set 0x80 (docs/mip-protocol.md §2.4; DCP pp. 72-82): pure
/// functions from a framed packet to typed values, then one visible conversion to hal::ImuSample in SI.
///
/// Big-endian IEEE-754 floats (DCP p. 14). Fields and their exact lengths (field length byte included):
///   0x04 scaled accel, 3 floats, g (14)        0x05 scaled gyro, 3 floats, rad/s (14)
///   0x06 scaled mag, 3 floats, Gauss (14)      0x07 delta theta, 3 floats, rad (14)
///   0x08 delta velocity, 3 floats, g·s (14)    0x0A quaternion q0..q3, q0 scalar (18)
///   0x09 orientation matrix, 9 floats (38)     0x0C Euler roll, pitch, yaw, rad (14)
///   0x0E internal timestamp, U32 of 16 µs ticks (6)
///   0x0F beaconed timestamp: U8 status, U32 s, U32 ns (11; the DCP layout, not SDK2's, erratum E10)
///   0x10 stabilised mag, Gauss (14)            0x11 stabilised accel, g (14)
///   0x12 GPS correlation timestamp: double time of week s, U16 week, U16 flags (14)
/// A known field with another length makes the packet malformed (rejected, counted by the caller); a
/// non-finite float (the DCP's own example G34 holds a NaN, erratum E2) rejects it too, and so does a value
/// outside its documented range (beaconed nanoseconds ≥ 10⁹, a time of week outside [0, 604800) s). Unknown fields are
/// skipped by length and counted. Never allocates.

#include <array>
#include <cstdint>

#include "irbnav/drivers/gx3/mip_decode_status.hpp"
#include "irbnav/drivers/gx3/mip_parser.hpp"
#include "irbnav/hal/attitude_sample.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/plausibility.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::gx3 {

inline constexpr std::uint8_t kDataSetAhrs = 0x80;          ///< AHRS data set (DCP p. 72).
inline constexpr std::uint8_t kFieldScaledAccel = 0x04;     ///< Scaled Accelerometer Vector (p. 73).
inline constexpr std::uint8_t kFieldScaledGyro = 0x05;      ///< Scaled Gyro Vector (p. 73).
inline constexpr std::uint8_t kFieldScaledMag = 0x06;       ///< Scaled Magnetometer Vector (p. 74).
inline constexpr std::uint8_t kFieldDeltaTheta = 0x07;      ///< Delta Theta Vector (p. 74).
inline constexpr std::uint8_t kFieldDeltaVelocity = 0x08;   ///< Delta Velocity Vector (p. 75).
inline constexpr std::uint8_t kFieldOrientationMatrix = 0x09;  ///< Orientation Matrix (p. 75).
inline constexpr std::uint8_t kFieldQuaternion = 0x0A;      ///< Quaternion (p. 76).
inline constexpr std::uint8_t kFieldEuler = 0x0C;           ///< Euler Angles (p. 77).
inline constexpr std::uint8_t kFieldInternalTimestamp = 0x0E;  ///< Internal Timestamp (p. 78).
inline constexpr std::uint8_t kFieldBeaconedTimestamp = 0x0F;  ///< Beaconed Timestamp (p. 79).
inline constexpr std::uint8_t kFieldStabilizedMag = 0x10;    ///< Stabilized Mag Vector "north" (p. 80).
inline constexpr std::uint8_t kFieldStabilizedAccel = 0x11;  ///< Stabilized Accel Vector "up" (p. 81).
inline constexpr std::uint8_t kFieldGpsCorrelationTimestamp = 0x12;  ///< GPS Correlation Timestamp (p. 82).

/// GPS seconds in a week: the range of every time-of-week field.
inline constexpr double kGpsSecondsPerWeek = 604'800.0;

/// g to m/s² (the DCP's own factor, §2.4).
inline constexpr double kGx3GravityMps2 = 9.80665;

using AhrsDecodeStatus = DataDecodeStatus;

enum AhrsFieldBits : std::uint16_t {
  kHasAccel = 1u << 0,
  kHasGyro = 1u << 1,
  kHasMag = 1u << 2,
  kHasDeltaTheta = 1u << 3,
  kHasDeltaVelocity = 1u << 4,
  kHasQuaternion = 1u << 5,
  kHasEuler = 1u << 6,
  kHasTimestamp = 1u << 7,
  kHasOrientationMatrix = 1u << 8,
  kHasBeaconedTimestamp = 1u << 9,
  kHasStabilizedMag = 1u << 10,
  kHasStabilizedAccel = 1u << 11,
  kHasGpsCorrelation = 1u << 12,
};

/// 0x80 0x0F (DCP p. 79): seconds count the device's PPS edges; nanoseconds reset at each edge.
struct BeaconedTimestamp {
  std::uint8_t status = 0;  ///< Bit 0: PPS good (else the internal pseudo-PPS).
  std::uint32_t seconds = 0;
  std::uint32_t nanoseconds = 0;  ///< < 10⁹.
};

/// 0x80 0x12 (DCP p. 82); also the layout of GPS field 0x81 0x09.
struct GpsTime {
  double time_of_week_s = 0.0;  ///< [0, 604800).
  std::uint16_t week = 0;
  std::uint16_t flags = 0;  ///< 0x80 0x12: bit 0 PPS good, bit 1 time refresh (toggles), bit 2 initialised.
};

/// The fields of one AHRS packet, in the device's units.
struct AhrsPacket {
  std::uint16_t fields = 0;               ///< AhrsFieldBits present.
  std::array<float, 3> accel_g{};
  std::array<float, 3> gyro_radps{};
  std::array<float, 3> mag_gauss{};
  std::array<float, 3> delta_theta_rad{};
  std::array<float, 3> delta_velocity_gs{};
  std::array<float, 9> m{};               ///< M11..M33 row-major: V_sensor = M · V_earth (DCP p. 75).
  std::array<float, 4> q{};               ///< q0 (scalar) .. q3: V_sensor = Q⁻¹ V_earth Q (DCP p. 76).
  std::array<float, 3> euler_rad{};       ///< roll, pitch, yaw.
  std::uint32_t timestamp_ticks = 0;      ///< 62,500 per second, wraps at 2³² (tick_unwrapper.hpp).
  BeaconedTimestamp beaconed{};
  std::array<float, 3> stab_mag_gauss{};
  std::array<float, 3> stab_accel_g{};
  GpsTime gps_time{};
  std::uint32_t unknown_fields = 0;       ///< Skipped by length.
};

/// True for the AHRS fields this decoder knows (the GX3-35's, DCP pp. 72-82).
bool isKnownAhrsField(std::uint8_t descriptor);
/// Data bytes of a known field (its field length − 2); 0 for an unknown descriptor.
std::size_t ahrsFieldDataLength(std::uint8_t descriptor);

/// Decodes an AHRS packet. kWrongSet for another descriptor set (the caller routes by set).
AhrsDecodeStatus decodeAhrs(const MipPacketView& packet, AhrsPacket& out);

/// Whether the packet's inertial fields are readings the sensor can have made (hal/plausibility.hpp): the
/// scaled accelerometer and gyro (0x04, 0x05) within `limits`, the increments (0x07, 0x08) within them over
/// `period_us`. A packet with a valid checksum and ±3e38 g is corrupt all the same: the stream decoder drops it
/// whole and counts it by this reason.
hal::ImuCheck checkAhrsRange(const AhrsPacket& p, hal::DurationUs period_us, const hal::ImuLimits& limits);

/// The one conversion to SI: an IMU sample from an AHRS packet that has accel and gyro (kRate) or delta
/// theta and delta velocity (kIncrement, prefer_increments or no rates; dt_us = the data period).
/// False when the packet has neither pair.
bool toImuSample(const AhrsPacket& p, hal::TimeUs t_meas_us, hal::TimeUs t_rx_us, hal::DurationUs period_us,
                 bool prefer_increments, hal::ImuSample& out);

/// The device's attitude (for the navigator's drift-from-device mode): from the quaternion, else from the
/// orientation matrix. Q maps sensor to the device's earth frame (V_sensor = Q⁻¹ V_earth Q), so q_nb = Q;
/// M maps earth to sensor, so the rotation body→earth is Mᵀ. The result is normalised, scalar ≥ 0.
/// False when the packet has neither field or the quaternion's norm is not within 1 ± 0.01.
bool toAttitudeSample(const AhrsPacket& p, hal::TimeUs t_meas_us, hal::TimeUs t_rx_us, hal::AttitudeSample& out);

}  // namespace irbnav::drivers::gx3
