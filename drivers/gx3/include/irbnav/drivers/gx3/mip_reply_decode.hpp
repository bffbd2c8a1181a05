#pragma once
/// @file
/// Decode of replies in the Base 0x01, 3DM 0x0C and System 0x7F sets (docs/mip-protocol.md §2.1-2.3,
/// §3; DCP pp. 13-14, 28-71). A reply packet holds one ACK/NACK field (0xF1: U8 echo of the command, U8
/// error code) per command, in order, each optionally followed by a reply-data field (descriptor ≥ 0x80).
/// Reply fields decoded: 01/81 device info, 01/82 descriptor sets, 01/83 BIT; 0C/80 0C/81 message formats,
/// 0C/83 0C/84 base rates, 0C/85 stream state, 0C/86 signal conditioning, 0C/87 baud, 0C/88 stream format,
/// 0C/89 power state, 0C/90 device status (basic 15 bytes; diagnostic kept as its length), 0C/92 GPS
/// dynamics, 0C/93 timestamp, 0C/9A-9D biases and iron; 7F/90 communication mode.
/// A known reply field whose length does not match its layout (including a format whose count N disagrees
/// with its length, erratum E4) makes the packet malformed: nothing from it is used. Unknown reply fields are
/// skipped by length and counted. Command fields (descriptor < 0x80, a host's own echo) are counted too.
/// Device-information strings: 16 ASCII bytes, right-justified with leading spaces (DCP p. 31); they are
/// stored trimmed and NUL-terminated. Never allocates.

#include <array>
#include <cstdint>

#include "irbnav/drivers/gx3/mip_commands.hpp"
#include "irbnav/drivers/gx3/mip_parser.hpp"

namespace irbnav::drivers::gx3 {

/// ACK/NACK error codes (DCP p. 71; SDK1's 0x06 is not in the GX3-35 DCP but is named if it comes).
enum class MipAckCode : std::uint8_t {
  kAck = 0x00,
  kUnknownCommand = 0x01,
  kChecksumInvalid = 0x02,
  kParameterInvalid = 0x03,
  kCommandFailed = 0x04,
  kCommandTimeout = 0x05,
  kUnknownDescriptorSet = 0x06,
};
/// A printable name of an error code ("ack", "unknown command", …; "code 0xNN" style is the caller's).
const char* mipAckCodeName(std::uint8_t code);

struct MipAck {
  std::uint8_t command = 0;  ///< The echoed command descriptor.
  std::uint8_t code = 0;     ///< MipAckCode; 0 = ACK.
};

inline constexpr std::size_t kDeviceInfoStringSize = 16;
struct DeviceInfo {  // 01/81 (DCP p. 31)
  std::uint16_t firmware_version = 0;  ///< Decimal: major = v/1000, minor = (v%1000)/100, patch = v%100.
  std::array<char, kDeviceInfoStringSize + 1> model_name{};
  std::array<char, kDeviceInfoStringSize + 1> model_number{};
  std::array<char, kDeviceInfoStringSize + 1> serial_number{};
  std::array<char, kDeviceInfoStringSize + 1> lot_number{};
  std::array<char, kDeviceInfoStringSize + 1> options{};
};

struct MessageFormat {  // 0C/80, 0C/81: U8 N, N × (U8 descriptor, U16 decimation)
  std::uint8_t count = 0;
  std::array<FormatEntry, kMaxFormatEntries> entries{};
};

struct DeviceStatusBasic {  // 0C/90 selector 1 (DCP p. 67)
  std::uint16_t model = 0;
  std::uint8_t selector = 0, comm_mode = 0, comm_device = 0;  ///< comm_device: 1 serial, 2 USB.
  std::uint32_t settings_flags = 0;
  std::uint16_t com1_state = 0;
  std::uint32_t com1_baud = 0;
};

enum ReplyFieldBits : std::uint32_t {
  kReplyDeviceInfo = 1u << 0,
  kReplyDescriptorSets = 1u << 1,
  kReplyBuiltInTest = 1u << 2,
  kReplyAhrsFormat = 1u << 3,
  kReplyGpsFormat = 1u << 4,
  kReplyAhrsBaseRate = 1u << 5,
  kReplyGpsBaseRate = 1u << 6,
  kReplyStreamState = 1u << 7,
  kReplySignalConditioning = 1u << 8,
  kReplyBaud = 1u << 9,
  kReplyStreamFormat = 1u << 10,
  kReplyPowerState = 1u << 11,
  kReplyDeviceStatus = 1u << 12,
  kReplyGpsDynamics = 1u << 13,
  kReplyTimestamp = 1u << 14,
  kReplyAccelBias = 1u << 15,
  kReplyGyroBias = 1u << 16,
  kReplyHardIron = 1u << 17,
  kReplySoftIron = 1u << 18,
  kReplyCommMode = 1u << 19,
};

inline constexpr std::size_t kMaxAcks = 63;            ///< 255 / 4.
inline constexpr std::size_t kMaxDescriptorPairs = 126;  ///< (255 - 2) / 2.

struct CommandReplies {
  std::uint8_t descriptor_set = 0;
  std::uint8_t ack_count = 0;
  std::array<MipAck, kMaxAcks> acks{};
  std::uint32_t fields = 0;  ///< ReplyFieldBits present.
  DeviceInfo device_info{};
  std::uint8_t descriptor_count = 0;
  std::array<std::uint16_t, kMaxDescriptorPairs> descriptors{};  ///< MSB set, LSB descriptor.
  std::uint32_t bit_flags = 0;
  MessageFormat ahrs_format{}, gps_format{};
  std::uint16_t ahrs_base_rate_hz = 0, gps_base_rate_hz = 0;
  std::uint8_t stream_device = 0, stream_enabled = 0;
  SignalConditioning signal_conditioning{};
  std::uint32_t baud = 0;
  std::uint8_t stream_format_device = 0, stream_format = 0;
  std::uint8_t power_device = 0, power_state = 0;
  DeviceStatusBasic device_status{};
  std::uint8_t device_status_length = 0;  ///< 15 basic, 105 diagnostic (the latter kept undecoded).
  std::uint8_t gps_dynamics_mode = 0;
  std::uint8_t timestamp_field = 0;
  std::uint32_t timestamp_value = 0;
  std::array<float, 3> accel_bias{}, gyro_bias{}, hard_iron{};
  std::array<float, 9> soft_iron{};
  std::uint8_t comm_mode = 0;
  std::uint32_t unknown_fields = 0;  ///< Reply fields this decoder does not know, skipped by length.
  std::uint32_t command_fields = 0;  ///< Command fields (< 0x80) seen in the packet, skipped.

  /// The ACK of `command`, or nullptr.
  const MipAck* ackFor(std::uint8_t command) const;
};

enum class ReplyDecodeStatus : std::uint8_t { kOk, kNotCommandSet, kMalformedField };

/// Decodes a packet of set 0x01, 0x0C or 0x7F (others: kNotCommandSet).
ReplyDecodeStatus decodeReplies(const MipPacketView& packet, CommandReplies& out);

/// True for the command sets the GX3-35 answers in.
constexpr bool isGx3CommandSet(std::uint8_t set) { return set == kSetBase || set == kSet3dm || set == kSetSystem; }

}  // namespace irbnav::drivers::gx3
