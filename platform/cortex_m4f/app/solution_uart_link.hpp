#pragma once
// SolutionUartLink: the firmware's solution stream on UART2 (docs/firmware.md, "The solution stream on
// UART2"): each solution as the 100-byte record `irbnav run --solution-format binary` sends
// (drivers/fixlink/solution_record.hpp; docs/formats.md, "Solution stream"), COBS-framed as the fix link's
// datagrams are (docs/formats.md, "Fix frames on a serial line"): 102 bytes on the line, a receiver in step
// again at the next 0x00. Sent by interrupt through a 256-byte queue (board/cmsdk_uart_tx.hpp): two records
// fit, a record that does not is dropped whole and counted. At 115200 baud a record takes 8.9 ms on the line,
// so 10 a second use 8.9 % of it. The rig's status record (drivers/fixlink/status_record.hpp: 120 bytes, 122
// on the line) goes the same way once a second, and in the recording image every input navigated
// (drivers/fixlink/input_record.hpp). Never allocates; send() never blocks.
#include <array>
#include <cstdint>

#include "../board/cmsdk_uart.hpp"
#include "../board/cmsdk_uart_tx.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/drivers/fixlink/cobs_frame_decoder.hpp"
#include "irbnav/drivers/fixlink/input_record.hpp"
#include "irbnav/drivers/fixlink/solution_record.hpp"
#include "irbnav/drivers/fixlink/status_record.hpp"

namespace irbnav::platform::cortex_m4f {

inline constexpr std::size_t kSolutionFrameBytes = drivers::fixlink::cobsFrameBytes(drivers::fixlink::kSolutionRecordBytes);
inline constexpr std::size_t kStatusFrameBytes = drivers::fixlink::cobsFrameBytes(drivers::fixlink::kStatusRecordBytes);

/// The record of a navigator's output at the rig's time `t_mono_us` (the record's seq is the link's).
inline drivers::fixlink::SolutionRecord solutionRecordOf(const core::NavOutput<float>& out, hal::TimeUs t_mono_us,
                                                         std::uint32_t fixes_applied, std::uint32_t fixes_rejected,
                                                         bool corrected) {
  namespace fl = drivers::fixlink;
  fl::SolutionRecord r;
  r.t_mono_us = t_mono_us;
  r.t_us = out.state.t_us;
  r.status = static_cast<fl::SolutionStatus>(out.status);  // the same codes: 0 initialising ... 3 lost
  r.valid = out.position_valid;
  r.corrected = corrected;
  for (int i = 0; i < 3; ++i) {
    r.p_n_m[i] = static_cast<double>(out.state.p_n_m(i));
    r.v_n_mps[i] = out.state.v_n_mps(i);
  }
  r.q_nb[0] = out.state.q_nb.w();
  r.q_nb[1] = out.state.q_nb.x();
  r.q_nb[2] = out.state.q_nb.y();
  r.q_nb[3] = out.state.q_nb.z();
  r.fix_age_s = out.fix_age_us >= 0 ? static_cast<float>(out.fix_age_us) * 1e-6f : -1.0f;
  r.fixes_applied = fixes_applied;
  r.fixes_rejected = fixes_rejected;
  r.r95_m = out.r95_m;
  return r;
}
static_assert(static_cast<int>(core::NavStatus::kLost) == static_cast<int>(drivers::fixlink::SolutionStatus::kLost));

class SolutionUartLink {
 public:
  SolutionUartLink() : uart_(kUart2Base, kUart2TxIrq) {}

  void start(std::uint32_t baud_div) { uart_.start(baud_div); }
  void onTxInterrupt() { uart_.onTxInterrupt(); }

  /// Sends `r` with the link's next sequence number; false when the queue had no room (counted, the
  /// sequence number is spent: the listener sees the gap).
  bool send(drivers::fixlink::SolutionRecord r) {
    r.seq = seq_++;
    return sendFramed<drivers::fixlink::kSolutionRecordBytes>(r, drivers::fixlink::encodeSolutionRecord,
                                                              solutions_dropped_);
  }
  /// Sends a status record (its two drop counts filled in here); false when the queue had no room (counted).
  bool sendStatus(drivers::fixlink::StatusRecord r) {
    r.solutions_dropped = solutions_dropped_;
    r.statuses_dropped = statuses_dropped_;
    return sendFramed<drivers::fixlink::kStatusRecordBytes>(r, drivers::fixlink::encodeStatusRecord,
                                                            statuses_dropped_);
  }

  /// The recording image's input records (drivers/fixlink/input_record.hpp): a sample navigated, a fix
  /// queued; false when the queue had no room (counted in the UART's dropped messages).
  bool sendInput(const hal::ImuSample& s) {
    return sendFramed<drivers::fixlink::kImuRecordBytes>(s, drivers::fixlink::encodeImuRecord, inputs_dropped_);
  }
  bool sendInput(const hal::AbsoluteFix& f) {
    return sendFramed<drivers::fixlink::kFixRecordBytes>(f, drivers::fixlink::encodeFixRecord, inputs_dropped_);
  }
  std::uint32_t inputsDropped() const { return inputs_dropped_; }

  const CmsdkUartTxCounters& uart() const { return uart_.counters(); }
  std::uint64_t sent() const { return seq_; }  ///< Solution records numbered (sent or dropped).
  std::size_t pending() const { return uart_.pending(); }  ///< Bytes queued, not yet on the line.

 private:
  /// The record encoded, COBS-framed and queued whole; a record that finds no room counts in `dropped`.
  template <std::size_t kBytes, typename Record, typename Encode>
  bool sendFramed(const Record& r, Encode encode, std::uint32_t& dropped) {
    std::array<std::uint8_t, kBytes> record{};
    encode(r, record);
    std::array<std::uint8_t, drivers::fixlink::cobsFrameBytes(kBytes)> frame{};
    const std::size_t n = drivers::fixlink::encodeCobsFrame(record, frame);
    if (uart_.send({frame.data(), n})) return true;
    ++dropped;
    return false;
  }

  CmsdkUartTx uart_;
  std::uint64_t seq_ = 0;
  std::uint32_t solutions_dropped_ = 0;
  std::uint32_t inputs_dropped_ = 0;
  std::uint32_t statuses_dropped_ = 0;
};

}  // namespace irbnav::platform::cortex_m4f
