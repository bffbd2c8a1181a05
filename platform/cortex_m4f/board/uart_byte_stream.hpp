#pragma once
/// @file
/// UartByteStream: hal::ByteStream for one of the board's UARTs (cmsdk_uart.hpp drives the hardware,
/// docs/firmware.md): the receive side is a fixed ring (UartRxRing<N>) filled by onRxByte(), which the UART's RX
/// interrupt calls with the arrival time of each byte; the transmit side counts bytes and drops them. Never
/// blocks (timeouts are ignored: read returns what is buffered), never allocates. Single producer (ISR), single
/// consumer (main loop); bytes arriving into a full ring are counted in rxOverruns(), never silently lost.
///
/// The ring keeps each arrival time's low 32 bits (µs), 4 bytes a byte instead of 8: read() widens the first
/// byte's back to the full time nearest hal::monotonicNow(), exact while the byte is read within 2^31 µs
/// (35 minutes) of its arrival, which a loop polling every few milliseconds always is; a stamp taken in the
/// interrupt may be a little ahead of the loop's reading, and widens correctly too.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "irbnav/hal/byte_stream.hpp"

namespace irbnav::platform::cortex_m4f {

/// The ring's indices and its overrun count, shared by every capacity.
struct UartRxRingState {
  volatile std::size_t head = 0;  // written by the producer (ISR)
  volatile std::size_t tail = 0;  // written by the consumer
  std::uint32_t overruns = 0;
};

/// The receive ring of N slots (N − 1 bytes buffered), kept apart from the polymorphic stream so that it is
/// zero-initialised (.bss): an object with a vtable pointer is placed in .data, and would carry the whole ring
/// as a flash image.
template <std::size_t N>
struct UartRxRing {
  static_assert(N >= 2, "a ring holds N - 1 bytes");
  static constexpr std::size_t kCapacity = N;
  std::array<std::uint8_t, N> bytes{};
  std::array<std::uint32_t, N> t_rx_low_us{};  ///< The arrival times' low 32 bits.
  UartRxRingState state;
};

class UartByteStream final : public hal::ByteStream {
 public:
  template <std::size_t N>
  explicit UartByteStream(UartRxRing<N>& ring)
      : bytes_(ring.bytes.data()), t_rx_low_us_(ring.t_rx_low_us.data()), capacity_(N), state_(ring.state) {}

  hal::ReadResult read(std::span<std::uint8_t> dst, hal::DurationUs timeout_us) override;
  hal::Status write(std::span<const std::uint8_t> src) override;

  /// Receive-interrupt side: queues one byte with its arrival time.
  void onRxByte(std::uint8_t byte, hal::TimeUs t_rx_us);
  /// The ring can take another byte (either side may ask).
  bool rxHasRoom() const { return next(state_.head) != state_.tail; }
  std::uint32_t rxOverruns() const { return state_.overruns; }
  std::uint32_t txBytesDropped() const { return tx_dropped_; }

 private:
  std::size_t next(std::size_t i) const { return i + 1 == capacity_ ? 0 : i + 1; }

  std::uint8_t* bytes_;
  std::uint32_t* t_rx_low_us_;
  std::size_t capacity_;
  UartRxRingState& state_;
  std::uint32_t tx_dropped_ = 0;
};

}  // namespace irbnav::platform::cortex_m4f
