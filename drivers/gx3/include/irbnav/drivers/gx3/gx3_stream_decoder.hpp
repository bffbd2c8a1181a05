#pragma once
/// @file
/// Gx3StreamDecoder: the whole receive path of the GX3-35 from bytes to typed outputs: MIP framing
/// (mip_parser.hpp), routing by descriptor set, decode (AHRS 0x80, GPS 0x81, replies 0x01/0x0C/0x7F), time.
///
/// Time (docs/mip-protocol.md §6): an AHRS packet's internal timestamp (0x0E) is unwrapped
/// (tick_unwrapper.hpp) and mapped onto the host time base (device_time_mapper.hpp); that is its samples'
/// t_meas_us. An AHRS packet without 0x0E is counted as `untimed_ahrs`; its t_meas_us is its receive time
/// and its samples carry kImuFlagTimeFromRx. t_rx_us is always the receive time of the packet's first byte.
/// Increment samples (0x07/0x08) span the time since the previous timed AHRS packet when that is within
/// twice the nominal period, else the nominal period. A tick step over 1.5 periods flags the next sample
/// kImuFlagAfterGap and counts a gap (the DCP's dropped-packet check, p. 78). A device time at or before the
/// previous one (the counter reset by 0x0C 0x36, or a corrupt count that the unwrapper reads as a step back) is
/// re-anchored one nominal period after the previous packet, so device time never goes backwards: counted
/// (clock_steps_back), and the next sample flagged kImuFlagAfterGap.
/// GPS fixes are put on the host time base through the AHRS GPS-correlation timestamp (0x12) when AHRS
/// packets carry both 0x0E and 0x12; otherwise their t_meas_us is their receive time (counted).
/// Rejected packets (any DataDecodeStatus but kOk, a malformed reply, an AHRS packet with an inertial reading
/// beyond the sensor's range) are counted by reason and never reach the listener. Never allocates; single-threaded.

#include <cstdint>
#include <span>

#include "irbnav/drivers/gx3/device_time_mapper.hpp"
#include "irbnav/drivers/gx3/mip_ahrs_decode.hpp"
#include "irbnav/drivers/gx3/mip_gps_decode.hpp"
#include "irbnav/drivers/gx3/mip_parser.hpp"
#include "irbnav/drivers/gx3/mip_reply_decode.hpp"
#include "irbnav/drivers/gx3/tick_unwrapper.hpp"
#include "irbnav/hal/attitude_sample.hpp"
#include "irbnav/hal/gnss_fix.hpp"
#include "irbnav/hal/imu_sample.hpp"

namespace irbnav::drivers::gx3 {

/// Receives the decoder's outputs; every method has an empty default. Pointers and views are valid only
/// during the call.
class Gx3Listener {
 public:
  virtual void onPacket(const MipPacketView& /*packet*/) {}
  virtual void onAhrs(const AhrsPacket& /*p*/, hal::TimeUs /*t_meas_us*/, const MipPacketView& /*packet*/) {}
  virtual void onGps(const GpsPacket& /*p*/, hal::TimeUs /*t_meas_us*/, const MipPacketView& /*packet*/) {}
  virtual void onImu(const hal::ImuSample& /*s*/) {}
  virtual void onAttitude(const hal::AttitudeSample& /*s*/) {}
  virtual void onGnss(const hal::GnssFix& /*f*/) {}
  virtual void onReply(const CommandReplies& /*r*/, const MipPacketView& /*packet*/) {}

 protected:
  Gx3Listener() = default;
  Gx3Listener(const Gx3Listener&) = default;
  Gx3Listener& operator=(const Gx3Listener&) = default;
  ~Gx3Listener() = default;
};

struct Gx3DecodeCounters {
  std::uint64_t ahrs_packets = 0;     ///< Accepted AHRS packets.
  std::uint64_t gps_packets = 0;      ///< Accepted GPS packets.
  std::uint64_t reply_packets = 0;    ///< Accepted reply packets (0x01, 0x0C, 0x7F).
  std::uint64_t unknown_sets = 0;     ///< Valid packets of sets the GX3-35 does not have: ignored.
  std::uint64_t unknown_fields = 0;   ///< Fields skipped by length inside accepted packets.
  std::uint64_t malformed = 0;        ///< Rejected: a known field of the wrong length.
  std::uint64_t non_finite = 0;       ///< Rejected: NaN or infinity.
  std::uint64_t out_of_range = 0;     ///< Rejected: a value outside its documented range.
  std::uint64_t accel_beyond_range = 0;  ///< Rejected AHRS packets: an accelerometer reading beyond the sensor's.
  std::uint64_t gyro_beyond_range = 0;   ///< Rejected AHRS packets: a gyro reading beyond the sensor's range.
  std::uint64_t imu_samples = 0;
  std::uint64_t attitude_samples = 0;
  std::uint64_t gnss_fixes = 0;
  std::uint64_t untimed_ahrs = 0;     ///< AHRS packets without the internal timestamp.
  std::uint64_t ahrs_gaps = 0;        ///< Tick steps over 1.5 nominal periods (dropped packets).
  std::uint64_t clock_steps_back = 0;  ///< Device times at or before the previous one: re-anchored (see the header).
  std::uint64_t gnss_time_from_rx = 0;  ///< GPS fixes timed by their receive time (no correlation yet).
};

struct Gx3DecoderConfig {
  hal::DurationUs packet_timeout_us = mipPacketTimeoutUs(115200);
  hal::DurationUs nominal_ahrs_period_us = 10'000;  ///< The AHRS format's period (1000 Hz / decimation).
  bool prefer_increments = false;  ///< Emit Δθ/Δv samples when a packet has both pairs.
  /// The sensor's range with its margin (hal/plausibility.hpp): an AHRS packet with an inertial reading beyond it
  /// is dropped whole and counted (accel_beyond_range, gyro_beyond_range).
  hal::ImuLimits limits = hal::withMargin(hal::kGx3ImuRange, hal::kDefaultRangeMargin);
};

class Gx3StreamDecoder {
 public:
  explicit Gx3StreamDecoder(const Gx3DecoderConfig& config = Gx3DecoderConfig{})
      : config_(config), parser_(config.packet_timeout_us) {}

  /// Feeds bytes that arrived at t_rx_us (kTimeUnknownUs for a raw replay).
  void feed(std::span<const std::uint8_t> chunk, hal::TimeUs t_rx_us, Gx3Listener& listener);
  /// Abandons a stale partial packet (call when the link is quiet).
  void checkTimeout(hal::TimeUs now_us, Gx3Listener& listener);
  /// The stream has ended: see MipParser::finish.
  void finish(Gx3Listener& listener);
  /// Changes the nominal AHRS period (after a format change).
  void setNominalAhrsPeriod(hal::DurationUs period_us) { config_.nominal_ahrs_period_us = period_us; }
  void setPacketTimeout(hal::DurationUs timeout_us) { parser_.setTimeout(timeout_us); }

  const Gx3DecoderConfig& config() const { return config_; }
  const MipParserCounters& framing() const { return parser_.counters(); }
  const Gx3DecodeCounters& counters() const { return counters_; }
  const TickUnwrapper& ticks() const { return ticks_; }
  std::size_t buffered() const { return parser_.buffered(); }

 private:
  void onPacket(const MipPacketView& v, Gx3Listener& listener);
  void onAhrsPacket(const MipPacketView& v, Gx3Listener& listener);
  void onGpsPacket(const MipPacketView& v, Gx3Listener& listener);
  void countRejected(DataDecodeStatus st);

  Gx3DecoderConfig config_;
  MipParser parser_;
  TickUnwrapper ticks_{kGx3TicksPerSecond};
  DeviceTimeMapper time_map_{};
  hal::TimeUs last_ahrs_us_ = hal::kTimeUnknownUs;
  hal::TimeUs last_device_us_ = hal::kTimeUnknownUs;  ///< Unwrapped and re-anchored device time, µs.
  hal::DurationUs reanchor_us_ = 0;                   ///< Added to the unwrapped time since steps back.
  bool gap_pending_ = false;
  bool have_gps_correlation_ = false;
  double correlation_gps_s_ = 0.0;  ///< week·604800 + time of week at the correlation point.
  hal::TimeUs correlation_host_us_ = 0;
  Gx3DecodeCounters counters_{};
};

}  // namespace irbnav::drivers::gx3
