#pragma once
/// @file
/// hal::monotonicNow() on the Cortex-M4F: SysTick counting at the core clock, 1 kHz interrupt, µs from
/// the millisecond count plus the current reload count (ARMv7-M ARM B3.3: SYST_CSR, SYST_RVR, SYST_CVR).

#include <cstdint>

namespace irbnav::platform::cortex_m4f {

/// Starts SysTick for a core clock of `core_hz` (25 MHz on the MPS2 AN386). Call once before use.
void startSysTick(std::uint32_t core_hz);

}  // namespace irbnav::platform::cortex_m4f
