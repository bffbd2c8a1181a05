#pragma once
/// @file
/// CmsdkUartTx: a CMSDK APB UART's transmitter by interrupt, with a bounded queue (docs/firmware.md,
/// "UARTs"). send() queues a whole message or none of it (a message that does not fit is dropped and
/// counted: a late solution is worth less than the next one) and pends the UART's TX interrupt; the handler
/// writes queued bytes while the one-byte holding register has room, and the UART's TX interrupt (raised as
/// each byte leaves the holding register) brings it back for the next. One producer (the main loop), one
/// consumer (the handler): the indices are free-running 32-bit counts, each written by one side only,
/// handed over behind signal fences. Never allocates; neither side blocks.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace irbnav::platform::cortex_m4f {

struct CmsdkUartTxCounters {
  std::uint32_t bytes_sent = 0;        ///< Bytes written to the UART.
  std::uint32_t messages_queued = 0;
  std::uint32_t messages_dropped = 0;  ///< send() found too little room: the whole message dropped.
  std::uint32_t bytes_dropped = 0;
};

class CmsdkUartTx {
 public:
  static constexpr std::size_t kQueueBytes = 256;  ///< A power of two.
  /// `base`: the UART's register block (kUart2Base ...); `tx_irq`: its TX interrupt number (kUart2TxIrq ...).
  CmsdkUartTx(std::uintptr_t base, std::uint32_t tx_irq) : base_(base), irq_(tx_irq) {}

  /// Enables the transmitter and its interrupt, in the UART and in the NVIC. `baud_div` = core clock / baud.
  void start(std::uint32_t baud_div);
  /// Queues all of `bytes` and starts the transmission, or queues nothing (returns false, counted).
  bool send(std::span<const std::uint8_t> bytes);
  /// The TX interrupt handler's body.
  void onTxInterrupt();
  /// Bytes queued and not yet written to the UART.
  std::size_t pending() const { return static_cast<std::size_t>(head_ - tail_); }

  const CmsdkUartTxCounters& counters() const { return counters_; }

 private:
  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }

  std::uintptr_t base_;
  std::uint32_t irq_;
  std::array<std::uint8_t, kQueueBytes> queue_{};
  volatile std::uint32_t head_ = 0;  ///< Written by send() only.
  volatile std::uint32_t tail_ = 0;  ///< Written by the handler only.
  CmsdkUartTxCounters counters_{};
  static_assert((kQueueBytes & (kQueueBytes - 1)) == 0, "the queue's size must be a power of two");
};

inline constexpr std::uint32_t kUart2TxIrq = 5;

}  // namespace irbnav::platform::cortex_m4f
