// The UART bench image: the firmware's receive path on the emulated board, fed a GX3-35 byte stream on UART0
// (qemu-system-arm -serial, the host's file or pipe behind it). The RX interrupt moves each byte into the
// ring with its arrival time (board/cmsdk_uart.hpp), the GX3-35 driver frames, decodes and time-maps them
// into samples (drivers/gx3/gx3_imu_source.hpp), exactly as in the firmware image. Once the stream has been
// quiet for 0.5 s (or nothing came for 20 s), it reports through semihosting what the UART, the framing and
// the decoder counted, and exits with the number of failed checks: bytes received, no byte lost in the
// UART or the ring, packets framed, and the ring's flow control exercised by the loop's stalls. UART1 takes
// the fix link's frames at the same time (fix_uart_link.hpp, fed by fix_frames.py): it reports each verdict's
// count, which uart_bench.sh compares with what the frames' writer says they must be.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "../board/cmsdk_uart.hpp"
#include "../board/systick_clock.hpp"
#include "../board/uart_byte_stream.hpp"
#include "loop_pacing.hpp"
#include "irbnav/drivers/gx3/gx3_imu_source.hpp"
#include "fix_uart_link.hpp"
#include "irbnav/core/silence_monitor.hpp"
#include "rig_status.hpp"
#include "solution_uart_link.hpp"
#include "irbnav/hal/clock.hpp"

extern "C" void initialise_monitor_handles(void);
extern "C" void irbnavBoardEarlyInit(void) { initialise_monitor_handles(); }
extern "C" void irbnavBoardExit(int code) { std::exit(code); }

namespace {

namespace m4 = irbnav::platform::cortex_m4f;

m4::UartRxRing<256> g_rx;  // .bss
m4::UartByteStream g_stream(g_rx);
m4::CmsdkUart g_uart0(m4::kUart0Base, m4::kUart0RxIrq, g_stream);
irbnav::drivers::gx3::Gx3ImuSource g_imu(g_stream, irbnav::hal::monotonicNow);

// UART1: the fix link as in the firmware, but admitting any capture time and rate: the bench's frames come
// from a file at the line's full speed, stamped with the sender's own times (fix_frames.py).
irbnav::drivers::fixlink::FixIngestConfig benchFixConfig() {
  irbnav::drivers::fixlink::FixIngestConfig c;
  c.clock = irbnav::drivers::fixlink::SenderClock::kFixed;
  c.max_age_us = 3600 * irbnav::hal::kUsPerS;
  c.max_ahead_us = 3600 * irbnav::hal::kUsPerS;
  c.rate_hz = 100'000;
  c.burst = 100'000;
  return c;
}
m4::UartRxRing<128> g_fix_rx;  // .bss
m4::FixUartLink g_fix_link(g_fix_rx, benchFixConfig());
// UART2: the solution stream's link as in the firmware (solution_uart_link.hpp). The bench sends one record
// for each accepted fix, its position and attitude, which uart_bench.sh decodes on the host and compares
// with the fixes sent.
m4::SolutionUartLink g_solution;
struct FixEcho {
  std::uint32_t pushed = 0;
  void pushFix(const irbnav::hal::AbsoluteFix& fix) {
    ++pushed;
    irbnav::drivers::fixlink::SolutionRecord r;
    r.t_mono_us = fix.t_rx_us;
    r.t_us = fix.t_meas_us;
    r.status = irbnav::drivers::fixlink::SolutionStatus::kTracking;
    r.valid = true;
    r.corrected = true;
    for (int i = 0; i < 3; ++i) r.p_n_m[i] = fix.p_n_m[static_cast<std::size_t>(i)];
    for (int i = 0; i < 4; ++i) r.q_nb[i] = static_cast<float>(fix.q_nb[static_cast<std::size_t>(i)]);
    r.fix_age_s = 0.0f;
    r.fixes_applied = pushed;
    r.r95_m = static_cast<float>(fix.sigma_pos_m);
    g_solution.send(r);
  }
} g_fix_sink;

constexpr irbnav::hal::DurationUs kTickUs = 10'000;  // the firmware's loop period
constexpr irbnav::hal::DurationUs kQuietUs = 3'000'000;  // longer than the unplug uart_bench.sh plays (2 s)
irbnav::core::SilenceMonitor g_silence(500'000);          // as the firmware's: UART0 silent for 0.5 s
constexpr irbnav::hal::DurationUs kNothingUs = 20'000'000;
constexpr std::uint32_t kCoreHz = 25'000'000u;
constexpr std::uint32_t kBaud = 115'200u;

m4::RigStatusParts statusParts(std::uint32_t samples, const irbnav::core::LoopSchedule& schedule) {
  m4::RigStatusParts p;
  p.samples = samples;
  p.uart0 = &g_uart0.counters();
  p.uart0_ring_overruns = g_stream.rxOverruns();
  p.framing = &g_imu.decoder().framing();
  p.fixes = &g_fix_link.link().ingest();
  p.fix_frames = &g_fix_link.link().frames();
  p.fixes_applied = g_fix_sink.pushed;
  p.loop = &schedule.diagnostics();
  p.silences = &g_silence.counters();
  return p;
}

}  // namespace

extern "C" void Uart0Rx_Handler(void) { g_uart0.onRxInterrupt(); }
extern "C" void Uart1Rx_Handler(void) { g_fix_link.onRxInterrupt(); }
extern "C" void Uart2Tx_Handler(void) { g_solution.onTxInterrupt(); }

int main() {
  m4::startSysTick(kCoreHz);
  const irbnav::hal::TimeUs t_start = irbnav::hal::monotonicNow();  // before the first byte can arrive
  g_uart0.start(kCoreHz / kBaud);
  g_fix_link.start(kCoreHz / kBaud);
  g_solution.start(kCoreHz / kBaud);
  irbnav::hal::TimeUs t_last = t_start;
  std::uint32_t last_bytes = 0, samples = 0, bad_times = 0, stalls = 0;
  irbnav::hal::TimeUs t_prev_rx = t_start;
  // Paced as the firmware's loop is (board/loop_pacing.hpp): a tick every 10 ms, asleep between, the fix
  // link served at every wake-up.
  irbnav::core::LoopSchedule schedule(kTickUs);
  schedule.start(t_start);
  for (;;) {
    const irbnav::hal::TimeUs t_tick = m4::waitForTick(schedule, [] {
      g_uart0.service();
      g_fix_link.poll(g_fix_sink);
    });
    schedule.beginTick(t_tick);
    irbnav::hal::ImuSample s;
    while (g_imu.poll(s) == irbnav::hal::Status::kOk) {
      // Each sample's arrival, widened from the ring's 32-bit times, should lie between the previous one's and now.
      if (s.t_rx_us < t_prev_rx || s.t_rx_us > irbnav::hal::monotonicNow()) ++bad_times;
      t_prev_rx = s.t_rx_us;
      g_silence.onSample(s.t_rx_us);
      // Every 1,000th sample the loop stalls 20 ms, as a pathological step would: the ring (256 B) fills, the
      // handler holds the UART's byte and masks itself, and service() resumes it; no byte may be lost. The
      // tick is an overrun and the two ticks due meanwhile are skipped. A held byte is stamped when qemu
      // delivers it, so a packet that straddles the hold looks paused for up to a tick plus the stall: under
      // the parser's 34 ms packet timeout only for a stall under 24 ms (at 30 ms a packet timed out now and then).
      if (++samples % 1000 == 0) {
        ++stalls;
        const irbnav::hal::TimeUs until = irbnav::hal::monotonicNow() + 20'000;
        while (irbnav::hal::monotonicNow() < until) {
        }
      }
    }
    g_uart0.service();
    const irbnav::hal::TimeUs now = irbnav::hal::monotonicNow();
    schedule.endTick(now);
    g_silence.check(now);
    if (schedule.diagnostics().ticks % 100 == 0) g_solution.sendStatus(m4::rigStatusOf(now, statusParts(samples, schedule)));
    const std::uint32_t bytes = g_uart0.counters().rx_bytes;
    if (bytes != last_bytes) {
      last_bytes = bytes;
      t_last = now;
    }
    if ((bytes > 0 && now - t_last > kQuietUs) || (bytes == 0 && now - t_start > kNothingUs)) break;
  }
  const m4::CmsdkUartCounters& u = g_uart0.counters();
  const irbnav::drivers::gx3::MipParserCounters& f = g_imu.decoder().framing();
  std::printf("uart0: %lu bytes received, %lu times held (ring full), %lu overruns, %lu ring overruns\n",
              static_cast<unsigned long>(u.rx_bytes), static_cast<unsigned long>(u.rx_held),
              static_cast<unsigned long>(u.rx_overruns), static_cast<unsigned long>(g_stream.rxOverruns()));
  std::printf("framing: %lu packets, %lu checksum failures, %lu bytes skipped (%lu timeouts, %lu resyncs, %lu bad "
              "field lengths)\n",
              static_cast<unsigned long>(f.packets), static_cast<unsigned long>(f.checksum_failures),
              static_cast<unsigned long>(f.bytes_skipped), static_cast<unsigned long>(f.timeouts),
              static_cast<unsigned long>(f.resyncs), static_cast<unsigned long>(f.bad_field_lengths));
  const irbnav::drivers::gx3::Gx3DecodeCounters& d = g_imu.decoder().counters();
  std::printf("decoder: %lu AHRS packets, %lu IMU samples, %lu polled, %lu dropped (source ring full), %lu arrival "
              "times out of order or ahead of the clock\n",
              static_cast<unsigned long>(d.ahrs_packets), static_cast<unsigned long>(d.imu_samples),
              static_cast<unsigned long>(samples), static_cast<unsigned long>(g_imu.dropped()),
              static_cast<unsigned long>(bad_times));
  namespace fl = irbnav::drivers::fixlink;
  const fl::FixIngest& in = g_fix_link.link().ingest();
  const auto count = [&](fl::IngestVerdict v) { return static_cast<unsigned long>(in.count(v)); };
  std::printf("fix link: %lu bytes, %lu accepted, %lu bad tag, %lu replayed, %lu bad length, %lu bad version, "
              "%lu implausible, %lu malformed, %lu oversize\n",
              static_cast<unsigned long>(g_fix_link.link().frames().bytes), count(fl::IngestVerdict::kAccepted),
              count(fl::IngestVerdict::kBadTag), count(fl::IngestVerdict::kReplayed),
              count(fl::IngestVerdict::kBadLength), count(fl::IngestVerdict::kBadVersion),
              count(fl::IngestVerdict::kImplausible),
              static_cast<unsigned long>(g_fix_link.link().frames().malformed),
              static_cast<unsigned long>(g_fix_link.link().frames().oversize));
  std::printf("uart1: %lu bytes received, %lu times held, %lu overruns, %lu ring overruns; %lu fixes pushed\n",
              static_cast<unsigned long>(g_fix_link.uart().rx_bytes), static_cast<unsigned long>(g_fix_link.uart().rx_held),
              static_cast<unsigned long>(g_fix_link.uart().rx_overruns),
              static_cast<unsigned long>(g_fix_link.ringOverruns()), static_cast<unsigned long>(g_fix_sink.pushed));
  // The last status record, then everything queued leaves before the report (the handler runs on; bounded).
  const irbnav::drivers::fixlink::StatusRecord last =
      m4::rigStatusOf(irbnav::hal::monotonicNow(), statusParts(samples, schedule));
  const bool last_sent = g_solution.sendStatus(last);
  for (const irbnav::hal::TimeUs until = irbnav::hal::monotonicNow() + 100'000;
       g_solution.pending() != 0 && irbnav::hal::monotonicNow() < until;) {
    m4::waitForInterrupt();
  }
  const m4::CmsdkUartTxCounters& tx = g_solution.uart();
  std::printf("uart2: %lu records queued (%lu solutions), %lu dropped, %lu bytes sent, %lu pending\n",
              static_cast<unsigned long>(tx.messages_queued), static_cast<unsigned long>(g_solution.sent()),
              static_cast<unsigned long>(tx.messages_dropped), static_cast<unsigned long>(tx.bytes_sent),
              static_cast<unsigned long>(g_solution.pending()));
  // The line fix_frames.py --check-solutions prints from the last status record it decodes, for uart_bench.sh.
  std::printf("status: %lu samples, %lu uart0 bytes, %lu lost, %lu fixes accepted, %lu refused, %lu applied, "
              "%lu ticks, %lu overruns, %lu skipped, %lu imu silences, %lu ms the longest, %lu bad tag, %lu replayed, "
              "%lu bad length, %lu bad format, %lu implausible, %lu out of bounds, %lu rate limited, %lu fix frames "
              "dropped\n",
              static_cast<unsigned long>(last.samples), static_cast<unsigned long>(last.uart_rx_bytes),
              static_cast<unsigned long>(last.uart_rx_lost), static_cast<unsigned long>(last.fixes_accepted),
              static_cast<unsigned long>(last.fixes_refused), static_cast<unsigned long>(last.fixes_applied),
              static_cast<unsigned long>(last.ticks), static_cast<unsigned long>(last.overruns),
              static_cast<unsigned long>(last.skipped_ticks), static_cast<unsigned long>(last.imu_silences),
              static_cast<unsigned long>(last.longest_silence_ms), static_cast<unsigned long>(last.refused_bad_tag),
              static_cast<unsigned long>(last.refused_replayed), static_cast<unsigned long>(last.refused_bad_length),
              static_cast<unsigned long>(last.refused_bad_format), static_cast<unsigned long>(last.refused_implausible),
              static_cast<unsigned long>(last.refused_out_of_bounds),
              static_cast<unsigned long>(last.refused_rate_limited), static_cast<unsigned long>(last.fix_frames_dropped));
  const irbnav::core::LoopScheduleDiagnostics& ld = schedule.diagnostics();
  std::printf("loop: %lu ticks of 10 ms, %lu stalls of 20 ms, %lu overruns, %lu ticks skipped, worst lateness %lu us, "
              "worst work %lu us\n",
              static_cast<unsigned long>(ld.ticks), static_cast<unsigned long>(stalls),
              static_cast<unsigned long>(ld.overruns), static_cast<unsigned long>(ld.skipped_ticks),
              static_cast<unsigned long>(ld.worst_lateness_us), static_cast<unsigned long>(ld.worst_work_us));
  int failed = 0;
  // uart_bench.sh unplugs UART0 for 2 s halfway: a silence detected and recovered from, about 2 s long (the
  // pipe's backlog may shorten it a little); the stream's end is one more, not recovered.
  const irbnav::core::SilenceCounters& sc = g_silence.counters();
  failed += sc.recoveries < 1 || sc.silences != sc.recoveries + 1 || sc.longest_us < 1'500'000 ? 1 : 0;
  // Every accepted fix's record queued and sent whole (the 256-byte queue holds two; the bench's fixes come
  // at most one a tick's wake-up, far slower than the line drains them).
  failed += g_solution.sent() != g_fix_sink.pushed || tx.messages_dropped != 0 || !last_sent ||
                    g_solution.pending() != 0
                ? 1
                : 0;
  // Every stall overran its tick and skipped the two due meanwhile (a loaded host may add more, never fewer).
  failed += stalls == 0 || ld.overruns < stalls || ld.skipped_ticks < 2u * stalls ? 1 : 0;
  failed += g_fix_sink.pushed != in.count(fl::IngestVerdict::kAccepted) ? 1 : 0;
  failed += g_fix_link.uart().rx_overruns != 0 || g_fix_link.ringOverruns() != 0 ? 1 : 0;
  failed += u.rx_bytes == 0 ? 1 : 0;
  failed += u.rx_overruns != 0 || g_stream.rxOverruns() != 0 ? 1 : 0;
  failed += f.packets == 0 ? 1 : 0;
  // Reported, not required: on a loaded host qemu's SysTick puts some stamps out of order (docs/firmware.md,
  // "The clock inside an interrupt").
  failed += u.rx_held == 0 ? 1 : 0;  // the stalls must have filled the ring: the flow control was exercised
  std::printf("uart bench: %d failed\n", failed);
  return failed;
}
