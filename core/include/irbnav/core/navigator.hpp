#pragma once
/// @file
/// Navigator: the paper's method with rewind and replay (docs/navigator.md).
///
/// onImu(sample) records the sample and propagates the real-time state. submitFix(fix) takes a fix whose
/// capture time the history covers, inserts it in capture order and schedules the re-derivation of every
/// fix from it to the newest; work(max_steps) carries that job out within a budget of strapdown steps,
/// the derivations' passes split as finely as the replay (onFix() = submitFix() + all the work at once).
/// The job: at each fix the position (and attitude, if the fix has one) is reset to the fix, the gyro drift
/// is solved exactly from this fix's and the previous fix's attitudes, the velocity and accelerometer bias
/// from this fix and the two before it (the 6×6 system), and the state is propagated with those estimates
/// to the next fix; finally from the newest fix through the recorded samples to the present (a cursor that
/// chases the newest sample across calls). Until the job completes, the real-time state keeps propagating
/// on the previous estimates (NavOutput::replay_pending); then the replayed state replaces it. A fix that
/// arrives during a job restarts the derivation from its own place; one captured after the fix being
/// derived lets that derivation go on. Split or not, the steps are the same, in the same order, so the
/// result is the same bits. (A derivation whose first samples leave the history while it runs starts over
/// and finds its window truncated, as an unsplit one begun then would.)
/// Each derivation is a pure function of the fixes and the recorded samples, run through SegmentRunner,
/// so the result does not depend on when or in which order the fixes arrived: with any latency pattern
/// the trajectory equals the on-time run's, bit for bit in double (tested).
/// Time: int64 µs; t_meas_us of a fix is its capture time. Never allocates, never throws, never reads a
/// clock (the timed loop passes time in). Templated on the scalar; float and double are instantiated.

#include <cstddef>
#include <cstdint>

#include "irbnav/core/attitude_history.hpp"
#include "irbnav/core/drift_estimator.hpp"
#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/integrity.hpp"
#include "irbnav/core/nav_state.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/segment_runner.hpp"
#include "irbnav/core/velocity_bias_estimator.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/attitude_sample.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/status.hpp"

namespace irbnav::core {

/// The paper's Tables 3-7: accelerometer bias estimated or not; gyro drift from the fixes' attitudes,
/// from the device's own AHRS attitude, or not at all.
enum class BiasMode : std::uint8_t { kOff, kOn };
enum class DriftMode : std::uint8_t { kOff, kFixes, kDevice };

enum class NavStatus : std::uint8_t {
  kInitialising,  ///< Fewer than two fixes: no velocity yet, position not published.
  kTracking,      ///< The newest fix is younger than coast_after_us.
  kCoasting,      ///< Propagating on the last estimates for longer than coast_after_us.
  kLost,          ///< An integrity fault (integrity.hpp): no position until the next fix restarts it.
};
const char* navStatusName(NavStatus s);

struct NavigatorConfig {
  StrapdownConfig strapdown{};
  BiasMode bias = BiasMode::kOn;
  DriftMode drift = DriftMode::kFixes;
  double max_condition = 1e7;                    ///< Of the 6×6 system; beyond it the bias is kept.
  hal::DurationUs coast_after_us = 3 * hal::kUsPerS;
  DriftSolverConfig drift_solver{};
  IntegrityLimits integrity{};
};

enum class FixOutcome : std::uint8_t {
  kApplied,       ///< Inserted and everything from it re-derived.
  kNotYetCovered, ///< The history does not reach its capture time yet: offer it again later.
  kTooOld,        ///< Its capture time is before the oldest recorded sample (never clamped).
  kDuplicate,     ///< A fix with this capture time was already applied.
  kUnsupported,   ///< DriftMode::kDevice without a device-attitude history.
};
const char* fixOutcomeName(FixOutcome o);

/// The checks both navigators make before a fix enters their history: the samples must cover its capture
/// time (kNotYetCovered, kTooOld) and no fix may have that time already (kDuplicate); each refusal is
/// counted in `diag` (fixes_not_covered, fixes_too_old, fixes_duplicate). kApplied with *index, the place
/// it would take in capture order.
template <typename S, typename Diagnostics>
FixOutcome admitFix(const SampleHistoryBase<S>& samples, const FixHistoryBase<S>& fixes, hal::TimeUs t_meas_us,
                    Diagnostics& diag, std::size_t* index) {
  if (samples.empty() || t_meas_us > samples.newestTimeUs()) {
    ++diag.fixes_not_covered;
    return FixOutcome::kNotYetCovered;
  }
  if (t_meas_us < samples.oldestTimeUs()) {
    ++diag.fixes_too_old;
    return FixOutcome::kTooOld;
  }
  bool duplicate = false;
  *index = fixes.insertionIndex(t_meas_us, &duplicate);
  if (duplicate) {
    ++diag.fixes_duplicate;
    return FixOutcome::kDuplicate;
  }
  return FixOutcome::kApplied;
}

struct NavigatorDiagnostics {
  std::uint64_t imu_samples = 0;
  std::uint64_t imu_rejected = 0;         ///< Invalid or non-increasing samples (not recorded).
  std::uint64_t imu_implausible = 0;      ///< Of those: non-finite, beyond any sensor's range, or untimed.
  std::uint64_t imu_gaps = 0;             ///< Intervals longer than the strapdown's max gap (live).
  std::uint32_t fixes_applied = 0;
  std::uint32_t fixes_out_of_order = 0;   ///< Applied with a capture time before an applied one.
  std::uint32_t fixes_too_old = 0;
  std::uint32_t fixes_duplicate = 0;
  std::uint32_t fixes_not_covered = 0;    ///< Offers refused until samples reach them.
  std::uint32_t ill_conditioned = 0;      ///< 6×6 solves that fell back (bias kept).
  std::uint32_t drift_not_converged = 0;
  std::uint32_t windows_truncated = 0;    ///< History too short for a window: size the horizon up.
  std::uint32_t fixes_evicted = 0;        ///< Records dropped because the fix history was full.
  std::uint64_t device_attitudes = 0;     ///< Device attitudes recorded (DriftMode::kDevice).
  std::uint64_t device_attitudes_rejected = 0;  ///< Non-finite, far from unit norm, or not increasing.
  std::uint32_t device_attitude_missing = 0;    ///< Drift solves skipped: no device attitude at a fix time.
  std::uint64_t replay_steps_total = 0;   ///< Strapdown steps spent in work() (estimates and replays).
  std::uint64_t replay_steps_last = 0;    ///< Of the last completed job.
  std::uint64_t replay_steps_max = 0;     ///< The worst completed job (one or more fix arrivals).
  std::uint32_t refixes_max = 0;          ///< Most fixes re-derived by one arrival.
  std::uint32_t jobs_split = 0;           ///< Jobs that needed more than one work() call to complete.
  std::uint32_t jobs_restarted = 0;       ///< Jobs restarted by a fix that arrived while they ran.
  IntegrityCounters integrity{};          ///< Faults by reason, losses, fixes refused from before a loss.
};

/// The real-time output: the estimate known now.
template <typename S>
struct NavOutput {
  NavState<S> state{};
  ImuCorrections<S> corrections{};
  NavStatus status = NavStatus::kInitialising;
  hal::DurationUs fix_age_us = -1;  ///< State time minus the newest applied fix's capture time; -1 before any fix.
  bool position_valid = false;      ///< False while initialising.
  /// The horizontal 95 % radius of the position error, m (the error-state filter's: horizontal_radius.hpp);
  /// negative when the estimator has no covariance (the paper's method) or the position is not valid.
  S r95_m = S(-1);
  bool replay_pending = false;      ///< A fix was accepted but its replay has not caught up yet.
};

template <typename S>
class Navigator {
 public:
  /// `device_attitudes` is needed by DriftMode::kDevice only (may be null otherwise).
  Navigator(const NavigatorConfig& config, SampleHistoryBase<S>& samples, FixHistoryBase<S>& fixes,
            AttitudeHistoryBase<S>* device_attitudes = nullptr);

  /// Records the sample and propagates the real-time state. kInvalidSample / kTimeNotIncreasing: ignored
  /// and counted. The real-time state is checked after every step and every completed job (integrity.hpp):
  /// on a fault the navigator is lost (NavStatus::kLost), forgets its fixes and restarts from the next fix
  /// captured after the newest sample at the fault; earlier fixes are refused (kTooOld, counted in
  /// integrity.fixes_before_reset).
  hal::Status onImu(const hal::ImuSample& sample);
  /// For a sample history shared with other navigators (shared_sample_feed.hpp): propagates from `rec`,
  /// which the feed has just recorded as the newest record of this navigator's history. A record that is
  /// not the newest one of this history (the navigator is wired to another history) is refused:
  /// kInvalidSample, counted in imu_rejected.
  hal::Status onRecordedImu(const ImuRecord<S>& rec);
  /// Records the device's own attitude (DriftMode::kDevice). Non-finite, |q| off by more than
  /// hal::kQuatNormTolerance, a time beyond ±2^52 µs, or not after the previous one: kInvalidSample / kTimeNotIncreasing, counted. kUnsupported without a history.
  hal::Status onDeviceAttitude(const hal::AttitudeSample& sample);
  /// Applies a validated fix (see FixQueue) with rewind and replay, all at once.
  FixOutcome onFix(const hal::AbsoluteFix& fix);
  /// Accepts a fix into the fix history and schedules its rewind and replay (kApplied), without doing it.
  FixOutcome submitFix(const hal::AbsoluteFix& fix);
  /// Carries the scheduled job forward by at most max_steps strapdown steps (a derivation's closing solves,
  /// the 3×3 drift update and the 6×6 system, count none). Returns the steps spent; busy() tells whether
  /// work remains.
  std::uint64_t work(std::uint64_t max_steps);
  bool busy() const { return job_.active; }

  const NavOutput<S>& output() const { return output_; }
  const NavigatorDiagnostics& diagnostics() const { return diag_; }
  const NavigatorConfig& config() const { return config_; }
  const FixHistoryBase<S>& fixHistory() const { return fixes_; }
  const SampleHistoryBase<S>& sampleHistory() const { return samples_; }

  /// The trajectory as the navigator knows it now, for every recorded sample at or after t_from_us:
  /// visit(state, status) per sample, derived from the fixes applied so far (post-processing view).
  template <typename Visit>
  void replayTrajectory(hal::TimeUs t_from_us, Visit&& visit) const;

 private:
  struct Job {
    bool active = false;
    bool replaying = false;     // derivations done; the cursor chases the newest sample
    bool deriving = false;      // next_fix's derivation has begun (`derivation_` holds where it is)
    std::size_t next_fix = 0;   // next fix record to derive
    std::size_t first_fix = 0;  // where this job started (for refixes_max)
    std::uint64_t steps = 0;    // spent so far
    std::uint32_t calls = 0;    // work() calls that advanced it
  };
  // A fix's derivation in parts (fix_derivation.cpp): the passes still due, in this order, and what the
  // ones done have given. Each pass runs through run_, within the budget of the work() calls.
  enum class Phase : std::uint8_t { kPredict, kDrift, kVelocity, kDone };
  enum class VelocityFrom : std::uint8_t { kZero, kThreeFixes, kTwoFixes, kPrediction };
  struct Derivation {
    Phase phase = Phase::kDone;
    bool pass_begun = false;          // the current phase's pass (or solver) has started
    bool attitude_predicted = false;  // a position-only fix keeps the propagated attitude
    bool drift_solved = false;        // a drift solve is due (kDrift)
    VelocityFrom velocity = VelocityFrom::kZero;
    ImuCorrections<S> c{};
    NavState<S> state{};              // the record's state, flags, condition and alignment, written at the end
    std::uint8_t flags = 0;
    double condition = 0.0;
    Quat<S> device_to_n = Quat<S>::Identity();
    hal::TimeUs t_first_us = 0;       // the earliest sample time its passes start from
    hal::TimeUs oldest_at_begin_us = 0;
  };

  // Begins the derivation of fix record m: what needs no pass is written into the record now.
  void beginDerivation(std::size_t m);
  // Carries it forward by at most max_steps strapdown steps (added to *spent); true when it is written.
  bool continueDerivation(std::size_t m, std::uint64_t max_steps, std::uint64_t* spent);
  bool derivationLostItsSamples() const;
  FixAnchor<S> anchorOfDerivation(const hal::AbsoluteFix& f) const;  // the fix being derived, as derived so far
  void finishJob();
  void updateOutput();
  void checkIntegrity();
  void loseTrack(IntegrityFault fault);
  FixAnchor<S> anchorOf(std::size_t i) const;

  NavigatorConfig config_;
  SampleHistoryBase<S>& samples_;
  FixHistoryBase<S>& fixes_;
  AttitudeHistoryBase<S>* device_;
  Strapdown<S> live_;
  SegmentRunner<S> run_;  // every pass of a job: the derivations' solves, then the replay to the present
  DriftSolver<S> drift_;
  VelocitySolver<S> velocity_;
  Job job_{};
  Derivation derivation_{};
  bool live_started_ = false;
  // The fix the real-time state propagates from (the newest when the last job ended): the output's
  // corrections, fix age and status follow it while a job re-derives the records.
  hal::TimeUs live_fix_t_us_ = 0;
  std::uint8_t live_fix_flags_ = 0;
  ImuCorrections<S> live_corrections_{};
  bool lost_ = false;
  hal::TimeUs reset_after_us_ = hal::kTimeUnknownUs;  // fixes captured at or before this are refused
  NavOutput<S> output_{};
  NavigatorDiagnostics diag_{};
};

template <typename S>
template <typename Visit>
void Navigator<S>::replayTrajectory(hal::TimeUs t_from_us, Visit&& visit) const {
  if (fixes_.empty()) return;
  SegmentRunner<S> run(samples_, config_.strapdown);
  for (std::size_t j = 0; j < fixes_.size(); ++j) {
    const FixRecord<S>& r = fixes_.at(j);
    const hal::TimeUs t_next = j + 1 < fixes_.size() ? fixes_.at(j + 1).fix.t_meas_us : INT64_MAX;
    if (t_next < t_from_us) continue;
    run.start(r.state, r.corrections);
    const NavStatus st = (r.flags & kFixVelocityKnown) ? NavStatus::kTracking : NavStatus::kInitialising;
    // Samples strictly before the next fix's capture time belong to this fix's propagation; the sample at
    // or after it is shown with the next fix applied (as the live run shows it).
    run.advanceTo(t_next - 1, [&](const NavState<S>& s, std::size_t) {
      if (s.t_us >= t_from_us) visit(s, st);
    });
  }
}

}  // namespace irbnav::core
