#pragma once
/// @file
/// The platform's monotonic clock, resolved at link time: each executable links exactly one definition
/// (platform/posix: CLOCK_MONOTONIC; platform/cortex_m4f: SysTick; test doubles: a settable fake).
/// A binary therefore cannot mix a live and a replayed clock by accident.
/// The core never calls it: time reaches the core as arguments only.

#include "irbnav/hal/time.hpp"

namespace irbnav::hal {

/// Microseconds since an arbitrary fixed origin; never decreases. Never blocks, never allocates.
TimeUs monotonicNow();

}  // namespace irbnav::hal
