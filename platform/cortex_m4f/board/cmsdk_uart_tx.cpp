// The CMSDK APB UART's transmitter by interrupt (cmsdk_uart_tx.hpp; registers in docs/firmware.md, "UARTs"):
// DATA 0x00, STATE 0x04 (bit 0 TX buffer full), CTRL 0x08 (bit 0 TX enable, bit 2 TX interrupt enable),
// INTCLEAR 0x0C (bit 0 TX), BAUDDIV 0x10. NVIC: ISER0 0xE000E100, ISPR0 0xE000E200 (ARMv7-M ARM B3.4).
#include "cmsdk_uart_tx.hpp"

#include <atomic>

namespace irbnav::platform::cortex_m4f {

namespace {
constexpr std::uintptr_t kData = 0x00, kState = 0x04, kCtrl = 0x08, kIntClear = 0x0C, kBaudDiv = 0x10;
constexpr std::uint32_t kTxFull = 1u << 0;
constexpr std::uint32_t kTxEnable = 1u << 0, kTxInterrupt = 1u << 2;
constexpr std::uint32_t kIntTx = 1u << 0;
volatile std::uint32_t* const kNvicIser0 = reinterpret_cast<volatile std::uint32_t*>(0xE000E100u);
volatile std::uint32_t* const kNvicIspr0 = reinterpret_cast<volatile std::uint32_t*>(0xE000E200u);
}  // namespace

void CmsdkUartTx::start(std::uint32_t baud_div) {
  reg(kBaudDiv) = baud_div < 16u ? 16u : baud_div;
  reg(kCtrl) = reg(kCtrl) | kTxEnable | kTxInterrupt;
  *kNvicIser0 = 1u << irq_;
}

bool CmsdkUartTx::send(std::span<const std::uint8_t> bytes) {
  const std::uint32_t head = head_;
  const std::uint32_t room = static_cast<std::uint32_t>(kQueueBytes) - (head - tail_);
  if (bytes.size() > room) {
    ++counters_.messages_dropped;
    counters_.bytes_dropped += static_cast<std::uint32_t>(bytes.size());
    return false;
  }
  for (std::size_t i = 0; i < bytes.size(); ++i) queue_[(head + i) & (kQueueBytes - 1)] = bytes[i];
  std::atomic_signal_fence(std::memory_order_release);  // the bytes before the index that publishes them
  head_ = head + static_cast<std::uint32_t>(bytes.size());
  ++counters_.messages_queued;
  // The handler starts the transmission (or finds the holding register busy and waits for its interrupt).
  *kNvicIspr0 = 1u << irq_;
  return true;
}

void CmsdkUartTx::onTxInterrupt() {
  reg(kIntClear) = kIntTx;
  std::uint32_t tail = tail_;
  const std::uint32_t head = head_;
  std::atomic_signal_fence(std::memory_order_acquire);
  while (tail != head && (reg(kState) & kTxFull) == 0u) {
    reg(kData) = queue_[tail & (kQueueBytes - 1)];
    ++tail;
    ++counters_.bytes_sent;
  }
  std::atomic_signal_fence(std::memory_order_release);  // the bytes read before the room is handed back
  tail_ = tail;
}

}  // namespace irbnav::platform::cortex_m4f
