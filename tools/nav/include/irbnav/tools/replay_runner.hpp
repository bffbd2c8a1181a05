#pragma once
/// @file
/// ReplayRunner: a recording replayed with late fixes the way the rig would have run it live
/// (`irbnav replay`, `irbnav table`, the demo). Every IMU sample goes to the navigator; then every fix whose
/// arrival time has passed on the virtual clock (the sample's time) enters the fix queue (which validates
/// and counts it) and the timed loop steps (core/nav_loop.hpp), so a fix becomes visible at its t_arrival
/// exactly, and its rewind and replay are split over steps within the loop's budget. The row written per
/// sample is the real-time output: the estimate known at t_s.
/// Methods: `dabove` (alias `imu`: the Navigator, the paper's method), `eskf` (the FilterNavigator: the
/// error-state filter with the same rewind and replay), `eskf-ped` (the filter with the pedestrian
/// pseudo-measurements of FilterConfig::pedestrian switched on), and two baselines that use no IMU, for comparison:
/// `hold` (the newest arrived fix's position and attitude) and `constant-velocity` (extrapolated from the
/// two newest arrived fixes by capture time). Both baselines see the same validated fixes at the same
/// times. Scalar: double or float (the firmware's), the same code.
/// Histories: kHistorySamples IMU records (131,072: 21 min at 100 Hz, 2 min at 1 kHz) and kHistoryFixes fixes;
/// a fix older than the history is rejected (too old) and counted, never clamped.
/// Tools layer: allocates once at construction.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "irbnav/core/filter_navigator.hpp"
#include "irbnav/core/fix_queue.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/core/nav_loop.hpp"
#include "irbnav/hal/attitude_sample.hpp"
#include "irbnav/tools/nav_files.hpp"
#include "irbnav/tools/tum_trajectory.hpp"

namespace irbnav::tools {

enum class ReplayMethod : std::uint8_t { kImu, kEskf, kEskfPed, kHold, kConstantVelocity };
const char* replayMethodName(ReplayMethod m);
bool replayMethodFromName(const std::string& name, ReplayMethod& out);

inline constexpr std::size_t kHistorySamples = 131'072;
inline constexpr std::size_t kHistoryFixes = 256;
inline constexpr std::size_t kHistoryCheckpoints = 64;  ///< The filter's: 64 s at one a second.

struct ReplayConfig {
  ReplayMethod method = ReplayMethod::kImu;
  core::NavigatorConfig nav{};
  core::FilterNavigatorConfig filter{};  ///< For kEskf.
  core::NavLoopConfig loop{};
  hal::DurationUs horizon_us = 30 * hal::kUsPerS;  ///< Longest fix latency accepted by the queue.
  hal::FixLimits fix_limits{};                      ///< The queue's working area and σ intervals.
  bool use_float = false;
};

struct ReplaySummary {
  std::uint64_t samples = 0;
  std::uint64_t samples_untimed = 0;   ///< Skipped: no usable time (no row written)
  std::uint64_t device_attitudes = 0;
  std::size_t fixes_in_file = 0;
  std::size_t fixes_delivered = 0;     ///< Arrived before the last sample and passed to the queue.
  std::size_t fixes_never_arrived = 0; ///< t_arrival after the last sample.
  std::array<std::uint32_t, static_cast<std::size_t>(core::FixVerdict::kCount)> queue_verdicts{};
  std::uint32_t applied = 0, nav_too_old = 0, nav_duplicate = 0, still_queued = 0;
  std::uint64_t jobs = 0;              ///< Rewind-and-replay jobs completed.
  std::uint64_t replay_steps_total = 0, replay_steps_max = 0;
  std::uint32_t refixes_max = 0, jobs_split = 0;
  std::uint64_t loop_overruns = 0, imu_rejected = 0, imu_gaps = 0, ill_conditioned = 0, windows_truncated = 0;
  std::uint32_t device_attitude_missing = 0;
  std::uint32_t position_gated = 0, attitude_gated = 0, forced = 0, fixes_waiting = 0;  ///< kEskf
  std::uint64_t checkpoints = 0;                                             ///< kEskf
  std::uint32_t filter_restarts = 0;  ///< kEskf: no checkpoint before a late fix; the filter started over
  std::uint32_t pedestrian_paused = 0;  ///< kEskfPed: constraint updates skipped, the phone rotating fast
  /// kEskfPed with constraints by carrying mode: samples by the mode detected after them (core::CarryingMode).
  std::array<std::uint64_t, 4> carrying_samples{};
  core::IntegrityCounters integrity{};  ///< The estimator's losses by fault (core/integrity.hpp)
  std::uint64_t rows_not_finite = 0;    ///< Valid rows with a non-finite value, published as lost (never expected)
  hal::TimeUs t_first_us = hal::kTimeUnknownUs, t_last_us = hal::kTimeUnknownUs;
};

class ReplayRunner {
 public:
  /// `fixes` in any order (sorted here by arrival, then capture).
  ReplayRunner(const ReplayConfig& config, std::vector<hal::AbsoluteFix> fixes);
  ~ReplayRunner();
  ReplayRunner(const ReplayRunner&) = delete;
  ReplayRunner& operator=(const ReplayRunner&) = delete;

  /// One IMU sample: the navigator, the fixes arrived by its time, a loop step; `row` is the output at it. False
  /// (no row, counted in samples_untimed) for a sample whose time is unknown, beyond ±2^52 µs, or not after the
  /// previous sample's: the trajectory's times increase.
  bool onImu(const hal::ImuSample& sample, TrajectoryRow& row);
  /// A fix that arrives while the run goes on (the live path, live_navigator.hpp): it joins the fixes in
  /// arrival order and becomes visible at the first sample at or after its t_rx_us, exactly as if it had
  /// been in the file. Refused (false) unless its t_rx_us is after the newest sample and after the previous
  /// fix's: a replay of the recorded fixes could not otherwise see it at the same sample, in the same order.
  bool addFix(const hal::AbsoluteFix& fix);
  /// The newest sample's time (kTimeUnknownUs before the first).
  hal::TimeUs newestSampleUs() const { return sum_.t_last_us; }
  /// The device's own attitude (DriftMode::kDevice).
  void onDeviceAttitude(const hal::AttitudeSample& attitude);
  /// Counts of everything; call after the last sample.
  ReplaySummary summary() const;

  struct Engine;  // the navigator (double or float) or a baseline

 private:
  ReplayConfig config_;
  std::vector<hal::AbsoluteFix> by_arrival_;
  std::size_t next_fix_ = 0;
  std::unique_ptr<core::FixQueue<64>> queue_;
  std::unique_ptr<Engine> engine_;
  ReplaySummary sum_{};
};

}  // namespace irbnav::tools

#include <functional>

#include "irbnav/tools/imu_input.hpp"

namespace irbnav::tools {

/// Runs every event of `input` through `runner`; each output row goes to `out` (if open) in `format` (TUM
/// leaves out the rows without a position) and to `rows` (if given). `progress(done, total)` is called every
/// 4,096 samples. False with `error` when the input broke (the rows before the break were written) or a
/// write to `out` failed (it stops there).
bool replayInput(ImuInput& input, ReplayRunner& runner, TextWriter* out, std::vector<TrajectoryRow>* rows,
                 const std::function<void(std::uint64_t, std::uint64_t)>& progress, std::string& error,
                 TrajectoryFormat format = TrajectoryFormat::kIrbnav);

}  // namespace irbnav::tools

namespace irbnav::tools {

/// The replay's end-of-run summary, one line each: samples and span, fixes applied and rejected by reason,
/// replays and the worst one, and (wall_s > 0) wall time and real-time factor.
std::vector<std::string> summaryLines(const ReplaySummary& s, double wall_s);

}  // namespace irbnav::tools
