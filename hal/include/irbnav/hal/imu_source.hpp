#pragma once
/// @file
/// ImuSource: anything that yields IMU samples in time order (a device driver, a phone recording, a
/// simulated phone). Non-blocking: poll() returns at once.
/// Destructor protected and non-virtual, as for ByteStream (hal/byte_stream.hpp).

#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/status.hpp"

namespace irbnav::hal {

class ImuSource {
 public:
  /// Fills `out` and returns kOk when a sample is ready; kTimeout when none is ready yet;
  /// kDisconnected at the end of a recording or when the device went away.
  virtual Status poll(ImuSample& out) = 0;

 protected:
  ImuSource() = default;
  ImuSource(const ImuSource&) = default;
  ImuSource& operator=(const ImuSource&) = default;
  ~ImuSource() = default;
};

}  // namespace irbnav::hal
