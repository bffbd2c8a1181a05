#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"

namespace irbnav::drivers::gx3 {

void Gx3StreamDecoder::feed(std::span<const std::uint8_t> chunk, hal::TimeUs t_rx_us, Gx3Listener& listener) {
  parser_.feed(chunk, t_rx_us, [&](const MipPacketView& v) { onPacket(v, listener); });
}

void Gx3StreamDecoder::checkTimeout(hal::TimeUs now_us, Gx3Listener& listener) {
  parser_.checkTimeout(now_us, [&](const MipPacketView& v) { onPacket(v, listener); });
}

void Gx3StreamDecoder::finish(Gx3Listener& listener) {
  parser_.finish([&](const MipPacketView& v) { onPacket(v, listener); });
}

void Gx3StreamDecoder::countRejected(DataDecodeStatus st) {
  switch (st) {
    case DataDecodeStatus::kMalformedField: ++counters_.malformed; break;
    case DataDecodeStatus::kNonFinite: ++counters_.non_finite; break;
    case DataDecodeStatus::kOutOfRange: ++counters_.out_of_range; break;
    default: break;
  }
}

void Gx3StreamDecoder::onPacket(const MipPacketView& v, Gx3Listener& listener) {
  listener.onPacket(v);
  if (v.descriptor_set == kDataSetAhrs) {
    onAhrsPacket(v, listener);
  } else if (v.descriptor_set == kDataSetGps) {
    onGpsPacket(v, listener);
  } else if (isGx3CommandSet(v.descriptor_set)) {
    CommandReplies r;
    if (decodeReplies(v, r) != ReplyDecodeStatus::kOk) {
      ++counters_.malformed;
      return;
    }
    ++counters_.reply_packets;
    counters_.unknown_fields += r.unknown_fields;
    listener.onReply(r, v);
  } else {
    ++counters_.unknown_sets;
  }
}

void Gx3StreamDecoder::onAhrsPacket(const MipPacketView& v, Gx3Listener& listener) {
  AhrsPacket p;
  const DataDecodeStatus st = decodeAhrs(v, p);
  if (st != DataDecodeStatus::kOk) {
    countRejected(st);
    return;
  }
  const hal::DurationUs nominal = config_.nominal_ahrs_period_us;
  switch (checkAhrsRange(p, nominal, config_.limits)) {
    case hal::ImuCheck::kPlausible: break;
    case hal::ImuCheck::kGyroBeyondRange: ++counters_.gyro_beyond_range; return;
    default: ++counters_.accel_beyond_range; return;
  }
  ++counters_.ahrs_packets;
  counters_.unknown_fields += p.unknown_fields;
  hal::TimeUs t_meas = v.t_rx_us;
  hal::DurationUs period = nominal;
  if (p.fields & kHasTimestamp) {
    hal::TimeUs t_device = ticks_.unwrap(p.timestamp_ticks) + reanchor_us_;
    if (last_device_us_ != hal::kTimeUnknownUs && t_device <= last_device_us_) {
      // The counter stepped back (a reset by 0x0C 0x36, or a corrupt count read as one): device time goes on
      // one period after the last packet, so the samples stay in order; counted, and the next sample is
      // flagged as after a gap (how long the device was really away is unknown).
      reanchor_us_ += last_device_us_ + nominal - t_device;
      t_device = last_device_us_ + nominal;
      ++counters_.clock_steps_back;
      gap_pending_ = true;
    }
    last_device_us_ = t_device;
    t_meas = time_map_.map(t_device, v.t_rx_us);
    if (last_ahrs_us_ != hal::kTimeUnknownUs) {
      const hal::DurationUs step = t_meas - last_ahrs_us_;
      if (step > 0 && step <= 2 * nominal) period = step;
      if (2 * step > 3 * nominal) {
        ++counters_.ahrs_gaps;
        gap_pending_ = true;
      }
    }
    last_ahrs_us_ = t_meas;
    if (p.fields & kHasGpsCorrelation) {
      have_gps_correlation_ = true;
      correlation_gps_s_ = p.gps_time.week * kGpsSecondsPerWeek + p.gps_time.time_of_week_s;
      correlation_host_us_ = t_meas;
    }
  } else {
    ++counters_.untimed_ahrs;
  }
  listener.onAhrs(p, t_meas, v);
  hal::ImuSample s;
  if (toImuSample(p, t_meas, v.t_rx_us, period, config_.prefer_increments, s)) {
    if (gap_pending_) {
      s.flags |= hal::kImuFlagAfterGap;
      gap_pending_ = false;
    }
    if (!(p.fields & kHasTimestamp)) s.flags |= hal::kImuFlagTimeFromRx;
    ++counters_.imu_samples;
    listener.onImu(s);
  }
  hal::AttitudeSample a;
  if (toAttitudeSample(p, t_meas, v.t_rx_us, a)) {
    ++counters_.attitude_samples;
    listener.onAttitude(a);
  }
}

void Gx3StreamDecoder::onGpsPacket(const MipPacketView& v, Gx3Listener& listener) {
  GpsPacket p;
  const DataDecodeStatus st = decodeGps(v, p);
  if (st != DataDecodeStatus::kOk) {
    countRejected(st);
    return;
  }
  ++counters_.gps_packets;
  counters_.unknown_fields += p.unknown_fields;
  hal::TimeUs t_meas = v.t_rx_us;
  const bool gps_time = (p.fields & kHasGpsTime) && (p.gps_time.flags & 0x03) == 0x03;
  if (gps_time && have_gps_correlation_) {
    const double gps_s = p.gps_time.week * kGpsSecondsPerWeek + p.gps_time.time_of_week_s;
    t_meas = correlation_host_us_ + hal::secondsToDuration(gps_s - correlation_gps_s_);
  }
  listener.onGps(p, t_meas, v);
  hal::GnssFix f;
  if (toGnssFix(p, t_meas, v.t_rx_us, f)) {
    if (!(gps_time && have_gps_correlation_)) ++counters_.gnss_time_from_rx;
    ++counters_.gnss_fixes;
    listener.onGnss(f);
  }
}

}  // namespace irbnav::drivers::gx3
