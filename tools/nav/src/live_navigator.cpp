// The live run's deterministic part (live_navigator.hpp).
#include "irbnav/tools/live_navigator.hpp"

#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

namespace {

namespace fl = drivers::fixlink;

}  // namespace

LiveNavigator::LiveNavigator(const LiveConfig& config, const hal::MessageAuthenticator& auth, LiveSink& sink)
    : config_(config),
      sink_(sink),
      runner_(std::make_unique<ReplayRunner>(config.replay, std::vector<hal::AbsoluteFix>{})),
      ingest_(auth, config.ingest),
      decoder_(replayDecoderConfig(config.prefer_increments, config.range_margin)) {}  // exactly the replay's

LiveNavigator::~LiveNavigator() = default;

void LiveNavigator::onDeviceBytes(std::span<const std::uint8_t> bytes, hal::TimeUs t_rx_host_us) {
  chunk_rx_host_us_ = t_rx_host_us;
  decoder_.feed(bytes, hal::kTimeUnknownUs, *this);  // the replay's time base: receive times ignored
}

void LiveNavigator::onImuSample(const hal::ImuSample& sample, hal::TimeUs t_rx_host_us) {
  chunk_rx_host_us_ = t_rx_host_us;
  onImu(sample);
}

void LiveNavigator::finish() { decoder_.finish(*this); }

void LiveNavigator::onImu(const hal::ImuSample& s) {
  if (!hal::isPlausibleTime(s.t_meas_us)) {  // untimed: the runner skips it too; nothing to map or to show
    TrajectoryRow ignored;
    runner_->onImu(s, ignored);
    return;
  }
  if (chunk_rx_host_us_ != hal::kTimeUnknownUs) {
    host_minus_imu_us_ = mapper_.map(s.t_meas_us, chunk_rx_host_us_) - s.t_meas_us;
    have_mapping_ = true;
  }
  hal::ImuSample sample = s;
  sample.t_rx_us = hal::kTimeUnknownUs;  // as the replay reads it
  if (!runner_->onImu(sample, row_)) return;  // not after the previous sample: no solution row
  row_host_us_ = have_mapping_ ? s.t_meas_us + host_minus_imu_us_ : hal::kTimeUnknownUs;
  sink_.onSolution(row_, row_host_us_);
}

void LiveNavigator::onAttitude(const hal::AttitudeSample& a) { runner_->onDeviceAttitude(a); }

fl::IngestVerdict LiveNavigator::onFixDatagram(std::span<const std::uint8_t> bytes, std::size_t true_length,
                                                hal::TimeUs t_rx_host_us) {
  hal::AbsoluteFix fix;
  // A datagram cut to the buffer is judged by its true length (bad-length, counted): never a prefix parsed.
  const bool cut = true_length != bytes.size();
  const fl::IngestVerdict v = ingest_.onDatagram(cut ? std::span<const std::uint8_t>() : bytes, t_rx_host_us, fix);
  sink_.onDatagram(bytes, true_length, t_rx_host_us, fl::ingestVerdictName(v));
  if (v != fl::IngestVerdict::kAccepted) return v;
  if (!have_mapping_) {
    ++fixes_.before_imu;
    return v;
  }
  hal::AbsoluteFix as_received = fix;  // the record keeps the values as received: a replay reads them as below
  std::string why;
  std::size_t column = 0;
  if (!fixAsRead(fix, config_.replay.fix_limits, column, why)) {
    ++fixes_.refused_as_read;
    return v;
  }
  fix.t_meas_us -= host_minus_imu_us_;
  hal::TimeUs t_rx = fix.t_rx_us - host_minus_imu_us_;
  hal::TimeUs floor = runner_->newestSampleUs();
  if (fixes_.last_delivered_rx_us != hal::kTimeUnknownUs && fixes_.last_delivered_rx_us > floor) {
    floor = fixes_.last_delivered_rx_us;
  }
  if (t_rx <= floor) {
    t_rx = floor + 1;
    ++fixes_.arrival_moved;
  }
  fix.t_rx_us = t_rx;
  fix.sequence = static_cast<std::uint32_t>(fixes_.delivered);  // readFixes numbers the rows the same way
  runner_->addFix(fix);
  ++fixes_.delivered;
  fixes_.last_delivered_rx_us = t_rx;
  fixes_.last_capture_us = fix.t_meas_us;
  as_received.t_meas_us = fix.t_meas_us;
  as_received.t_rx_us = fix.t_rx_us;
  as_received.sequence = fix.sequence;
  if (!as_received.has_attitude) as_received = fix;  // nothing normalised: the identity, no attitude σ
  sink_.onFixDelivered(as_received);
  return v;
}

}  // namespace irbnav::tools
