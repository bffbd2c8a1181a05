#include "irbnav/drivers/phone_mems/imu_stream_merger.hpp"

namespace irbnav::drivers::phone_mems {

void ImuStreamMerger::push(const SensorSample& s) {
  if (s.linear) {
    ++counters_.linear_refused;
    return;
  }
  const bool accel = s.sensor == PhoneSensor::kAccelerometer;
  bool& have = accel ? have_accel_ : have_gyro_;
  std::int64_t& last = accel ? last_accel_us_ : last_gyro_us_;
  ++(accel ? counters_.accel_in : counters_.gyro_in);
  if (!hal::isPlausibleTime(s.t_us)) {
    ++counters_.time_out_of_range;
    return;
  }
  if (!hal::withinRange(s.v, accel ? limits_.accel_max_mps2 : limits_.gyro_max_radps)) {
    ++(accel ? counters_.accel_beyond_range : counters_.gyro_beyond_range);
    return;
  }
  if (have && s.t_us == last) {
    ++(accel ? counters_.accel_duplicates : counters_.gyro_duplicates);
    return;
  }
  if (have && s.t_us < last) {
    ++(accel ? counters_.accel_backwards : counters_.gyro_backwards);
    return;
  }
  if (have && s.t_us - last > max_gap_us_) {
    ++(accel ? counters_.accel_gaps : counters_.gyro_gaps);
    if (!accel) gyro_gap_pending_ = true;
  }
  have = true;
  last = s.t_us;
  auto& ring = accel ? accel_ : gyro_;
  if (ring.size == kBuffer) {
    ++counters_.overflow;  // the other sensor lags by more than the buffer: oldest reading lost
    if (!accel) ++counters_.unmatched_gyro;
    ring.popFront();
  }
  ring.push(Reading{s.t_us, s.v});
}

bool ImuStreamMerger::pop(hal::ImuSample& out) {
  while (gyro_.size > 0) {
    const Reading g = gyro_.at(0);
    // Discard accelerometer readings no gyro can need any more (keep the last one at or before g).
    while (accel_.size >= 2 && accel_.at(1).t_us <= g.t_us) accel_.popFront();
    if (accel_.size == 0 || accel_.at(0).t_us > g.t_us) {
      // No accelerometer reading at or before this gyro reading: it can never be bracketed.
      if (accel_.size == 0 && !finished_) return false;
      gyro_.popFront();
      ++counters_.unmatched_gyro;
      continue;
    }
    const Reading& a0 = accel_.at(0);
    bool interpolated = false;
    std::array<double, 3> f = a0.v;
    if (a0.t_us != g.t_us) {
      if (accel_.size < 2) {
        if (!finished_) return false;  // wait for the reading after g
        gyro_.popFront();
        ++counters_.unmatched_gyro;
        continue;
      }
      const Reading& a1 = accel_.at(1);
      if (a1.t_us - a0.t_us > max_gap_us_) {
        gyro_.popFront();
        ++counters_.unmatched_gyro;  // across an accelerometer gap: not interpolated
        continue;
      }
      const double w = static_cast<double>(g.t_us - a0.t_us) / static_cast<double>(a1.t_us - a0.t_us);
      for (std::size_t k = 0; k < 3; ++k) f[k] = a0.v[k] + w * (a1.v[k] - a0.v[k]);
      interpolated = true;
    }
    gyro_.popFront();
    out = hal::ImuSample{};
    out.kind = hal::ImuKind::kRate;
    out.t_meas_us = g.t_us;
    out.f_b_mps2 = f;
    out.omega_b_radps = g.v;
    if (interpolated) {
      out.flags |= hal::kImuFlagInterpolated;
      ++counters_.interpolated;
    }
    if (gyro_gap_pending_ || (counters_.imu_out > 0 && g.t_us - last_out_us_ > max_gap_us_)) {
      out.flags |= hal::kImuFlagAfterGap;
      gyro_gap_pending_ = false;
    }
    last_out_us_ = g.t_us;
    ++counters_.imu_out;
    return true;
  }
  return false;
}

void ImuStreamMerger::finish() { finished_ = true; }

}  // namespace irbnav::drivers::phone_mems
