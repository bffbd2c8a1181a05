#include "systick_clock.hpp"

#include "irbnav/hal/clock.hpp"

namespace {
volatile std::uint32_t* const kSystCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010u);
volatile std::uint32_t* const kSystRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014u);
volatile std::uint32_t* const kSystCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018u);
volatile std::uint64_t g_ms = 0;
std::uint32_t g_ticks_per_ms = 25'000;
}  // namespace

extern "C" void SysTick_Handler() { g_ms = g_ms + 1; }

namespace irbnav::platform::cortex_m4f {

void startSysTick(std::uint32_t core_hz) {
  g_ticks_per_ms = core_hz / 1000u;
  *kSystRvr = g_ticks_per_ms - 1u;
  *kSystCvr = 0u;
  *kSystCsr = 0x7u;  // enable, interrupt, processor clock
}

}  // namespace irbnav::platform::cortex_m4f

namespace irbnav::hal {

TimeUs monotonicNow() {
  // Read the millisecond count on both sides of the down-counter to get a consistent pair.
  std::uint64_t ms;
  std::uint32_t cvr;
  do {
    ms = g_ms;
    cvr = *kSystCvr;
  } while (ms != g_ms);
  const std::uint32_t elapsed = (g_ticks_per_ms - 1u) - cvr;
  return static_cast<TimeUs>(ms) * 1000 + static_cast<TimeUs>(elapsed * 1000u / g_ticks_per_ms);
}

}  // namespace irbnav::hal
