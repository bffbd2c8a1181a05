#pragma once
// RigNavigators: the Cortex-M4F image's navigation, composed of core parts only: the error-state filter
// (FilterNavigator, the output the rig shows) and the paper's navigator (Navigator, beside it for
// comparison and fallback) on ONE float sample history (SharedSampleFeed), each with its own fixes, fix
// queue and timed loop. The firmware image holds one as a static instance; the self-test image runs two
// of the same type on the emulated Cortex-M4 (on time and late) and checks them bit for bit.
//
// Sizing for a 7 s horizon at 100 Hz (docs/firmware.md, "Memory for a 7 s horizon"): fixes every 1 s up
// to 5 s late. The paper's navigator needs 2 intervals + the latency of history (7 s); the filter needs
// the latency plus the spacing of its checkpoints (about one a second: 6 s, 7 checkpoints). 720 samples
// = 7.2 s, 9 checkpoints, 10 fixes each (the paper's navigator holds the late fix, the 5 after it and
// two before). Everything is a member: no heap, no allocation after construction.
// Producer side: pushFix() from the fix link (an ISR or a second core; one producer). Consumer side:
// onImu() and step() from the loop. Neither reads a clock: the loop passes its time.
#include <cstddef>
#include <cstdint>

#include "irbnav/core/filter_navigator.hpp"
#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/fix_queue.hpp"
#include "irbnav/core/nav_loop.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/shared_sample_feed.hpp"

namespace irbnav::platform::cortex_m4f {

struct RigSizing {
  static constexpr double kRateHz = 100.0;
  static constexpr double kFixIntervalS = 1.0;
  static constexpr double kMaxLatencyS = 5.0;
  static constexpr double kHorizonS = 2.0 * kFixIntervalS + kMaxLatencyS;  ///< 7 s
  static constexpr std::size_t kSamples = 720;  ///< The horizon plus 0.2 s of margin.
  static constexpr std::size_t kCheckpoints = 7;
  static constexpr std::size_t kFixes = 10;
  static constexpr std::size_t kQueue = 8;
  static_assert(kSamples >= core::historyCapacityFor(kRateHz, kFixIntervalS, kMaxLatencyS, 0.2));
};

/// Strapdown steps a late fix's replay may take per navigator in one 10 ms loop step (NavLoopConfig's
/// budget_replay_steps). Measured on the emulated M4 (docs/firmware.md, "Cost on the MCU"): a replayed step
/// costs about 8,000 instructions, so 10 keep every loop step under 1 ms at 168 MHz, and a 5 s late fix's
/// replay catches up within about half a second.
inline constexpr std::uint64_t kReplayStepsPerLoopStep = 10;

class RigNavigators {
 public:
  using S = float;
  using Sizing = RigSizing;

  RigNavigators(const core::NavigatorConfig& nav_config, const core::FilterNavigatorConfig& filter_config,
                const core::NavLoopConfig& loop_config)
      : nav_(nav_config, samples_, nav_fixes_),
        filter_(filter_config, samples_, filter_fixes_, checkpoints_),
        nav_loop_(nav_, nav_queue_, loop_config),
        filter_loop_(filter_, filter_queue_, loop_config) {
    const auto horizon_us = static_cast<hal::DurationUs>(Sizing::kMaxLatencyS * 1e6);
    nav_queue_.setHorizon(horizon_us);
    filter_queue_.setHorizon(horizon_us);
  }
  RigNavigators(const RigNavigators&) = delete;
  RigNavigators& operator=(const RigNavigators&) = delete;

  /// The loop: records the sample once and propagates both navigators.
  hal::Status onImu(const hal::ImuSample& sample) { return feed_.onImu(sample, filter_, nav_); }
  /// The fix link: one fix to both queues. The filter's queue's verdict is returned (both validate the
  /// same way, so they agree).
  core::FixVerdict pushFix(const hal::AbsoluteFix& fix) {
    nav_queue_.push(fix);
    return filter_queue_.push(fix);
  }
  /// One loop step at now_us: both navigators take their due fixes and work on their replays.
  void step(hal::TimeUs now_us) {
    filter_loop_.step(now_us);
    nav_loop_.step(now_us);
  }
  void recordStepDuration(hal::DurationUs elapsed_us) {
    filter_loop_.recordStepDuration(elapsed_us);
    nav_loop_.recordStepDuration(elapsed_us);
  }

  const core::FilterNavigator<S>& filter() const { return filter_; }
  const core::Navigator<S>& navigator() const { return nav_; }
  const core::SharedSampleFeed<S>& feed() const { return feed_; }
  const core::NavLoopDiagnostics& filterLoop() const { return filter_loop_.diagnostics(); }
  const core::NavLoopDiagnostics& navigatorLoop() const { return nav_loop_.diagnostics(); }
  bool busy() const { return filter_.busy() || nav_.busy(); }

  /// The navigation storage by part, bytes (printed by the self-test, docs/firmware.md).
  static constexpr std::size_t kSampleBytes = core::SampleHistory<S, Sizing::kSamples>::kBytes;
  static constexpr std::size_t kCheckpointBytes = core::CheckpointHistory<S, Sizing::kCheckpoints>::kBytes;
  static constexpr std::size_t kFixBytes = 2 * core::FixHistory<S, Sizing::kFixes>::kBytes;
  static constexpr std::size_t kQueueBytes = 2 * core::FixQueue<Sizing::kQueue>::kBytes;

 private:
  core::SampleHistory<S, Sizing::kSamples> samples_;
  core::SharedSampleFeed<S> feed_{samples_};
  core::FixHistory<S, Sizing::kFixes> nav_fixes_;
  core::FixHistory<S, Sizing::kFixes> filter_fixes_;
  core::CheckpointHistory<S, Sizing::kCheckpoints> checkpoints_;
  core::FixQueue<Sizing::kQueue> nav_queue_;
  core::FixQueue<Sizing::kQueue> filter_queue_;
  core::Navigator<S> nav_;
  core::FilterNavigator<S> filter_;
  core::NavLoop<S> nav_loop_;
  core::NavLoop<S, core::FilterNavigator<S>> filter_loop_;
};

}  // namespace irbnav::platform::cortex_m4f
