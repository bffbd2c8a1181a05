#pragma once
/// @file
/// Gx3Device: the host side of a GX3-35 over any hal::ByteStream (serial, USB CDC-ACM, a replay, a test
/// double): commands with timeouts, retries and NACK codes; the bring-up of docs/mip-protocol.md §3;
/// baud changes; streaming. Every byte read goes through one Gx3StreamDecoder, so data that arrives while a
/// command waits for its reply is decoded and passed to the listener, never dropped (docs/mip-protocol.md §3: "let data
/// packets through"). A reply is matched by its descriptor set and the ACK field's echo of the command.
///
/// Time: `now` is the platform's monotonic clock (hal::monotonicNow() on the host), injected so tests run on
/// a fake clock; timeouts are measured on it. Ownership: the port, the listener and the baud switch belong to
/// the caller and outlive the device. Blocking: each call blocks at most its timeout × attempts. Never
/// allocates; single-threaded.

#include <array>
#include <cstdint>

#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "irbnav/drivers/gx3/mip_commands.hpp"
#include "irbnav/drivers/gx3/mip_reply_decode.hpp"
#include "irbnav/hal/baud_rate_control.hpp"
#include "irbnav/hal/byte_stream.hpp"

namespace irbnav::drivers::gx3 {

enum class CommandOutcome : std::uint8_t {
  kAck,         ///< Acknowledged (code 0).
  kNack,        ///< Refused: `nack_code` says why (mipAckCodeName).
  kTimeout,     ///< No reply within the timeout, after every attempt.
  kLinkError,   ///< The port reported kDisconnected or kIoError (`link_status`).
  kBadRequest,  ///< The command could not be encoded (too large).
};
const char* commandOutcomeName(CommandOutcome o);

struct CommandResult {
  CommandOutcome outcome = CommandOutcome::kTimeout;
  std::uint8_t set = 0, command = 0;
  std::uint8_t nack_code = 0;
  std::uint8_t attempts = 0;
  hal::Status link_status = hal::Status::kOk;
  CommandReplies replies{};  ///< The reply packet (ACK fields and reply data) when one came.
  bool ok() const { return outcome == CommandOutcome::kAck; }
};

struct Gx3DeviceConfig {
  hal::DurationUs command_timeout_us = 1'000'000;  ///< SDK1's timeout for ordinary commands (docs/mip-protocol.md §3).
  std::uint8_t attempts = 3;                        ///< Sends per command before kTimeout.
  hal::DurationUs read_slice_us = 20'000;           ///< Longest single read while waiting.
  hal::DurationUs baud_settle_us = 250'000;         ///< Pause after switching the port's baud (docs/mip-protocol.md §3).
  Gx3DecoderConfig decoder{};
};

/// What to stream: bring-up turns this into the AHRS and GPS message formats.
struct StreamRequest {
  std::uint16_t ahrs_rate_hz = 100;  ///< Must divide the AHRS base rate (1000 Hz); 0 = AHRS off.
  bool increments = false;           ///< Δθ/Δv (0x07/0x08) instead of accel/gyro (0x04/0x05).
  bool magnetometer = false;         ///< Add 0x06.
  bool quaternion = false;           ///< Add 0x0A (for the navigator's drift-from-device mode).
  bool gps_correlation = false;      ///< Add 0x12 (AHRS on GPS time).
  std::uint16_t gps_rate_hz = 0;     ///< Must divide the GPS base rate (4 Hz); 0 = GPS off.
  std::uint32_t baud = 115200;       ///< The link's baud for the bandwidth check; 0 = USB (no check).
  bool save_as_startup = false;      ///< Save both formats (function 3) after applying them.
};

enum class BringUpStep : std::uint8_t {
  kIdle, kPing, kDeviceInfo, kCommMode, kBaseRates, kFormats, kSignalConditioning, kAhrsFormat, kGpsFormat,
  kReadBack, kSave, kStreams, kResume, kDone,
};
const char* bringUpStepName(BringUpStep s);

enum class BringUpError : std::uint8_t {
  kNone,
  kCommandFailed,    ///< A command was NACKed, timed out or the link failed: see `command`.
  kWrongModel,       ///< The device is not a GX3-35 (model number not "6225-…").
  kUnsupportedRate,  ///< A requested rate does not divide the device's base rate.
  kBandwidth,        ///< The format needs more bytes per second than the baud rate carries.
  kFormatMismatch,   ///< The format read back differs from the one applied.
};
const char* bringUpErrorName(BringUpError e);

struct BringUpResult {
  BringUpError error = BringUpError::kNone;
  BringUpStep step = BringUpStep::kIdle;  ///< The step that failed, or kDone.
  CommandResult command{};                ///< The failing command, when error is kCommandFailed.
  DeviceInfo device_info{};
  std::uint16_t ahrs_base_rate_hz = 0, gps_base_rate_hz = 0;
  std::array<FormatEntry, 8> ahrs_format{}, gps_format{};
  std::uint8_t ahrs_count = 0, gps_count = 0;
  std::uint32_t load_bytes_per_s = 0;      ///< What the formats need (header + fields + checksum).
  std::uint32_t capacity_bytes_per_s = 0;  ///< What the baud carries (8N1: baud / 10), 0 for USB.
  bool ok() const { return error == BringUpError::kNone; }
};

/// Bytes per second a format needs: per base tick on which any field is due, 6 bytes of header and checksum,
/// plus each due field's length (DCP p. 24 packing). Exact for the uniform decimations bring-up uses.
std::uint32_t formatBytesPerSecond(Gx3Stream stream, std::span<const FormatEntry> entries, std::uint16_t base_rate_hz);
/// The most a link carries: 8N1 framing spends 10 bits a byte. The bring-up refuses loads above 90 % of it.
constexpr std::uint32_t linkBytesPerSecond(std::uint32_t baud) { return baud / 10; }

class Gx3Device {
 public:
  using NowFn = hal::TimeUs (*)();
  Gx3Device(hal::ByteStream& port, NowFn now, Gx3Listener& listener, const Gx3DeviceConfig& config = Gx3DeviceConfig{});

  /// Sends `packet` (one command field, descriptor `command`) and waits for its ACK/NACK, resending on timeout.
  CommandResult command(const MipPacket& packet, std::uint8_t command);
  /// The bring-up sequence of docs/mip-protocol.md §3 for `request`; stops at the first failing step.
  BringUpResult bringUp(const StreamRequest& request);
  /// 0x0C 0x40: ACKed at the old rate, then the port switches and a ping confirms the new rate. If the ping
  /// fails the port is switched back and the result says kTimeout.
  CommandResult changeBaud(std::uint32_t baud, hal::BaudRateControl& port_baud);
  /// Reads once (waiting at most timeout_us) and decodes; abandons stale partial packets on a timeout.
  hal::Status pump(hal::DurationUs timeout_us);

  const Gx3StreamDecoder& decoder() const { return decoder_; }
  Gx3StreamDecoder& decoder() { return decoder_; }

 private:
  class Tap final : public Gx3Listener {
   public:
    Tap(Gx3Device& d, Gx3Listener& user) : device_(d), user_(user) {}
    void onPacket(const MipPacketView& p) override { user_.onPacket(p); }
    void onAhrs(const AhrsPacket& p, hal::TimeUs t, const MipPacketView& v) override { user_.onAhrs(p, t, v); }
    void onGps(const GpsPacket& p, hal::TimeUs t, const MipPacketView& v) override { user_.onGps(p, t, v); }
    void onImu(const hal::ImuSample& s) override { user_.onImu(s); }
    void onAttitude(const hal::AttitudeSample& s) override { user_.onAttitude(s); }
    void onGnss(const hal::GnssFix& f) override { user_.onGnss(f); }
    void onReply(const CommandReplies& r, const MipPacketView& v) override;

   private:
    Gx3Device& device_;
    Gx3Listener& user_;
  };

  hal::Status readOnce(hal::DurationUs timeout_us);
  bool step(BringUpResult& out, BringUpStep s, const MipPacket& packet, std::uint8_t command);

  hal::ByteStream& port_;
  NowFn now_;
  Gx3DeviceConfig config_;
  Tap tap_;
  Gx3StreamDecoder decoder_;
  // The command being waited for.
  bool waiting_ = false;
  std::uint8_t wait_set_ = 0, wait_command_ = 0;
  bool got_reply_ = false;
  CommandReplies reply_{};
};

}  // namespace irbnav::drivers::gx3
