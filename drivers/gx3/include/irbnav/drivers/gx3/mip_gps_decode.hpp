#pragma once
/// @file
/// Decode of the GX3-35 GPS data set 0x81 (docs/mip-protocol.md §2.5; DCP pp. 83-93): pure
/// functions from a framed packet to typed values in the receiver's units, then one visible conversion to
/// hal::GnssFix. Big-endian (DCP p. 14). Field lengths (length byte included):
///   0x03 LLH (44)            0x04 ECEF position (32)   0x05 NED velocity (36)   0x06 ECEF velocity (20)
///   0x07 DOP (32)            0x08 UTC time (15)        0x09 GPS time (14)       0x0A clock info (28)
///   0x0B fix info (8)        0x0C SV info (14; one SV per packet)             0x0D hardware status (7)
/// Every field ends in a U16 of valid flags (bits per field: docs/mip-protocol.md §2.5). A known field with another
/// length makes the packet malformed; a non-finite float or double anywhere rejects it, and a value flagged
/// valid outside its documented range (latitude beyond ±90°, time of week outside a week, a month of 13, a
/// fix type above 4) rejects it too. Unknown fields (0x01/0x02 wrapped NMEA/UBX) are skipped by length and
/// counted. Never allocates.

#include <array>
#include <cstdint>

#include "irbnav/drivers/gx3/mip_ahrs_decode.hpp"
#include "irbnav/drivers/gx3/mip_parser.hpp"
#include "irbnav/hal/gnss_fix.hpp"

namespace irbnav::drivers::gx3 {

inline constexpr std::uint8_t kDataSetGps = 0x81;  ///< GPS data set (DCP p. 83).
inline constexpr std::uint8_t kFieldGpsLlh = 0x03;
inline constexpr std::uint8_t kFieldGpsEcefPosition = 0x04;
inline constexpr std::uint8_t kFieldGpsNedVelocity = 0x05;
inline constexpr std::uint8_t kFieldGpsEcefVelocity = 0x06;
inline constexpr std::uint8_t kFieldGpsDop = 0x07;
inline constexpr std::uint8_t kFieldGpsUtcTime = 0x08;
inline constexpr std::uint8_t kFieldGpsTime = 0x09;
inline constexpr std::uint8_t kFieldGpsClockInfo = 0x0A;
inline constexpr std::uint8_t kFieldGpsFixInfo = 0x0B;
inline constexpr std::uint8_t kFieldGpsSvInfo = 0x0C;
inline constexpr std::uint8_t kFieldGpsHardwareStatus = 0x0D;

enum GpsFieldBits : std::uint16_t {
  kHasLlh = 1u << 0,
  kHasEcefPosition = 1u << 1,
  kHasNedVelocity = 1u << 2,
  kHasEcefVelocity = 1u << 3,
  kHasDop = 1u << 4,
  kHasUtcTime = 1u << 5,
  kHasGpsTime = 1u << 6,
  kHasClockInfo = 1u << 7,
  kHasFixInfo = 1u << 8,
  kHasSvInfo = 1u << 9,
  kHasHardwareStatus = 1u << 10,
};

struct GpsLlh {  // 0x03 (p. 84); valid: 0x01 lat/lon, 0x02 ellipsoid h, 0x04 MSL h, 0x08 h acc, 0x10 v acc
  double lat_deg = 0, lon_deg = 0, h_ellipsoid_m = 0, h_msl_m = 0;
  float horizontal_accuracy_m = 0, vertical_accuracy_m = 0;
  std::uint16_t valid = 0;
};
struct GpsEcefPosition {  // 0x04 (p. 85); valid: 0x01 position, 0x02 accuracy
  std::array<double, 3> p_m{};
  float accuracy_m = 0;
  std::uint16_t valid = 0;
};
struct GpsNedVelocity {  // 0x05 (p. 86); valid: 0x01 v, 0x02 speed, 0x04 ground speed, 0x08 heading, 0x10/0x20 acc
  std::array<float, 3> v_mps{};
  float speed_mps = 0, ground_speed_mps = 0, heading_deg = 0, speed_accuracy_mps = 0, heading_accuracy_deg = 0;
  std::uint16_t valid = 0;
};
struct GpsEcefVelocity {  // 0x06 (p. 87); valid: 0x01 velocity, 0x02 accuracy
  std::array<float, 3> v_mps{};
  float accuracy_mps = 0;
  std::uint16_t valid = 0;
};
struct GpsDop {  // 0x07 (p. 88); valid: 0x01 G .. 0x40 E
  float gdop = 0, pdop = 0, hdop = 0, vdop = 0, tdop = 0, ndop = 0, edop = 0;
  std::uint16_t valid = 0;
};
struct GpsUtcTime {  // 0x08 (p. 89); valid: 0x01 time/date, 0x02 leap seconds known
  std::uint16_t year = 0;
  std::uint8_t month = 0, day = 0, hour = 0, minute = 0, second = 0;
  std::uint32_t millisecond = 0;
  std::uint16_t valid = 0;
};
struct GpsClockInfo {  // 0x0A (p. 90); valid: 0x01 bias, 0x02 drift, 0x04 accuracy
  double bias_s = 0, drift_sps = 0, accuracy_s = 0;
  std::uint16_t valid = 0;
};
struct GpsFixInfo {  // 0x0B (p. 91); valid: 0x01 type, 0x02 SV count, 0x04 fix flags
  std::uint8_t fix_type = 3;  ///< 0 3D, 1 2D, 2 time only, 3 none, 4 invalid.
  std::uint8_t sv_count = 0;
  std::uint16_t fix_flags = 0, valid = 0;
};
struct GpsSvInfo {  // 0x0C (p. 92); SV flags 0x1 used, 0x2 healthy
  std::uint8_t channel = 0, sv_id = 0;
  std::uint16_t cn0_dbhz = 0;
  std::int16_t azimuth_deg = 0, elevation_deg = 0;
  std::uint16_t sv_flags = 0, valid = 0;
};
struct GpsHardwareStatus {  // 0x0D (p. 93); 1 Hz only
  std::uint8_t sensor_state = 2;   ///< 0 off, 1 on, 2 unknown.
  std::uint8_t antenna_state = 5;  ///< 1 init, 2 short, 3 open, 4 good, 5 unknown.
  std::uint8_t antenna_power = 2;  ///< 0 off, 1 on, 2 unknown.
  std::uint16_t valid = 0;
};

/// The fields of one GPS packet, in the receiver's units.
struct GpsPacket {
  std::uint16_t fields = 0;  ///< GpsFieldBits present.
  GpsLlh llh{};
  GpsEcefPosition ecef_position{};
  GpsNedVelocity ned_velocity{};
  GpsEcefVelocity ecef_velocity{};
  GpsDop dop{};
  GpsUtcTime utc{};
  GpsTime gps_time{};  ///< 0x09 (p. 90): valid bits 0x01 time of week, 0x02 week.
  GpsClockInfo clock{};
  GpsFixInfo fix{};
  GpsSvInfo sv{};
  GpsHardwareStatus hardware{};
  std::uint32_t unknown_fields = 0;
};

/// True for the GPS fields this decoder knows (DCP pp. 83-93).
bool isKnownGpsField(std::uint8_t descriptor);
/// Data bytes of a known field (its field length − 2); 0 for an unknown descriptor.
std::size_t gpsFieldDataLength(std::uint8_t descriptor);

/// Decodes a GPS packet. kWrongSet for another descriptor set.
DataDecodeStatus decodeGps(const MipPacketView& packet, GpsPacket& out);

/// The one conversion to hal::GnssFix: needs LLH with its lat/lon valid bit; velocity, fix info and GPS
/// time are copied when present and valid. False otherwise.
bool toGnssFix(const GpsPacket& p, hal::TimeUs t_meas_us, hal::TimeUs t_rx_us, hal::GnssFix& out);

}  // namespace irbnav::drivers::gx3
