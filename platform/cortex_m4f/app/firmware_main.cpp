// The Cortex-M4F firmware image: the board's composition root. Every object is a static instance built
// before main (no heap anywhere: the image's symbol table is checked for malloc, free, _sbrk and
// operator new after linking). The IMU source is a stub until the GX3-35 MIP driver (issue 4) decodes
// the UART stream; the loop already runs the float strapdown on whatever the source yields.
#include <array>
#include <cstdint>
#include <span>

#include "../board/systick_clock.hpp"
#include "../board/uart_byte_stream.hpp"
#include "irbnav/core/strapdown.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/hal/imu_source.hpp"

namespace {

using irbnav::hal::ImuSample;
using irbnav::hal::Status;

// Stub: no decoder yet, so no sample is ever ready; bytes from the UART are counted.
class UartImuSource final : public irbnav::hal::ImuSource {
 public:
  explicit UartImuSource(irbnav::hal::ByteStream& uart) : uart_(uart) {}
  Status poll(ImuSample&) override {
    std::array<std::uint8_t, 64> buf{};
    const irbnav::hal::ReadResult r = uart_.read(std::span<std::uint8_t>(buf), 0);
    bytes_ += static_cast<std::uint32_t>(r.count);
    return Status::kTimeout;
  }
  std::uint32_t bytes() const { return bytes_; }

 private:
  irbnav::hal::ByteStream& uart_;
  std::uint32_t bytes_ = 0;
};

irbnav::platform::cortex_m4f::UartRxRing g_uart_rx;  // .bss
irbnav::platform::cortex_m4f::UartByteStream g_uart(g_uart_rx);
UartImuSource g_imu(g_uart);
irbnav::core::Strapdown<float> g_strapdown;
volatile std::uint32_t g_steps = 0;  // visible to a debugger

}  // namespace

int main() {
  irbnav::platform::cortex_m4f::startSysTick(25'000'000u);
  irbnav::core::NavState<float> s0;
  s0.t_us = irbnav::hal::monotonicNow();
  g_strapdown.reset(s0);
  for (;;) {
    ImuSample sample;
    if (g_imu.poll(sample) == Status::kOk && g_strapdown.step(sample) == Status::kOk) g_steps = g_steps + 1;
  }
}
