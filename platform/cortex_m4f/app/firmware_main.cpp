// The Cortex-M4F firmware image: the board's composition root. Every object is a static instance built
// before main (no heap anywhere: the image's symbol table is checked for malloc, free, _sbrk and
// operator new after linking). The GX3-35's UART stream, received on UART0 by interrupt (board/cmsdk_uart.hpp),
// is decoded by the driver's receive path
// (drivers/gx3/gx3_imu_source.hpp: framing, decode, tick unwrapping, host-time mapping) and its samples
// feed both float navigators on one sample history (rig_navigators.hpp: the error-state filter, whose
// output the rig shows, and the paper's navigator beside it), with the fixes that UART1's fix link accepts
// (fix_uart_link.hpp: COBS frames, HMAC-SHA256, the admission policy) pushed into their queues. The filter's
// solution leaves on UART2 as COBS-framed solution records, with a status record once a second
// (solution_uart_link.hpp, rig_status.hpp). The device
// is expected configured and streaming (bring-up
// from the host, `irbnav capture --rate`, saved with --save); the firmware only listens.
//
// The loop is paced by the board clock (docs/firmware.md, "The timed loop"): a tick every 10 ms on
// core::LoopSchedule's grid, the core asleep (WFI) between SysTick's 1 kHz interrupts and the UARTs' while
// it waits; waiting, it passes the fix link's accepted fixes to the queues as they come; at each tick it
// navigates the samples that arrived and steps both navigators' loops (their replays split within the
// budget). The schedule counts each tick's lateness and work, overruns and skipped ticks.
//
// Sizing (docs/firmware.md): 100 Hz, a 7 s horizon (fixes every 1 s up to 5 s late), RAM for data, bss
// and the stack reserve within 64 KiB (checked on the linked image; the stack's peak is measured by the
// self-test on the emulated Cortex-M4).
#include <cstdint>

#include "../board/cmsdk_uart.hpp"
#include "../board/systick_clock.hpp"
#include "../board/uart_byte_stream.hpp"
#include "loop_pacing.hpp"
#include "fix_uart_link.hpp"
#include "irbnav/core/loop_schedule.hpp"
#include "irbnav/core/silence_monitor.hpp"
#include "irbnav/drivers/gx3/gx3_imu_source.hpp"
#include "irbnav/hal/clock.hpp"
#include "rig_navigators.hpp"
#include "rig_status.hpp"
#include "solution_uart_link.hpp"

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
// UART2 sends the filter's solution (solution_uart_link.hpp): 10 a second, and at once when a fix's replay
// has caught up (the corrected solution).
irbnav::platform::cortex_m4f::SolutionUartLink g_solution;
constexpr std::uint32_t kTicksPerSolution = 10;
constexpr std::uint32_t kTicksPerStatus = 100;  // the status record once a second
std::uint32_t g_ticks_since_solution = 0;
std::uint32_t g_applied_sent = 0;
irbnav::core::LoopSchedule g_schedule(kLoopConfig.period_us);
// UART0 without a sample for 0.5 s is a silence (an unplug), counted in the status record; the navigators
// coast across the gap and go on when the samples return (docs/eskf.md, docs/firmware.md).
irbnav::core::SilenceMonitor g_silence(500'000);  // the ticks' account, for a debugger
volatile std::uint32_t g_samples_in = 0;  // visible to a debugger
// The recording image (IRBNAV_M4_RECORD_INPUTS, docs/firmware.md "The whole-rig bench"): UART2 carries
// every sample navigated and every fix queued too, as input records, for a host replay of the run.
#if defined(IRBNAV_M4_RECORD_INPUTS)
constexpr bool kRecordInputs = true;
#else
constexpr bool kRecordInputs = false;
#endif
// The fix link's sink: the navigators' queues (and, recording, UART2).
struct FixSink {
  void pushFix(const irbnav::hal::AbsoluteFix& fix) {
    g_rig.pushFix(fix);
    if (kRecordInputs) g_solution.sendInput(fix);
  }
} g_fix_sink;
volatile std::uint32_t g_fixes_in = 0;

}  // namespace

extern "C" void Uart0Rx_Handler(void) { g_uart0.onRxInterrupt(); }
extern "C" void Uart1Rx_Handler(void) { g_fix_link.onRxInterrupt(); }
extern "C" void Uart2Tx_Handler(void) { g_solution.onTxInterrupt(); }

namespace {

void publishSolution(irbnav::hal::TimeUs now_us) {
  const irbnav::core::NavOutput<float>& out = g_rig.filter().output();
  const std::uint32_t applied = g_rig.filter().diagnostics().fixes_applied;
  const bool corrected = applied != g_applied_sent && !out.replay_pending;
  if (!corrected && ++g_ticks_since_solution < kTicksPerSolution) return;
  g_ticks_since_solution = 0;
  if (corrected) g_applied_sent = applied;
  // The samples are on the board clock (the driver's time mapping): the state's time is the rig's. Before the
  // first sample it is unknown, and the record carries the tick's time.
  const auto rejected = static_cast<std::uint32_t>(g_fix_link.link().ingest().rejected());
  const irbnav::hal::TimeUs t_mono_us = out.state.t_us != irbnav::hal::kTimeUnknownUs ? out.state.t_us : now_us;
  g_solution.send(irbnav::platform::cortex_m4f::solutionRecordOf(out, t_mono_us, applied, rejected, corrected));
}

void publishStatus(irbnav::hal::TimeUs now_us) {
  if (g_schedule.diagnostics().ticks % kTicksPerStatus != 0) return;
  irbnav::platform::cortex_m4f::RigStatusParts p;
  p.samples = g_samples_in;
  p.uart0 = &g_uart0.counters();
  p.uart0_ring_overruns = g_uart.rxOverruns();
  p.framing = &g_imu.decoder().framing();
  p.fixes = &g_fix_link.link().ingest();
  p.fix_frames = &g_fix_link.link().frames();
  p.fixes_applied = g_rig.filter().diagnostics().fixes_applied;
  p.loop = &g_schedule.diagnostics();
  p.worst_replay_steps = g_rig.filterLoop().worst_step_replay_steps;
  p.silences = &g_silence.counters();
  g_solution.sendStatus(irbnav::platform::cortex_m4f::rigStatusOf(now_us, p));
}

}  // namespace

int main() {
  irbnav::platform::cortex_m4f::startSysTick(25'000'000u);
  g_uart0.start(25'000'000u / 115'200u);
  g_fix_link.start(25'000'000u / 115'200u);
  g_solution.start(25'000'000u / 115'200u);
  g_schedule.start(irbnav::hal::monotonicNow());
  for (;;) {
    // Until the tick: the fix link's frames, each accepted fix queued as it comes.
    const irbnav::hal::TimeUs t0 = irbnav::platform::cortex_m4f::waitForTick(g_schedule, [] {
      g_fixes_in = g_fixes_in + g_fix_link.poll(g_fix_sink);
      g_uart0.service();
    });
    g_schedule.beginTick(t0);
    ImuSample sample;
    while (g_imu.poll(sample) == Status::kOk) {
      g_silence.onSample(sample.t_rx_us);
      const Status st = g_rig.onImu(sample);
      if (st == Status::kOk) g_samples_in = g_samples_in + 1;
      // Recorded by the feed and navigated (the first sample after a gap is kGap): an input of the run.
      if (kRecordInputs && (st == Status::kOk || st == Status::kGap)) g_solution.sendInput(sample);
    }
    g_uart0.service();
    g_rig.step(t0);
    const irbnav::hal::TimeUs t1 = irbnav::hal::monotonicNow();
    g_rig.recordStepDuration(t1 - t0);  // worst step and overruns, in wall time
    publishSolution(t1);
    g_schedule.endTick(t1);
    g_silence.check(t1);
    publishStatus(t1);
  }
}
