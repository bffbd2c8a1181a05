#pragma once
// FixUartLink: the firmware's fix link on UART1 (docs/firmware.md, "The fix link on UART1"): the RX interrupt
// fills a 128-byte ring with each byte's arrival time (board/cmsdk_uart.hpp), and the main loop's poll() takes
// the bytes one at a time into the serial fix link (drivers/fixlink/serial_fix_link.hpp: COBS frames, the
// portable HMAC-SHA256, the replay window, the capture-time bound, plausibility and rate), and every accepted
// fix into the rig's fix queues. The key is compiled in (IRBNAV_M4_FIX_KEY_HEX, 32-128 hex digits).
// A frame is 98 bytes and at most 20 fixes a second are accepted: about 2 kB/s, so 128 bytes last 60 ms
// against a 10 ms loop. Never allocates; poll() never blocks.
#include <array>
#include <cstddef>
#include <cstdint>

#include "../board/cmsdk_uart.hpp"
#include "../board/uart_byte_stream.hpp"
#include "irbnav/drivers/fixlink/hmac_sha256.hpp"
#include "irbnav/drivers/fixlink/serial_fix_link.hpp"

#ifndef IRBNAV_M4_FIX_KEY_HEX
#error "IRBNAV_M4_FIX_KEY_HEX: the fix link's key, as hex digits (platform/cortex_m4f/CMakeLists.txt)"
#endif

namespace irbnav::platform::cortex_m4f {

/// The compiled-in key: hex digits to bytes at compile time (a malformed key does not compile).
struct FixKeyBytes {
  std::array<std::uint8_t, 64> bytes{};
  std::size_t size = 0;
};
constexpr int hexDigit(char c) {
  return c >= '0' && c <= '9' ? c - '0' : c >= 'a' && c <= 'f' ? c - 'a' + 10 : c >= 'A' && c <= 'F' ? c - 'A' + 10 : -1;
}
/// Not constexpr: reached while the key is parsed at compile time, it stops the compilation.
inline void theFixKeyMustBe32To128HexDigits() {}
constexpr FixKeyBytes fixKeyFromHex(const char* hex) {
  FixKeyBytes k;
  std::size_t n = 0;
  while (hex[n] != '\0') ++n;
  if (n % 2 != 0 || n < 32 || n > 128) theFixKeyMustBe32To128HexDigits();
  for (std::size_t i = 0; i < n / 2; ++i) {
    const int hi = hexDigit(hex[2 * i]), lo = hexDigit(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) theFixKeyMustBe32To128HexDigits();
    k.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  k.size = n / 2;
  return k;
}
inline constexpr FixKeyBytes kFixKey = fixKeyFromHex(IRBNAV_M4_FIX_KEY_HEX);

class FixUartLink {
 public:
  /// `ring` is kept apart (.bss): this object has vtables, and a ring inside it could land in .data.
  FixUartLink(UartRxRing<128>& ring, const drivers::fixlink::FixIngestConfig& config)
      : stream_(ring), uart_(kUart1Base, kUart1RxIrq, stream_), auth_({kFixKey.bytes.data(), kFixKey.size}),
        link_(auth_, config) {}

  void start(std::uint32_t baud_div) { uart_.start(baud_div); }
  void onRxInterrupt() { uart_.onRxInterrupt(); }

  /// Takes what UART1 has received; each accepted fix goes to `sink.pushFix(fix)`. Returns the fixes accepted.
  template <typename Sink>
  std::uint32_t poll(Sink& sink) {
    std::uint32_t accepted = 0;
    std::array<std::uint8_t, 1> b{};
    // One byte a read: each byte keeps its own arrival time, and a frame is judged at its closing byte's.
    for (hal::ReadResult r = stream_.read(b, 0); r.count == 1; r = stream_.read(b, 0)) {
      hal::AbsoluteFix fix;
      if (link_.onByte(b[0], r.t_rx_us, fix)) {
        sink.pushFix(fix);
        ++accepted;
      }
    }
    uart_.service();
    return accepted;
  }

  const drivers::fixlink::SerialFixLink& link() const { return link_; }
  const CmsdkUartCounters& uart() const { return uart_.counters(); }
  std::uint32_t ringOverruns() const { return stream_.rxOverruns(); }

 private:
  UartByteStream stream_;
  CmsdkUart uart_;
  drivers::fixlink::HmacSha256 auth_;
  drivers::fixlink::SerialFixLink link_;
};

}  // namespace irbnav::platform::cortex_m4f
