// The Cortex-M4F firmware image: the board's composition root. Every object is a static instance built
// before main (no heap anywhere: the image's symbol table is checked for malloc, free, _sbrk and
// operator new after linking). The GX3-35's UART stream, received on UART0 by interrupt (board/cmsdk_uart.hpp),
// is decoded by the driver's receive path
// (drivers/gx3/gx3_imu_source.hpp: framing, decode, tick unwrapping, host-time mapping) and its samples
// feed both float navigators on one sample history (rig_navigators.hpp: the error-state filter, whose
// output the rig shows, and the paper's navigator beside it), with the fixes that UART1's fix link accepts
// (fix_uart_link.hpp: COBS frames, HMAC-SHA256, the admission policy) pushed into their queues. The device
// is expected configured and streaming (bring-up
// from the host, `irbnav capture --rate`, saved with --save); the firmware only listens.
//
// Sizing (docs/firmware.md): 100 Hz, a 7 s horizon (fixes every 1 s up to 5 s late), RAM for data, bss
// and the stack reserve within 64 KiB (checked on the linked image; the stack's peak is measured by the
// self-test on the emulated Cortex-M4).
#include <cstdint>

#include "../board/cmsdk_uart.hpp"
#include "../board/systick_clock.hpp"
#include "../board/uart_byte_stream.hpp"
#include "fix_uart_link.hpp"
#include "irbnav/drivers/gx3/gx3_imu_source.hpp"
#include "irbnav/hal/clock.hpp"
#include "rig_navigators.hpp"

namespace {

using irbnav::hal::ImuSample;
using irbnav::hal::Status;

// 256 B: about 45 ms of the GX3-35's 100 Hz stream (~5.6 kB/s), polled every loop step (10 ms).
irbnav::platform::cortex_m4f::UartRxRing<256> g_uart_rx;  // .bss
irbnav::platform::cortex_m4f::UartByteStream g_uart(g_uart_rx);
// UART0 receives the GX3-35's stream by interrupt (board/cmsdk_uart.hpp), at 115200 baud.
irbnav::platform::cortex_m4f::CmsdkUart g_uart0(irbnav::platform::cortex_m4f::kUart0Base,
                                                irbnav::platform::cortex_m4f::kUart0RxIrq, g_uart);
irbnav::drivers::gx3::Gx3ImuSource g_imu(g_uart, irbnav::hal::monotonicNow);
// A late fix's replay is split across loop steps, kReplayStepsPerLoopStep strapdown steps per navigator in
// each (rig_navigators.hpp; its cost measured under qemu -icount: docs/firmware.md, "Cost on the MCU").
constexpr irbnav::core::NavLoopConfig kLoopConfig{10'000, 10'000,
                                                  irbnav::platform::cortex_m4f::kReplayStepsPerLoopStep, 4};
irbnav::platform::cortex_m4f::RigNavigators g_rig(irbnav::core::NavigatorConfig{},
                                                  irbnav::core::FilterNavigatorConfig{}, kLoopConfig);
// UART1 takes the fix link's frames (fix_uart_link.hpp): its fixes go into both navigators' queues.
irbnav::platform::cortex_m4f::UartRxRing<128> g_fix_rx;  // .bss
irbnav::platform::cortex_m4f::FixUartLink g_fix_link(g_fix_rx, irbnav::drivers::fixlink::FixIngestConfig{});
volatile std::uint32_t g_samples_in = 0;  // visible to a debugger
volatile std::uint32_t g_fixes_in = 0;

}  // namespace

extern "C" void Uart0Rx_Handler(void) { g_uart0.onRxInterrupt(); }
extern "C" void Uart1Rx_Handler(void) { g_fix_link.onRxInterrupt(); }

int main() {
  irbnav::platform::cortex_m4f::startSysTick(25'000'000u);
  g_uart0.start(25'000'000u / 115'200u);
  g_fix_link.start(25'000'000u / 115'200u);
  for (;;) {
    ImuSample sample;
    while (g_imu.poll(sample) == Status::kOk) {
      if (g_rig.onImu(sample) == Status::kOk) g_samples_in = g_samples_in + 1;
    }
    g_uart0.service();
    g_fixes_in = g_fixes_in + g_fix_link.poll(g_rig);
    const irbnav::hal::TimeUs t0 = irbnav::hal::monotonicNow();
    g_rig.step(t0);
    g_rig.recordStepDuration(irbnav::hal::monotonicNow() - t0);  // worst step and overruns, in wall time
  }
}
