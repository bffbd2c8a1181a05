#pragma once
/// @file
/// DeviceTimeMapper: puts a device clock onto the host's monotonic time base (docs/mip-protocol.md §6).
///
/// The GX3-35 stamps data with its own clock (0x80 0x0E, 16 µs ticks, ±0.01 %); the host sees the bytes
/// later, by a transport delay that is never negative but varies (USB delivers in spurts, DCP p. 26). The
/// offset host − device is therefore estimated from below: each packet gives an upper bound
/// t_rx − t_device; the estimate is the smallest recent bound, allowed to rise by at most the clocks'
/// relative drift (kMaxDriftPpm) per elapsed second so a drifting device clock is followed (the method of
/// libbot's timestamp_sync, which the rpng GX3-35 driver uses). Before the first packet with a receive time
/// (for example a raw .bin replay with no host times), the mapping is the identity on the device's
/// unwrapped time: t = device time since the first count. Never allocates.

#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::gx3 {

class DeviceTimeMapper {
 public:
  /// Allowed relative drift of the two clocks: the GX3-35's ±100 ppm plus the host's, rounded up.
  static constexpr std::int64_t kMaxDriftPpm = 200;

  /// Maps one device time (unwrapped µs) that arrived at t_rx_us (kTimeUnknownUs if unknown).
  hal::TimeUs map(hal::TimeUs t_device_us, hal::TimeUs t_rx_us) {
    if (t_rx_us != hal::kTimeUnknownUs) {
      const hal::DurationUs bound = t_rx_us - t_device_us;
      if (!have_offset_) {
        offset_us_ = bound;
        have_offset_ = true;
      } else {
        const hal::DurationUs elapsed = t_device_us - last_device_us_;
        if (elapsed > 0) offset_us_ += elapsed * kMaxDriftPpm / 1'000'000;  // let the estimate rise slowly
        if (bound < offset_us_) offset_us_ = bound;
      }
      last_device_us_ = t_device_us;
    }
    return have_offset_ ? t_device_us + offset_us_ : t_device_us;
  }

  bool hasOffset() const { return have_offset_; }
  hal::DurationUs offsetUs() const { return offset_us_; }

 private:
  bool have_offset_ = false;
  hal::DurationUs offset_us_ = 0;
  hal::TimeUs last_device_us_ = 0;
};

}  // namespace irbnav::drivers::gx3
