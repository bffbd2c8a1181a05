#pragma once
/// @file
/// Command encoders of the GX3-35 (docs/mip-protocol.md §2.1-2.3 and §8.1; DCP pp. 28-70): each
/// returns one finished packet, byte-exact against the golden vectors G1-G33 (docs/mip-protocol.md §8.2). Descriptor constants
/// here are shared with the reply decoder and the emulator. Pure; never allocates.
///
/// Errata applied: Device Reset is the 2-byte form (E7); function selectors are 1..5 (E6 is a negative
/// example); format reads/saves send the function and N = 0 (G17, G21; the device also takes G20's function-only form).

#include <cstdint>
#include <span>

#include "irbnav/drivers/gx3/mip_packet_builder.hpp"

namespace irbnav::drivers::gx3 {

// Command sets (DCP p. 8).
inline constexpr std::uint8_t kSetBase = 0x01;
inline constexpr std::uint8_t kSet3dm = 0x0C;
inline constexpr std::uint8_t kSetSystem = 0x7F;
inline constexpr std::uint8_t kFieldAckNack = 0xF1;  ///< First field of every reply (DCP pp. 13-14).

// Base set 0x01 (DCP pp. 28-34).
inline constexpr std::uint8_t kCmdPing = 0x01;
inline constexpr std::uint8_t kCmdSetIdle = 0x02;
inline constexpr std::uint8_t kCmdGetDeviceInfo = 0x03;
inline constexpr std::uint8_t kCmdGetDescriptorSets = 0x04;
inline constexpr std::uint8_t kCmdBuiltInTest = 0x05;
inline constexpr std::uint8_t kCmdResume = 0x06;
inline constexpr std::uint8_t kCmdDeviceReset = 0x7E;
// 3DM set 0x0C (DCP pp. 35-68).
inline constexpr std::uint8_t kCmdPollAhrs = 0x01;
inline constexpr std::uint8_t kCmdPollGps = 0x02;
inline constexpr std::uint8_t kCmdAhrsBaseRate = 0x06;
inline constexpr std::uint8_t kCmdGpsBaseRate = 0x07;
inline constexpr std::uint8_t kCmdAhrsMessageFormat = 0x08;
inline constexpr std::uint8_t kCmdGpsMessageFormat = 0x09;
inline constexpr std::uint8_t kCmdStreamControl = 0x11;
inline constexpr std::uint8_t kCmdStartupSettings = 0x30;
inline constexpr std::uint8_t kCmdGpsDynamicsMode = 0x34;
inline constexpr std::uint8_t kCmdSignalConditioning = 0x35;
inline constexpr std::uint8_t kCmdAhrsTimestamp = 0x36;
inline constexpr std::uint8_t kCmdCaptureGyroBias = 0x39;
inline constexpr std::uint8_t kCmdUartBaud = 0x40;
inline constexpr std::uint8_t kCmdDeviceStatus = 0x64;
// System set 0x7F (DCP pp. 69-70).
inline constexpr std::uint8_t kCmdCommunicationMode = 0x10;

/// Function selector, the first command byte where listed (DCP p. 15).
enum class MipFunction : std::uint8_t { kApply = 1, kRead = 2, kSave = 3, kLoad = 4, kDefault = 5 };

/// Stream device of 0x0C 0x11 / 0x61.
enum class Gx3Stream : std::uint8_t { kAhrs = 1, kGps = 2 };

/// One entry of a message format: a data descriptor and its decimation of the set's base rate.
struct FormatEntry {
  std::uint8_t descriptor = 0;
  std::uint16_t decimation = 0;
};
/// Most entries one format field can hold: (255 - 2 - 2) / 3.
inline constexpr std::size_t kMaxFormatEntries = 83;

/// The GX3-35's model number (DCP p. 66; "6225-…" in device info).
inline constexpr std::uint16_t kGx335ModelNumber = 6225;

MipPacket encodePing();                // G1
MipPacket encodeSetIdle();             // G3
MipPacket encodeGetDeviceInfo();       // G5
MipPacket encodeGetDescriptorSets();   // G6
MipPacket encodeBuiltInTest();         // G7
MipPacket encodeResume();              // G4
MipPacket encodeDeviceReset();         // G8 (2-byte form, E7)
/// Poll AHRS/GPS (G22, G23): suppress_ack, then the descriptors (empty = the stored format).
MipPacket encodePoll(Gx3Stream stream, bool suppress_ack, std::span<const std::uint8_t> descriptors);
MipPacket encodeGetAhrsBaseRate();  // G24
MipPacket encodeGetGpsBaseRate();   // G25
/// AHRS/GPS Message Format (G15-G21): apply writes the entries; read/save/load/default send N = 0 (G17, G21).
MipPacket encodeMessageFormat(Gx3Stream stream, MipFunction function, std::span<const FormatEntry> entries);
/// Stream control for one or both devices in one packet (G12-G14).
MipPacket encodeStreamControl(MipFunction function, std::span<const Gx3Stream> devices, bool enable);
MipPacket encodeStartupSettings(MipFunction function);  // G26 (3, 4 or 5)
MipPacket encodeGpsDynamicsMode(MipFunction function, std::uint8_t mode);  // G30
/// AHRS signal conditioning (G31), values as in §2.2.
struct SignalConditioning {
  std::uint16_t orientation_decimation = 10;
  std::uint16_t flags = 0x0003;
  std::uint8_t accel_gyro_filter_width = 15;
  std::uint8_t mag_filter_width = 17;
  std::uint16_t up_compensation_s = 10;
  std::uint16_t north_compensation_s = 10;
  std::uint8_t mag_power_bandwidth = 1;
  std::uint16_t reserved = 0;
};
MipPacket encodeSignalConditioning(MipFunction function, const SignalConditioning& s);
/// The 13 bytes of signal conditioning values (command after the function byte; reply 0x0C 0x86).
void writeSignalConditioning(BeWriter& w, const SignalConditioning& s);
SignalConditioning readSignalConditioning(BeReader& r);
MipPacket encodeAhrsTimestamp(MipFunction function, std::uint8_t field, std::uint32_t value);  // G32
MipPacket encodeCaptureGyroBias(std::uint16_t duration_ms);                                      // G33
MipPacket encodeUartBaud(MipFunction function, std::uint32_t baud);                              // G27
MipPacket encodeDeviceStatus(std::uint16_t model, std::uint8_t selector);                        // G29
MipPacket encodeCommunicationMode(MipFunction function, std::uint8_t mode);                      // G28

}  // namespace irbnav::drivers::gx3
