#pragma once
/// @file
/// FilterNavigator: the error-state filter (error_state_filter.hpp) with the same rewind and replay
/// contract as the paper's Navigator (navigator.hpp), so the timed loop drives either (nav_loop.hpp).
///
/// onImu(sample) records the sample and predicts the real-time filter. submitFix(fix) inserts the fix in
/// capture order and schedules a job: restore the newest checkpoint strictly before the fix's capture
/// time, then replay the recorded samples, fusing every recorded fix at its capture time (so a fix that
/// arrived out of order takes its place and the later ones are fused again after it), writing a checkpoint
/// at each fix epoch and every checkpoint_interval_us, up to the newest sample; work(max_steps) carries the
/// job out within a budget of filter steps. Until it completes the real-time filter keeps predicting on
/// the old estimates (NavOutput::replay_pending); then the replayed filter replaces it.
/// Checkpoints (anchors.md §4): the filter's snapshot (state, covariance, the covariance block being
/// accumulated, the strapdown's sample memory; FilterSnapshot), at fix epochs and periodically, never per
/// sample; a
/// restored checkpoint continues exactly as the run that wrote it, so the result does not depend on the
/// latency or the arrival order: with any latency pattern the final estimate equals the on-time run's,
/// bit for bit (tested). Cost and memory: docs/eskf.md.
/// The filter starts at the first fix with an attitude (earlier position-only fixes wait, counted).
/// Integrity (integrity.hpp): the real-time filter's state and covariance are checked after every sample and
/// every completed job, and every position fix's innovation as it is fused; on a fault the navigator is lost
/// (NavStatus::kLost), forgets its fixes and checkpoints, and restarts at the next fix captured after the
/// newest sample at the fault; earlier fixes are refused (kTooOld, counted in integrity.fixes_before_reset).
/// Time: int64 µs. Never allocates, never throws, never reads a clock. Float and double are instantiated.

#include <cstddef>
#include <cstdint>

#include "irbnav/core/error_state_filter.hpp"
#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/fixed_storage.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/timed_ring.hpp"

namespace irbnav::core {

/// A restore point: the filter as it was at t_meas_us (after fusing the fix there, if any), without its
/// configuration (the navigator's).
template <typename S>
struct FilterCheckpoint {
  hal::TimeUs t_meas_us = hal::kTimeUnknownUs;
  FilterSnapshot<S> filter{};
  hal::TimeUs last_fix_us = hal::kTimeUnknownUs;  ///< The newest fix fused into `filter`.
  hal::TimeUs started_us = hal::kTimeUnknownUs;   ///< The fix the filter started at.
  std::uint32_t fixes_fused = 0;                  ///< Fixes fused since the filter started.
};

template <typename S>
using CheckpointHistoryBase = TimedRingBase<FilterCheckpoint<S>>;

template <typename S, std::size_t N>
class CheckpointHistory final : private FixedStorage<FilterCheckpoint<S>, N>, public CheckpointHistoryBase<S> {
 public:
  CheckpointHistory() : FixedStorage<FilterCheckpoint<S>, N>(), CheckpointHistoryBase<S>(this->storage.data(), N) {}
  static constexpr std::size_t kBytes = sizeof(FilterCheckpoint<S>) * N;
};

/// Flags of a fix record in the filter's history (FixRecord::flags).
enum FilterFixFlags : std::uint8_t {
  kFilterFixFused = 1u << 0,          ///< Fused at least once (the counters below hold its latest verdict).
  kFilterFixPositionGated = 1u << 1,  ///< Position innovation beyond the gate: not fused.
  kFilterFixAttitudeGated = 1u << 2,
  kFilterFixStartedFilter = 1u << 3,  ///< The filter was initialised at this fix.
  kFilterFixWaiting = 1u << 4,        ///< Before any fix with an attitude: not usable.
  kFilterFixForced = 1u << 5,         ///< Beyond the gate but fused after its lock-out.
};

struct FilterNavigatorConfig {
  FilterConfig filter{};
  hal::DurationUs checkpoint_interval_us = hal::kUsPerS;  ///< Between fixes, a checkpoint this often.
  hal::DurationUs coast_after_us = 3 * hal::kUsPerS;
  IntegrityLimits integrity{};
};

struct FilterNavigatorDiagnostics {
  std::uint64_t imu_samples = 0;
  std::uint64_t imu_rejected = 0;
  std::uint64_t imu_implausible = 0;     ///< Of those: non-finite, beyond any sensor's range, or untimed.
  std::uint64_t imu_gaps = 0;
  std::uint32_t fixes_applied = 0;       ///< Accepted into the history (then fused or gated).
  std::uint32_t fixes_out_of_order = 0;
  std::uint32_t fixes_too_old = 0;
  std::uint32_t fixes_duplicate = 0;
  std::uint32_t fixes_not_covered = 0;
  std::uint32_t fixes_evicted = 0;
  std::uint32_t position_gated = 0;      ///< Fixes whose position the gate rejected (latest verdict).
  std::uint32_t attitude_gated = 0;
  std::uint32_t fixes_waiting = 0;       ///< Position-only fixes before the first attitude (latest verdict).
  std::uint32_t forced = 0;              ///< Fixes fused past the gate after its lock-out (latest verdict).
  std::uint64_t checkpoints_written = 0;
  std::uint64_t replay_steps_total = 0;  ///< Filter steps spent in work().
  std::uint64_t replay_steps_last = 0;
  std::uint64_t replay_steps_max = 0;
  std::uint32_t refixes_max = 0;         ///< Most fixes fused again by one job.
  std::uint32_t jobs_split = 0;
  std::uint32_t jobs_restarted = 0;
  /// Jobs for a fix after the filter's start that found no checkpoint before it within the sample
  /// history, and started the filter over from the oldest fix it covers: the estimate lost its past. The
  /// checkpoint ring or the sample history is too short for the latency (docs/eskf.md, "Sizing"); 0 when
  /// sized right. (A late fix from before the filter's start starts it over as it should: not counted.)
  std::uint32_t filter_restarts = 0;
  IntegrityCounters integrity{};  ///< Faults by reason, losses, fixes refused from before a loss.
};

template <typename S>
class FilterNavigator {
 public:
  FilterNavigator(const FilterNavigatorConfig& config, SampleHistoryBase<S>& samples, FixHistoryBase<S>& fixes,
                  CheckpointHistoryBase<S>& checkpoints);

  hal::Status onImu(const hal::ImuSample& sample);
  /// For a sample history shared with other navigators (shared_sample_feed.hpp): propagates from `rec`,
  /// which the feed has just recorded as the newest record of this navigator's history. A record that is
  /// not the newest one of this history (the navigator is wired to another history) is refused:
  /// kInvalidSample, counted in imu_rejected.
  hal::Status onRecordedImu(const ImuRecord<S>& rec);
  FixOutcome onFix(const hal::AbsoluteFix& fix);
  FixOutcome submitFix(const hal::AbsoluteFix& fix);
  std::uint64_t work(std::uint64_t max_steps);
  bool busy() const { return job_.active; }

  const NavOutput<S>& output() const { return output_; }
  const FilterNavigatorDiagnostics& diagnostics() const { return diag_; }
  const FilterNavigatorConfig& config() const { return config_; }
  /// The real-time filter (its covariance is the output's uncertainty).
  const ErrorStateFilter<S>& filter() const { return live_.filter; }

 private:
  /// A running filter with what its output needs: the live one, and the replay's cursor.
  struct Track {
    ErrorStateFilter<S> filter{};
    hal::TimeUs last_fix_us = hal::kTimeUnknownUs;
    hal::TimeUs started_us = hal::kTimeUnknownUs;
    std::uint32_t fixes_fused = 0;
  };
  struct Job {
    bool active = false;
    std::uint64_t steps = 0;
    std::uint32_t calls = 0;
    std::uint32_t refixes = 0;
  };

  void startJob(hal::TimeUs t_fix_us);
  void fuse(Track& track, std::size_t fix_index);
  void checkpoint(const Track& track);
  std::size_t firstFixAfter(hal::TimeUs t_us) const;
  void finishJob();
  void updateOutput();
  void loseTrack(IntegrityFault fault);

  FilterNavigatorConfig config_;
  SampleHistoryBase<S>& samples_;
  FixHistoryBase<S>& fixes_;
  CheckpointHistoryBase<S>& checkpoints_;
  Track live_{};
  Track cursor_{};
  Job job_{};
  IntegrityFault job_fault_ = IntegrityFault::kNone;  // the first fault the running job met (an innovation)
  bool lost_ = false;
  hal::TimeUs reset_after_us_ = hal::kTimeUnknownUs;  // fixes captured at or before this are refused
  NavOutput<S> output_{};
  FilterNavigatorDiagnostics diag_{};
};

}  // namespace irbnav::core
