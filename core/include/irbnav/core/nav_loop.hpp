#pragma once
/// @file
/// NavLoop: the fixed-period step of the navigation loop (docs/navigator.md, "The timed loop").
///
/// Each step(now_us) submits, in queue order, every queued fix whose arrival time has passed (t_rx_us ≤
/// now_us) to the navigator, then lets it work on the rewind and replay for at most budget_replay_steps
/// strapdown steps. A fix whose capture time the IMU history does not reach yet stays at the head of the
/// queue and is offered again at the next step. The loop never reads a clock: on the rig the caller
/// passes hal::monotonicNow(), in simulation a virtual clock (the time of the newest sample), so a replayed
/// fix becomes visible exactly when the rig would have seen it.
/// Deadline monitoring: the work of a step is measured in strapdown steps (deterministic); the caller,
/// which owns the clock, may report each step's wall time with recordStepDuration() against the budget.
/// Replay policy (docs/navigator.md): work beyond the budget is split across steps: the navigator keeps
/// propagating on the previous estimates until the replay catches up, then switches (the result is
/// bitwise the same as an unsplit replay). One fix derivation is never split, so a step can exceed the
/// budget by at most one derivation; such a step is counted as an overrun. Never allocates.

#include <cstdint>

#include "irbnav/core/fix_queue.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

struct NavLoopConfig {
  hal::DurationUs period_us = 10'000;            ///< Nominal step period (100 Hz).
  hal::DurationUs budget_us = 10'000;            ///< Wall-time budget of one step (reported by the caller).
  std::uint64_t budget_replay_steps = 20'000;    ///< Strapdown steps one loop step may spend on fixes.
  int max_fixes_per_step = 8;                    ///< Fixes delivered per step at most (the rest wait).
};

struct NavLoopDiagnostics {
  std::uint64_t steps = 0;
  std::uint64_t fixes_delivered = 0;
  std::uint64_t fixes_waiting_steps = 0;    ///< Steps that ended with a due fix still waiting for samples.
  std::uint64_t steps_with_pending_replay = 0;  ///< Steps that ended with the replay not caught up yet.
  std::uint64_t overruns = 0;               ///< Steps over budget (work or reported wall time).
  std::uint64_t worst_step_replay_steps = 0;
  hal::DurationUs worst_step_us = 0;        ///< As reported by recordStepDuration().
  hal::TimeUs last_now_us = hal::kTimeUnknownUs;
  std::uint64_t clock_backwards = 0;        ///< Steps whose now_us went backwards (ignored).
};

/// `Nav` is the paper's Navigator<S> or the FilterNavigator<S>: anything with submitFix(), work(), busy().
template <typename S, typename Nav = Navigator<S>>
class NavLoop {
 public:
  NavLoop(Nav& navigator, FixQueueBase& queue, const NavLoopConfig& config)
      : nav_(navigator), queue_(queue), config_(config) {}

  /// One loop step at time now_us. Returns the strapdown steps spent on fixes in this step.
  std::uint64_t step(hal::TimeUs now_us);
  /// The caller's measurement of the last step's wall time.
  void recordStepDuration(hal::DurationUs elapsed_us);

  const NavLoopDiagnostics& diagnostics() const { return diag_; }
  const Nav& navigator() const { return nav_; }

 private:
  Nav& nav_;
  FixQueueBase& queue_;
  NavLoopConfig config_;
  NavLoopDiagnostics diag_{};
};

template <typename S, typename Nav>
std::uint64_t NavLoop<S, Nav>::step(hal::TimeUs now_us) {
  if (diag_.last_now_us != hal::kTimeUnknownUs && now_us < diag_.last_now_us) {
    ++diag_.clock_backwards;
    return 0;
  }
  diag_.last_now_us = now_us;
  ++diag_.steps;
  hal::AbsoluteFix fix;
  for (int n = 0; n < config_.max_fixes_per_step && queue_.peek(fix) && fix.t_rx_us <= now_us; ++n) {
    const FixOutcome o = nav_.submitFix(fix);
    if (o == FixOutcome::kNotYetCovered) {
      ++diag_.fixes_waiting_steps;
      break;  // stays at the head: offered again next step
    }
    queue_.pop(fix);
    ++diag_.fixes_delivered;
  }
  const std::uint64_t work = nav_.work(config_.budget_replay_steps);
  if (nav_.busy()) ++diag_.steps_with_pending_replay;
  if (work > diag_.worst_step_replay_steps) diag_.worst_step_replay_steps = work;
  if (work > config_.budget_replay_steps) ++diag_.overruns;
  return work;
}

template <typename S, typename Nav>
void NavLoop<S, Nav>::recordStepDuration(hal::DurationUs elapsed_us) {
  if (elapsed_us > diag_.worst_step_us) diag_.worst_step_us = elapsed_us;
  if (elapsed_us > config_.budget_us) ++diag_.overruns;
}

}  // namespace irbnav::core
