#pragma once
/// @file
/// SharedSampleFeed: one IMU history for several navigators (the paper's Navigator and the
/// FilterNavigator side by side, as on the Cortex-M4F image), so the largest buffer of the rig is held once
/// (docs/firmware.md, "Memory for a 7 s horizon").
///
/// onImu(sample, navs...) validates and records the sample once (recordImuSample: the same checks as each
/// navigator's own onImu) and then has each navigator propagate from that record (onRecordedImu), in
/// argument order. Every navigator must have been constructed on this feed's history, with the same
/// capacity for all; a navigator wired to another history refuses the record (kInvalidSample, counted by
/// it). Replays read the shared records, which are exactly those each navigator would have recorded
/// itself, so the results are bitwise those of private histories (tested). Samples the feed refuses are
/// counted here, not in the navigators' diagnostics. Never allocates, never throws; single-threaded.

#include <cstdint>

#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/segment_runner.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/status.hpp"

namespace irbnav::core {

struct SharedSampleFeedDiagnostics {
  std::uint64_t imu_recorded = 0;
  std::uint64_t imu_rejected = 0;  ///< Invalid, or not after the newest record: not recorded.
  std::uint64_t imu_implausible = 0;  ///< Of those: non-finite, beyond any sensor's range, or untimed.
};

template <typename S>
class SharedSampleFeed {
 public:
  explicit SharedSampleFeed(SampleHistoryBase<S>& history) : history_(history) {}

  /// kOk when recorded and propagated by all; the recording's refusal (kInvalidSample,
  /// kTimeNotIncreasing: no navigator sees the sample); else the first navigator status that is not kOk
  /// (kGap, a navigator's refusal), after every navigator has had the record.
  template <typename... Navs>
  hal::Status onImu(const hal::ImuSample& sample, Navs&... navs) {
    ImuRecord<S> rec;
    const hal::Status recorded = recordImuSample<S>(history_, sample, diag_, rec);
    if (recorded != hal::Status::kOk) return recorded;
    ++diag_.imu_recorded;
    hal::Status first = hal::Status::kOk;
    const auto propagate = [&rec, &first](auto& nav) {
      const hal::Status st = nav.onRecordedImu(rec);
      if (first == hal::Status::kOk) first = st;
    };
    (propagate(navs), ...);
    return first;
  }

  const SampleHistoryBase<S>& history() const { return history_; }
  const SharedSampleFeedDiagnostics& diagnostics() const { return diag_; }

 private:
  SampleHistoryBase<S>& history_;
  SharedSampleFeedDiagnostics diag_{};
};

}  // namespace irbnav::core
