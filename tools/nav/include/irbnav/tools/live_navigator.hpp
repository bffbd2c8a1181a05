#pragma once
/// @file
/// LiveNavigator: the deterministic heart of `irbnav run` (docs/live.md): the GX3-35's bytes and the fix
/// datagrams in, each with its arrival time on the rig's monotonic clock; the real-time solution out. It
/// reads no clock and no device, so a test drives it exactly as the live loop does.
///
/// Time bases (docs/live.md, "Clock domains"). The navigator runs on the IMU's clock: for the GX3-35's bytes
/// decoded exactly as `irbnav replay --format mip` decodes a capture (host receive times ignored, t = 0 at
/// the first AHRS packet); for samples given one by one (onImuSample), their own times. The rig↔IMU offset is estimated from the bytes' arrival times (DeviceTimeMapper: the lower
/// envelope of arrival − device time). A fix's times come from FixIngest on the rig's clock (the sender's
/// offset estimated there) and are mapped onto the IMU's; its arrival is moved after the newest sample
/// and after the previous fix if need be, so the fix is seen at the same sample when the record is replayed.
/// Replayability: every fix is passed through the fix file's reading rules (nav_files.hpp fixAsRead)
/// before it is navigated, and the sink receives the fix as the file must hold it, so
/// `irbnav replay --imu capture --fixes fixes` of a recorded run gives the same solution, bit for bit.
/// Tools layer: allocates (the replay runner's histories) at construction only, and the fix list as fixes come.

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "irbnav/drivers/fixlink/fix_ingest.hpp"
#include "irbnav/drivers/gx3/device_time_mapper.hpp"
#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "irbnav/tools/replay_runner.hpp"

namespace irbnav::tools {

/// Where a live run's outputs go (each default does nothing).
class LiveSink {
 public:
  virtual ~LiveSink() = default;
  /// The solution at one IMU sample; t_host_us is that sample's time on the rig's clock.
  virtual void onSolution(const TrajectoryRow& /*row*/, hal::TimeUs /*t_host_us*/) {}
  /// A fix handed to the navigator, on the IMU's time base, as its record must hold it (written exact: its
  /// quaternion as received, which the replay's reader normalises exactly as the live path did).
  virtual void onFixDelivered(const hal::AbsoluteFix& /*fix*/) {}
  /// Every datagram as received, with its arrival (rig clock) and the verdict's name.
  virtual void onDatagram(std::span<const std::uint8_t> /*bytes*/, std::size_t /*true_length*/,
                          hal::TimeUs /*t_rx_host_us*/, const char* /*verdict*/) {}
};

/// Fixes the live path refuses after FixIngest accepted them (counted; the datagram's verdict says which).
struct LiveFixCounters {
  std::uint64_t before_imu = 0;        ///< Arrived before the first IMU sample: no time base to map onto.
  std::uint64_t refused_as_read = 0;   ///< The fix file's rules refuse it (quaternion far from unit norm).
  std::uint64_t arrival_moved = 0;     ///< Arrival moved after the newest sample or the previous fix.
  std::uint64_t delivered = 0;
  hal::TimeUs last_delivered_rx_us = hal::kTimeUnknownUs;  ///< IMU time base.
  hal::TimeUs last_capture_us = hal::kTimeUnknownUs;       ///< IMU time base.
};

struct LiveConfig {
  ReplayConfig replay{};
  drivers::fixlink::FixIngestConfig ingest{};
  bool prefer_increments = false;  ///< As `replay --increments`.
  double range_margin = hal::kDefaultRangeMargin;  ///< As `replay --range-margin`.
};

class LiveNavigator final : private drivers::gx3::Gx3Listener {
 public:
  LiveNavigator(const LiveConfig& config, const hal::MessageAuthenticator& auth, LiveSink& sink);
  ~LiveNavigator();
  LiveNavigator(const LiveNavigator&) = delete;
  LiveNavigator& operator=(const LiveNavigator&) = delete;

  /// Device bytes, in the order the capture records them, received at t_rx_host_us (rig clock).
  void onDeviceBytes(std::span<const std::uint8_t> bytes, hal::TimeUs t_rx_host_us);
  /// One IMU sample from a source that is not the GX3-35's bytes (a phone recording paced in real time),
  /// made available at t_rx_host_us (rig clock), on the source's own time base.
  void onImuSample(const hal::ImuSample& sample, hal::TimeUs t_rx_host_us);
  /// One datagram from the fix link (true_length > bytes.size() when it was cut to the buffer).
  drivers::fixlink::IngestVerdict onFixDatagram(std::span<const std::uint8_t> bytes, std::size_t true_length,
                                                hal::TimeUs t_rx_host_us);
  /// The end of the run: the decoder's last partial packet is abandoned (as a replay's end does).
  void finish();

  bool haveImu() const { return have_mapping_; }
  /// Rig clock − IMU clock, from the bytes (valid once haveImu()).
  hal::DurationUs hostMinusImuUs() const { return host_minus_imu_us_; }
  const TrajectoryRow& latest() const { return row_; }
  hal::TimeUs latestHostUs() const { return row_host_us_; }
  ReplaySummary summary() const { return runner_->summary(); }
  const drivers::fixlink::FixIngest& ingest() const { return ingest_; }
  const LiveFixCounters& fixCounters() const { return fixes_; }
  const drivers::gx3::Gx3StreamDecoder& decoder() const { return decoder_; }

 private:
  void onImu(const hal::ImuSample& s) override;
  void onAttitude(const hal::AttitudeSample& a) override;

  LiveConfig config_;
  LiveSink& sink_;
  std::unique_ptr<ReplayRunner> runner_;
  drivers::fixlink::FixIngest ingest_;
  drivers::gx3::Gx3StreamDecoder decoder_;
  drivers::gx3::DeviceTimeMapper mapper_{};
  hal::TimeUs chunk_rx_host_us_ = hal::kTimeUnknownUs;
  bool have_mapping_ = false;
  hal::DurationUs host_minus_imu_us_ = 0;
  TrajectoryRow row_{};
  hal::TimeUs row_host_us_ = hal::kTimeUnknownUs;
  LiveFixCounters fixes_{};
};

}  // namespace irbnav::tools
