#pragma once
/// @file
/// waitForTick(): the firmware's loop paced by the board clock (docs/firmware.md, "The timed loop"). Sleeps
/// (board/wait_for_interrupt.hpp) until the schedule's next tick is due, calling idle() (the fix link's
/// frames, the UARTs' service) at every wake-up, and returns the clock's time then. An interrupt taken
/// between the due check and the WFI leaves nothing pending, so that sleep ends at the next millisecond:
/// a tick starts at most about 1 ms after it is due, plus the idle work. Never allocates.
#include "../board/wait_for_interrupt.hpp"
#include "irbnav/core/loop_schedule.hpp"
#include "irbnav/hal/clock.hpp"

namespace irbnav::platform::cortex_m4f {

template <typename Idle>
hal::TimeUs waitForTick(const core::LoopSchedule& schedule, Idle&& idle) {
  for (;;) {
    idle();
    const hal::TimeUs now = hal::monotonicNow();
    if (schedule.due(now)) return now;
    waitForInterrupt();
  }
}

}  // namespace irbnav::platform::cortex_m4f
