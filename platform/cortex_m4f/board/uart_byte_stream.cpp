#include "uart_byte_stream.hpp"

namespace irbnav::platform::cortex_m4f {

void UartByteStream::onRxByte(std::uint8_t byte, hal::TimeUs t_rx_us) {
  const std::size_t head = ring_.head;
  const std::size_t next = (head + 1) % UartRxRing::kCapacity;
  if (next == ring_.tail) {
    ++ring_.overruns;
    return;
  }
  ring_.bytes[head] = byte;
  ring_.t_rx_us[head] = t_rx_us;
  ring_.head = next;
}

hal::ReadResult UartByteStream::read(std::span<std::uint8_t> dst, hal::DurationUs /*timeout_us*/) {
  hal::ReadResult r;
  std::size_t tail = ring_.tail;
  if (tail == ring_.head) {
    r.status = hal::Status::kTimeout;
    return r;
  }
  r.t_rx_us = ring_.t_rx_us[tail];
  while (r.count < dst.size() && tail != ring_.head) {
    dst[r.count++] = ring_.bytes[tail];
    tail = (tail + 1) % UartRxRing::kCapacity;
  }
  ring_.tail = tail;
  return r;
}

hal::Status UartByteStream::write(std::span<const std::uint8_t> src) {
  tx_dropped_ += static_cast<std::uint32_t>(src.size());
  return hal::Status::kOk;
}

}  // namespace irbnav::platform::cortex_m4f
