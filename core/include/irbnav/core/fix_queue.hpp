#pragma once
/// @file
/// FixQueue: the bounded, latency-tagged queue of IRB fixes between their producer (a network thread on
/// the rig, an ISR on a microcontroller, a file in replay) and the navigator's loop.
///
/// Single producer, single consumer, lock-free (one atomic index per side, acquire/release), fixed capacity
/// chosen at compile time. push() validates every fix and counts each rejection class; accepted fixes keep
/// their order of arrival. Times: t_meas_us = capture, t_rx_us = arrival (hal/absolute_fix.hpp).
/// Validation (docs/navigator.md, "Fix validation"), in this order:
///  - hal::checkFix (hal/plausibility.hpp, the one plausibility check of every fix door): a NaN or infinite
///    field in use → kNonFinite; a time beyond ±2^52 µs → kTimeOutOfRange; a position outside the working
///    area → kOutsideArea; a σ given outside its interval → kSigmaOutOfRange; | |q| - 1 | >
///    hal::kQuatNormTolerance → kBadQuaternion (a smaller error is renormalised, counted);
///  - capture after arrival → kCaptureAfterArrival;
///  - latency (arrival - capture) beyond the history horizon → kTooOld (never clamped);
///  - the capture time of one of the last accepted fixes → kDuplicate;
///  - no room → kQueueFull.
/// Never allocates, never blocks, never throws.

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "irbnav/core/fixed_storage.hpp"
#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/plausibility.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::core {

enum class FixVerdict : std::uint8_t {
  kAccepted = 0,
  kNonFinite,
  kBadQuaternion,
  kCaptureAfterArrival,
  kTooOld,
  kDuplicate,
  kQueueFull,
  kTimeOutOfRange,
  kOutsideArea,
  kSigmaOutOfRange,
  kCount,  ///< Number of verdicts (array size).
};

const char* fixVerdictName(FixVerdict v);

class FixQueueBase {
 public:
  /// horizon_us: the longest latency the navigator's history can absorb (its owner sets it from the history's
  /// length: tools::ReplayConfig::horizon_us on the host, the rig's kMaxLatencyS in the firmware).
  void setHorizon(hal::DurationUs horizon_us) { horizon_us_ = horizon_us; }
  /// The working area and the σ intervals (hal::FixLimits' defaults until set).
  void setLimits(const hal::FixLimits& limits) { limits_ = limits; }
  const hal::FixLimits& limits() const { return limits_; }

  /// Producer side.
  FixVerdict push(const hal::AbsoluteFix& fix);
  /// Consumer side: the oldest accepted fix, without removing it. False when empty.
  bool peek(hal::AbsoluteFix& out) const;
  /// Consumer side: removes the oldest fix. False when empty.
  bool pop(hal::AbsoluteFix& out);

  std::size_t size() const;
  std::size_t capacity() const { return slots_ - 1; }
  /// Count of fixes that received `v` (kAccepted included). Readable from either side.
  std::uint32_t count(FixVerdict v) const { return counts_[static_cast<std::size_t>(v)].load(std::memory_order_relaxed); }
  std::uint32_t renormalised() const { return renormalised_.load(std::memory_order_relaxed); }
  std::uint32_t rejected() const;

 protected:
  FixQueueBase(hal::AbsoluteFix* slots, std::size_t n_slots, hal::TimeUs* recent, std::size_t n_recent)
      : slots_storage_(slots), slots_(n_slots), recent_(recent), n_recent_(n_recent) {}
  ~FixQueueBase() = default;
  FixQueueBase(const FixQueueBase&) = delete;
  FixQueueBase& operator=(const FixQueueBase&) = delete;

 private:
  FixVerdict validate(hal::AbsoluteFix& fix);
  void tally(FixVerdict v) { counts_[static_cast<std::size_t>(v)].fetch_add(1, std::memory_order_relaxed); }

  hal::AbsoluteFix* slots_storage_;
  std::size_t slots_;  // capacity + 1 (one slot stays empty to tell full from empty)
  hal::TimeUs* recent_;  // producer-only: capture times of the last accepted fixes
  std::size_t n_recent_;
  std::size_t recent_next_ = 0;
  std::size_t recent_count_ = 0;
  hal::DurationUs horizon_us_ = 10 * hal::kUsPerS;
  hal::FixLimits limits_{};
  std::atomic<std::size_t> head_{0};  // next slot to write; written by the producer only
  std::atomic<std::size_t> tail_{0};  // next slot to read; written by the consumer only
  std::array<std::atomic<std::uint32_t>, static_cast<std::size_t>(FixVerdict::kCount)> counts_{};
  std::atomic<std::uint32_t> renormalised_{0};
};

namespace detail {
template <std::size_t N>
struct FixQueueStorage {
  std::array<hal::AbsoluteFix, N + 1> slots{};
  std::array<hal::TimeUs, N> recent{};
};
}  // namespace detail

template <std::size_t N>
class FixQueue final : private detail::FixQueueStorage<N>, public FixQueueBase {
  static_assert(N >= 1, "a fix queue needs room for one fix");

 public:
  FixQueue() : detail::FixQueueStorage<N>(), FixQueueBase(this->slots.data(), N + 1, this->recent.data(), N) {}
  static constexpr std::size_t kBytes = sizeof(detail::FixQueueStorage<N>);
};

}  // namespace irbnav::core
