#include "irbnav/drivers/gx3/tick_unwrapper.hpp"

namespace irbnav::drivers::gx3 {

hal::TimeUs TickUnwrapper::unwrap(std::uint32_t ticks) {
  if (!started_) {
    started_ = true;
    last_ = ticks;
    total_ticks_ = 0;
    return origin_us_;
  }
  // Difference modulo 2^32, read as a signed step (two's complement, well defined in C++20).
  const auto step = static_cast<std::int32_t>(ticks - last_);
  if (step >= 0 && ticks < last_) ++wraps_;
  if (step < 0) ++backward_steps_;
  last_ = ticks;
  total_ticks_ += step;
  // Exact conversion without overflow: whole seconds, then the remainder.
  const std::int64_t tps = ticks_per_second_;
  const std::int64_t whole = total_ticks_ / tps;
  const std::int64_t rem = total_ticks_ % tps;
  return origin_us_ + whole * hal::kUsPerS + (rem * hal::kUsPerS) / tps;
}

}  // namespace irbnav::drivers::gx3
