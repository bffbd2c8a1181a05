#include "systick_clock.hpp"

#include "irbnav/hal/clock.hpp"

namespace {
volatile std::uint32_t* const kSystCsr = reinterpret_cast<volatile std::uint32_t*>(0xE000E010u);
volatile std::uint32_t* const kSystRvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E014u);
volatile std::uint32_t* const kSystCvr = reinterpret_cast<volatile std::uint32_t*>(0xE000E018u);
volatile std::uint32_t* const kScbIcsr = reinterpret_cast<volatile std::uint32_t*>(0xE000ED04u);
constexpr std::uint32_t kPendStSet = 1u << 26;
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
  // The millisecond count and the down-counter, read as a consistent pair. Inside an interrupt handler that
  // SysTick cannot preempt, the counter may have wrapped with its interrupt still pending (g_ms not yet
  // counted): ICSR's PENDSTSET says so (ARMv7-M ARM B3.2.4), and the counter read after seeing it is past
  // the wrap, so the pair is (g_ms + 1, that reading). At thread level a pending SysTick runs at once and
  // changes g_ms, and the loop reads again.
  for (;;) {
    const std::uint64_t ms = g_ms;
    std::uint32_t cvr = *kSystCvr;
    std::uint64_t count = ms;
    if ((*kScbIcsr & kPendStSet) != 0u) {
      cvr = *kSystCvr;
      count = ms + 1;
    }
    if (g_ms == ms) {
      const std::uint32_t elapsed = (g_ticks_per_ms - 1u) - cvr;
      return static_cast<TimeUs>(count) * 1000 + static_cast<TimeUs>(elapsed * 1000u / g_ticks_per_ms);
    }
  }
}

}  // namespace irbnav::hal
