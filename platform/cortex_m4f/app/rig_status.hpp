#pragma once
// rigStatusOf(): the rig's status record (drivers/fixlink/status_record.hpp) from the counters its parts keep:
// UART0's driver and ring, the GX3-35 driver's framing, the fix link's admission, the filter, the loop's
// schedule and the filter's loop, UART0's silences. Shared by the firmware and the UART bench, so the bench checks the record
// the firmware sends. Never allocates.
#include <cstdint>

#include "../board/cmsdk_uart.hpp"
#include "irbnav/core/loop_schedule.hpp"
#include "irbnav/core/nav_loop.hpp"
#include "irbnav/core/silence_monitor.hpp"
#include "irbnav/drivers/fixlink/cobs_frame_decoder.hpp"
#include "irbnav/drivers/fixlink/fix_ingest.hpp"
#include "irbnav/drivers/fixlink/status_record.hpp"
#include "irbnav/drivers/gx3/mip_parser.hpp"

namespace irbnav::platform::cortex_m4f {

struct RigStatusParts {
  std::uint64_t samples = 0;                                ///< Samples navigated.
  const CmsdkUartCounters* uart0 = nullptr;
  std::uint32_t uart0_ring_overruns = 0;
  const drivers::gx3::MipParserCounters* framing = nullptr;
  const drivers::fixlink::FixIngest* fixes = nullptr;
  const drivers::fixlink::FrameCounters* fix_frames = nullptr;  ///< UART1's framing.
  std::uint64_t fixes_applied = 0;
  const core::LoopScheduleDiagnostics* loop = nullptr;
  std::uint64_t worst_replay_steps = 0;
  const core::SilenceCounters* silences = nullptr;          ///< UART0's: an unplug is a silence.
};

inline drivers::fixlink::StatusRecord rigStatusOf(hal::TimeUs now_us, const RigStatusParts& p) {
  drivers::fixlink::StatusRecord r;
  r.t_mono_us = now_us;
  r.samples = p.samples;
  r.uart_rx_bytes = p.uart0->rx_bytes;
  r.uart_rx_lost = p.uart0->rx_overruns + p.uart0_ring_overruns;
  r.mip_checksum_failures = p.framing->checksum_failures;
  r.mip_bytes_skipped = p.framing->bytes_skipped;
  r.fixes_accepted = p.fixes->count(drivers::fixlink::IngestVerdict::kAccepted);
  r.fixes_refused = p.fixes->rejected();
  r.fixes_applied = p.fixes_applied;
  r.ticks = p.loop->ticks;
  r.overruns = p.loop->overruns;
  r.skipped_ticks = p.loop->skipped_ticks;
  r.worst_lateness_us = p.loop->worst_lateness_us > 0 ? static_cast<std::uint64_t>(p.loop->worst_lateness_us) : 0;
  r.worst_work_us = p.loop->worst_work_us > 0 ? static_cast<std::uint64_t>(p.loop->worst_work_us) : 0;
  r.worst_replay_steps = p.worst_replay_steps;
  r.imu_silences = p.silences->silences;
  r.longest_silence_ms = static_cast<std::uint64_t>(p.silences->longest_us / 1000);
  using V = drivers::fixlink::IngestVerdict;
  const drivers::fixlink::FixIngest& f = *p.fixes;
  r.refused_bad_tag = f.count(V::kBadTag);
  r.refused_replayed = f.count(V::kReplayed) + f.count(V::kBeforeWindow);
  r.refused_bad_length = f.count(V::kBadLength);
  r.refused_bad_format = f.count(V::kBadMagic) + f.count(V::kBadVersion) + f.count(V::kBadFlags) + f.count(V::kBadValue);
  r.refused_implausible = f.count(V::kImplausible);
  r.refused_out_of_bounds = f.count(V::kCaptureOutOfBounds);
  r.refused_rate_limited = f.count(V::kRateLimited);
  r.fix_frames_dropped = p.fix_frames->malformed + p.fix_frames->oversize;
  return r;
}

}  // namespace irbnav::platform::cortex_m4f
