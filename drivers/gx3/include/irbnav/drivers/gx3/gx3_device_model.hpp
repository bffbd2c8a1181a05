#pragma once
/// @file
/// Gx3DeviceModel: the device side of the GX3-35's MIP protocol, for the emulator (`irbnav emulate`) and the
/// bench tests. It answers commands as docs/mip-protocol.md §2-3 describe (ACK/NACK with the DCP's
/// error codes, replies, one ACK field per command in a multi-command packet) and streams AHRS and GPS data
/// at the configured decimations of the base rates, packed as the device packs them (DCP p. 24: each packet
/// holds the fields whose schedule falls on that base tick, all sampled at that instant).
///
/// Commands answered: Base 01 02 03 04 05 06 7E; 3DM 01 02 06 07 08 09 11 30 34 35 36 40 64; System 10.
/// NACKs: unknown command (0x01); a format with an unknown descriptor, a zero decimation, Δθ/Δv at a rate other
/// than the orientation rate, or other out-of-range parameters (0x03). Communication modes other than 1 and
/// the wrapped-raw stream format are NACKed (0x03): the emulator speaks standard MIP only (a documented
/// limitation). A baud change is ACKed at the old rate and then reported by pendingBaud() for the platform.
///
/// Time: everything is driven by the caller's clock (receive(now), advance(now)); the device clock is the
/// caller's time since construction, so its 0x0E ticks are that time / 16 µs, wrapping at 2³² as on the
/// device. Data values come from a Gx3ModelSource. Faults (Gx3Faults) drop output bytes, corrupt checksums or
/// stall the output, on request. Output goes to a fixed 64 KiB queue (overflow is counted, as a real UART
/// FIFO would lose it). Never allocates.

#include <array>
#include <cstdint>
#include <span>

#include "irbnav/drivers/gx3/mip_ahrs_decode.hpp"
#include "irbnav/drivers/gx3/mip_commands.hpp"
#include "irbnav/drivers/gx3/mip_gps_decode.hpp"
#include "irbnav/drivers/gx3/mip_parser.hpp"
#include "irbnav/drivers/gx3/mip_reply_decode.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::gx3 {

/// Where the emulated data comes from. Fill the fields you can; the model copies only the ones in the format.
class Gx3ModelSource {
 public:
  /// AHRS values true at device time t_us; increments span the `period_us` ending at t_us.
  virtual void ahrs(hal::TimeUs t_us, hal::DurationUs period_us, AhrsPacket& out) = 0;
  /// GPS values at device time t_us.
  virtual void gps(hal::TimeUs t_us, GpsPacket& out) = 0;

 protected:
  Gx3ModelSource() = default;
  Gx3ModelSource(const Gx3ModelSource&) = default;
  Gx3ModelSource& operator=(const Gx3ModelSource&) = default;
  ~Gx3ModelSource() = default;
};

struct Gx3ModelIdentity {
  std::uint16_t firmware_version = 1102;  ///< 1.1.02, the DCP's example.
  const char* model_name = "3DM-GX3-35";
  const char* model_number = "6225-4220";
  const char* serial_number = "6225-01319";
  const char* lot_number = "I042Y";
  const char* options = "5g, 300d/s";
  std::uint16_t ahrs_base_rate_hz = 1000;
  std::uint16_t gps_base_rate_hz = 4;
  std::uint32_t baud = 115200;
};

struct Gx3Faults {
  std::uint32_t drop_every_nth_byte = 0;        ///< 0 = off; else drop output byte n, 2n, 3n, …
  std::uint32_t corrupt_every_nth_packet = 0;   ///< 0 = off; else flip a checksum bit of data packet n, 2n, …
  hal::TimeUs stall_at_us = -1;                 ///< Device time at which the output stops (−1 = never) …
  hal::DurationUs stall_for_us = 0;             ///< … for this long (data of that time is never produced).
  bool ignore_commands = false;                 ///< Answer nothing (a hung device): commands time out.
};

struct Gx3ModelCounters {
  std::uint64_t commands = 0, acks = 0, nacks = 0;
  std::uint64_t ahrs_packets = 0, gps_packets = 0;
  std::uint64_t bytes_out = 0, bytes_dropped = 0, packets_corrupted = 0, output_overflow = 0;
  std::uint64_t host_checksum_failures = 0;  ///< Bad packets from the host (answered with nothing).
};

class Gx3DeviceModel {
 public:
  Gx3DeviceModel(Gx3ModelSource& source, const Gx3ModelIdentity& identity = Gx3ModelIdentity{},
                 hal::TimeUs start_us = 0);

  /// Bytes from the host at `now_us`; commands are answered at once (their replies queued).
  void receive(std::span<const std::uint8_t> bytes, hal::TimeUs now_us);
  /// Produces every data packet due up to `now_us`.
  void advance(hal::TimeUs now_us);
  /// Moves up to dst.size() queued output bytes to dst; returns how many.
  std::size_t takeOutput(std::span<std::uint8_t> dst);
  std::size_t outputQueued() const { return out_len_; }
  /// When the next data packet is due (host time), or −1 when nothing streams.
  hal::TimeUs nextDataUs() const;

  void setFaults(const Gx3Faults& f) { faults_ = f; }
  /// The baud rate a 0x0C 0x40 apply asked for since the last call (0 = none); the caller switches its port.
  std::uint32_t takePendingBaud();

  bool ahrsStreaming() const { return ahrs_on_ && !idle_; }
  bool gpsStreaming() const { return gps_on_ && !idle_; }
  std::uint32_t baud() const { return baud_; }
  std::span<const FormatEntry> ahrsFormat() const { return {ahrs_format_.data(), ahrs_count_}; }
  std::span<const FormatEntry> gpsFormat() const { return {gps_format_.data(), gps_count_}; }
  const Gx3ModelCounters& counters() const { return counters_; }

 private:
  void onPacket(const MipPacketView& p, hal::TimeUs now_us);
  std::uint8_t handle(std::uint8_t set, const MipField& f, MipPacketBuilder& reply);
  std::uint8_t handleBase(const MipField& f, MipPacketBuilder& reply);
  std::uint8_t handle3dm(const MipField& f, MipPacketBuilder& reply);
  std::uint8_t handleFormat(bool ahrs, const MipField& f, MipPacketBuilder& reply);
  bool formatValid(bool ahrs, std::span<const FormatEntry> entries) const;
  void emitAhrs(std::uint64_t tick, hal::TimeUs t_dev_us);
  void emitGps(std::uint64_t tick, hal::TimeUs t_dev_us);
  void emitPolled(bool ahrs, hal::TimeUs t_dev_us);
  void stampDeviceTime(AhrsPacket& v, hal::TimeUs t_dev_us) const;
  void defaultFormat(bool ahrs);  ///< Restores the factory default format (accel, gyro, ticks at 100 Hz; GPS at 1 Hz).
  void queue(const MipPacket& p, bool data);
  hal::TimeUs deviceTime(hal::TimeUs host_us) const { return host_us - start_us_; }

  Gx3ModelSource& source_;
  Gx3ModelIdentity identity_;
  hal::TimeUs start_us_;
  Gx3Faults faults_{};
  MipParser parser_;
  std::array<FormatEntry, kMaxFormatEntries> ahrs_format_{}, gps_format_{};
  std::size_t ahrs_count_ = 0, gps_count_ = 0;
  std::array<FormatEntry, kMaxFormatEntries> saved_ahrs_{}, saved_gps_{};
  std::size_t saved_ahrs_count_ = 0, saved_gps_count_ = 0;
  bool ahrs_on_ = true, gps_on_ = true, idle_ = false;
  std::uint32_t baud_;
  std::uint32_t pending_baud_ = 0;
  SignalConditioning signal_{};
  std::uint8_t gps_dynamics_ = 0;
  std::uint32_t tick_offset_ = 0;  ///< Set by 0x0C 0x36 field 1.
  bool poll_ahrs_ = false, poll_gps_ = false, suppress_ack_ = false;
  std::array<FormatEntry, kMaxFormatEntries> poll_ahrs_entries_{}, poll_gps_entries_{};
  std::size_t poll_ahrs_count_ = 0, poll_gps_count_ = 0;
  std::uint64_t next_ahrs_tick_ = 0, next_gps_tick_ = 0;  ///< Base-rate ticks not yet produced.
  std::array<std::uint8_t, 65536> out_{};
  std::size_t out_head_ = 0, out_len_ = 0;
  std::uint64_t out_index_ = 0;  ///< Output bytes offered so far (for drop_every_nth_byte).
  Gx3ModelCounters counters_{};
};

}  // namespace irbnav::drivers::gx3
