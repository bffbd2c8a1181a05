#pragma once
/// @file
/// Scheduling for the live loop (`irbnav run`, docs/live.md "Figures"). The timer slack is set to 1 µs
/// (Linux merges timer wake-ups within the slack, 50 µs by default: a 1 kHz loop's jitter). enterRealtime
/// asks for SCHED_FIFO at `priority` and locks the process's memory (mlockall), so neither a time-sharing
/// neighbour nor a page fault delays a tick; it needs CAP_SYS_NICE and CAP_IPC_LOCK (or root), and says so
/// when refused.

#include <string>

namespace irbnav::platform::posix {

/// PR_SET_TIMERSLACK to 1 µs for this thread. False when the kernel refuses (nothing changes).
bool tightenTimerSlack();
/// SCHED_FIFO at priority (1-99) and mlockall(MCL_CURRENT | MCL_FUTURE). False with `error` (what was
/// refused and what it needs); the process is left as it was when the first step fails.
bool enterRealtime(int priority, std::string& error);

}  // namespace irbnav::platform::posix
