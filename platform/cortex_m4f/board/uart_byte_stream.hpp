#pragma once
/// @file
/// UartByteStream: hal::ByteStream for the board's UART (cmsdk_uart.hpp drives the hardware, docs/firmware.md):
/// the receive side is a fixed 256-byte ring (UartRxRing) filled by onRxByte(), which the UART's RX interrupt calls
/// with the arrival time of each byte; the transmit side counts bytes and drops them. Never blocks
/// (timeouts are ignored: read returns what is buffered), never allocates. Single producer (ISR), single
/// consumer (main loop); bytes arriving into a full ring are counted in rxOverruns(), never silently lost.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/hal/byte_stream.hpp"

namespace irbnav::platform::cortex_m4f {

/// The receive ring, kept apart from the polymorphic stream so that it is zero-initialised (.bss): an
/// object with a vtable pointer is placed in .data, and would carry the whole ring as a flash image.
struct UartRxRing {
  /// 256 B: about 45 ms of the GX3-35's 100 Hz stream (~5.6 kB/s), polled every loop step (10 ms).
  static constexpr std::size_t kCapacity = 256;
  std::array<std::uint8_t, kCapacity> bytes{};
  std::array<hal::TimeUs, kCapacity> t_rx_us{};
  volatile std::size_t head = 0;  // written by the producer (ISR)
  volatile std::size_t tail = 0;  // written by the consumer
  std::uint32_t overruns = 0;
};

class UartByteStream final : public hal::ByteStream {
 public:
  explicit UartByteStream(UartRxRing& ring) : ring_(ring) {}

  hal::ReadResult read(std::span<std::uint8_t> dst, hal::DurationUs timeout_us) override;
  hal::Status write(std::span<const std::uint8_t> src) override;

  /// Receive-interrupt side: queues one byte with its arrival time.
  void onRxByte(std::uint8_t byte, hal::TimeUs t_rx_us);
  /// The ring can take another byte (either side may ask).
  bool rxHasRoom() const { return (ring_.head + 1) % UartRxRing::kCapacity != ring_.tail; }

  std::uint32_t rxOverruns() const { return ring_.overruns; }
  std::uint32_t txBytesDropped() const { return tx_dropped_; }

 private:
  UartRxRing& ring_;
  std::uint32_t tx_dropped_ = 0;
};

}  // namespace irbnav::platform::cortex_m4f
