// The CMSDK APB UART (docs/firmware.md, "UARTs"): DATA 0x00, STATE 0x04 (bit 0 TX full, 1 RX full, 2 TX
// overrun, 3 RX overrun; the overruns cleared by writing 1), CTRL 0x08 (bit 0 TX enable, 1 RX enable, 2 TX
// interrupt, 3 RX interrupt), INTSTATUS/INTCLEAR 0x0C (bit 1 RX), BAUDDIV 0x10. NVIC: ISER0 0xE000E100,
// ISPR0 0xE000E200 (ARMv7-M ARM B3.4).
#include "cmsdk_uart.hpp"

#include "irbnav/hal/clock.hpp"

namespace irbnav::platform::cortex_m4f {

namespace {
constexpr std::uintptr_t kData = 0x00, kState = 0x04, kCtrl = 0x08, kIntClear = 0x0C, kBaudDiv = 0x10;
constexpr std::uint32_t kTxFull = 1u << 0, kRxFull = 1u << 1, kRxOverrun = 1u << 3;
constexpr std::uint32_t kTxEnable = 1u << 0, kRxEnable = 1u << 1, kRxInterrupt = 1u << 3;
constexpr std::uint32_t kIntRx = 1u << 1;
constexpr std::uint32_t kTxPolls = 100'000;  // about 4 ms at 25 MHz: 40 byte times at 115200 baud
volatile std::uint32_t* const kNvicIser0 = reinterpret_cast<volatile std::uint32_t*>(0xE000E100u);
volatile std::uint32_t* const kNvicIspr0 = reinterpret_cast<volatile std::uint32_t*>(0xE000E200u);
}  // namespace

void CmsdkUart::start(std::uint32_t baud_div) {
  reg(kBaudDiv) = baud_div < 16u ? 16u : baud_div;
  reg(kCtrl) = kTxEnable | kRxEnable | kRxInterrupt;
  rx_masked_ = false;
  *kNvicIser0 = 1u << irq_;
}

void CmsdkUart::onRxInterrupt() {
  // The interrupt status is set when a byte arrives: cleared first, so a byte arriving while this drains
  // raises it again rather than being cleared with the ones read.
  reg(kIntClear) = kIntRx;
  while ((reg(kState) & kRxFull) != 0u) {
    if (!stream_.rxHasRoom()) {
      // Leave the byte in the UART and mask the interrupt: no new status can be set while it is there.
      reg(kCtrl) = reg(kCtrl) & ~kRxInterrupt;
      rx_masked_ = true;
      ++counters_.rx_held;
      return;
    }
    const auto byte = static_cast<std::uint8_t>(reg(kData));
    stream_.onRxByte(byte, hal::monotonicNow());
    ++counters_.rx_bytes;
  }
}

void CmsdkUart::service() {
  if ((reg(kState) & kRxOverrun) != 0u) {
    reg(kState) = kRxOverrun;
    ++counters_.rx_overruns;
  }
  if (rx_masked_ && stream_.rxHasRoom()) {
    rx_masked_ = false;
    reg(kCtrl) = reg(kCtrl) | kRxInterrupt;
    // The held byte set no status (it arrived before): pend the interrupt by hand so the handler takes it.
    if ((reg(kState) & kRxFull) != 0u) *kNvicIspr0 = 1u << irq_;
  }
}

bool CmsdkUart::write(std::span<const std::uint8_t> bytes) {
  for (const std::uint8_t b : bytes) {
    std::uint32_t polls = 0;
    while ((reg(kState) & kTxFull) != 0u && polls < kTxPolls) ++polls;
    if (polls == kTxPolls) {
      ++counters_.tx_timeouts;
      return false;
    }
    reg(kData) = b;
    ++counters_.tx_bytes;
  }
  return true;
}

}  // namespace irbnav::platform::cortex_m4f
