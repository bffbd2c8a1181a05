#include "uart_byte_stream.hpp"

#include <atomic>

#include "irbnav/hal/clock.hpp"

namespace irbnav::platform::cortex_m4f {

void UartByteStream::onRxByte(std::uint8_t byte, hal::TimeUs t_rx_us) {
  const std::size_t head = state_.head;
  const std::size_t n = next(head);
  if (n == state_.tail) {
    ++state_.overruns;
    return;
  }
  bytes_[head] = byte;
  t_rx_low_us_[head] = hal::timeLow32Us(t_rx_us);
  // The slot is written before the index that hands it over (a compiler barrier: one core, the ISR and the
  // loop on it, so the hardware keeps the order; volatile alone does not order the plain stores around it).
  std::atomic_signal_fence(std::memory_order_release);
  state_.head = n;
}

hal::ReadResult UartByteStream::read(std::span<std::uint8_t> dst, hal::DurationUs /*timeout_us*/) {
  hal::ReadResult r;
  std::size_t tail = state_.tail;
  const std::size_t head = state_.head;
  std::atomic_signal_fence(std::memory_order_acquire);  // the slots up to head are read after head
  if (tail == head) {
    r.status = hal::Status::kTimeout;
    return r;
  }
  r.t_rx_us = hal::widenTimeLow32Us(t_rx_low_us_[tail], hal::monotonicNow());
  while (r.count < dst.size() && tail != head) {
    dst[r.count++] = bytes_[tail];
    tail = next(tail);
  }
  std::atomic_signal_fence(std::memory_order_release);  // the slots are read before they are given back
  state_.tail = tail;
  return r;
}

hal::Status UartByteStream::write(std::span<const std::uint8_t> src) {
  tx_dropped_ += static_cast<std::uint32_t>(src.size());
  return hal::Status::kOk;
}

}  // namespace irbnav::platform::cortex_m4f
