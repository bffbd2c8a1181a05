#pragma once
/// @file
/// waitForInterrupt(): the core sleeps until an interrupt (ARMv7-M ARM A7.7.261, WFI); the DSB first
/// completes the memory accesses before the sleep. The firmware's wake-up sources are SysTick's 1 kHz
/// interrupt (board/systick_clock.hpp) and the UARTs' RX interrupts, so a sleep lasts at most 1 ms.

namespace irbnav::platform::cortex_m4f {

inline void waitForInterrupt() {
#if defined(__arm__)
  __asm volatile("dsb\n\twfi" ::: "memory");
#endif
}

}  // namespace irbnav::platform::cortex_m4f
