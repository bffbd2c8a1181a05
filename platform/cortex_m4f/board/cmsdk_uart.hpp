#pragma once
/// @file
/// CmsdkUart: the MPS2 AN386 board's UARTs, ARM CMSDK APB UARTs (docs/firmware.md, "UARTs": registers, base
/// addresses, interrupt numbers). Receive by interrupt: the RX handler moves each byte, stamped with
/// hal::monotonicNow() on arrival, into the UartByteStream's ring. While the ring is full the handler leaves
/// the byte in the UART and masks its RX interrupt instead of losing it; the main loop's service() unmasks it
/// once the ring has room (flow control towards the emulator, which delivers the next byte only when the
/// last was read; on a real UART the byte behind it overruns, which the UART flags and service() counts).
/// Transmit polled: write() waits for the one-byte holding register, at most a bounded number of polls per
/// byte, and counts what it could not send. Never allocates; the handler never blocks.

#include <cstdint>
#include <span>

#include "uart_byte_stream.hpp"

namespace irbnav::platform::cortex_m4f {

struct CmsdkUartCounters {
  std::uint32_t rx_bytes = 0;
  std::uint32_t rx_overruns = 0;    ///< The UART's own RX overrun flag (a byte lost in the hardware).
  std::uint32_t rx_held = 0;        ///< Times the ring was full and the RX interrupt masked (no byte lost).
  std::uint32_t tx_bytes = 0;
  std::uint32_t tx_timeouts = 0;    ///< Bytes not sent: the holding register stayed full.
};

class CmsdkUart {
 public:
  /// `base`: the UART's register block (kUart0Base ...); `irq`: its RX interrupt number (kUart0RxIrq ...).
  CmsdkUart(std::uintptr_t base, std::uint32_t irq, UartByteStream& stream) : base_(base), irq_(irq), stream_(stream) {}

  /// Enables RX and TX, the RX interrupt in the UART and in the NVIC. `baud_div` = core clock / baud, ≥ 16.
  void start(std::uint32_t baud_div);
  /// The RX interrupt handler's body: every byte the UART holds into the ring, or masks itself (ring full).
  void onRxInterrupt();
  /// From the main loop: unmasks the RX interrupt once the ring has room; counts and clears RX overruns.
  void service();
  /// Polled transmit; false if a byte could not be sent within the poll bound (counted).
  bool write(std::span<const std::uint8_t> bytes);

  const CmsdkUartCounters& counters() const { return counters_; }

 private:
  volatile std::uint32_t& reg(std::uintptr_t offset) const {
    return *reinterpret_cast<volatile std::uint32_t*>(base_ + offset);
  }

  std::uintptr_t base_;
  std::uint32_t irq_;
  UartByteStream& stream_;
  CmsdkUartCounters counters_{};
  volatile bool rx_masked_ = false;
};

inline constexpr std::uintptr_t kUart0Base = 0x40004000u;
inline constexpr std::uintptr_t kUart1Base = 0x40005000u;
inline constexpr std::uintptr_t kUart2Base = 0x40006000u;
inline constexpr std::uint32_t kUart0RxIrq = 0, kUart1RxIrq = 2, kUart2RxIrq = 4;

}  // namespace irbnav::platform::cortex_m4f
