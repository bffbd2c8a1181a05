#pragma once
/// @file
/// FixIngest: the fix link's admission policy (docs/formats.md, "Fix datagrams"). Every received datagram
/// gets exactly one verdict, and each verdict is counted; only kAccepted yields a hal::AbsoluteFix for the fix queue,
/// whose own validation (core/fix_queue.hpp) follows.
///
/// Checks, in order (each cheap one before the next):
///  1. the datagram's codec: length, magic, version, flags, tag, values (fix_datagram.hpp);
///  2. the replay window on the sequence number (a 64-wide sliding window as in RFC 4303 §3.4.3):
///     a sequence already seen → kReplayed; older than the window → kBeforeWindow;
///  3. the clock: an authentic, fresh datagram's send time updates the sender clock's offset estimate
///     (clock_offset_estimator.hpp; or a configured fixed offset), and its capture time, mapped to the local
///     clock, must lie within [t_rx - max_age_us, t_rx + max_ahead_us] of its arrival → kCaptureOutOfBounds
///     (times with |t| ≥ 2^62 µs too, before any sum can overflow);
///  4. the fix's plausibility (hal::checkFix against `limits`, the one check of every fix door: the working
///     area, the σ intervals, a unit quaternion) → kImplausible;
///  5. a token bucket on accepted fixes (rate_hz, burst) → kRateLimited.
/// The window advances only for an accepted fix, so a fix rejected by 3, 4 or 5 can be sent again.
/// Time: int64 µs on the caller's local clock (the rig's monotonic clock): t_rx_us is the datagram's arrival,
/// and an accepted fix's t_meas_us and t_rx_us are on that clock (the live loop maps them to the IMU's time
/// base). Never allocates, never throws, never reads a clock. Single-threaded (the receiving thread).

#include <array>
#include <cstdint>
#include <span>

#include "irbnav/drivers/fixlink/clock_offset_estimator.hpp"
#include "irbnav/drivers/fixlink/fix_datagram.hpp"
#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/message_authenticator.hpp"
#include "irbnav/hal/plausibility.hpp"
#include "irbnav/hal/time.hpp"

namespace irbnav::drivers::fixlink {

enum class IngestVerdict : std::uint8_t {
  kAccepted = 0,
  kBadLength,
  kBadMagic,
  kBadVersion,
  kBadFlags,
  kBadTag,
  kBadValue,
  kReplayed,
  kBeforeWindow,
  kCaptureOutOfBounds,
  kRateLimited,
  kImplausible,
  kCount,  ///< Number of verdicts.
};

const char* ingestVerdictName(IngestVerdict v);

enum class SenderClock : std::uint8_t {
  kEstimate,  ///< The offset is estimated from the send times (the default).
  kFixed,     ///< local = sender + clock_offset_us (a sender on the same clock: offset 0).
};

struct FixIngestConfig {
  SenderClock clock = SenderClock::kEstimate;
  hal::DurationUs clock_offset_us = 0;              ///< kFixed: local = sender + this (|offset| < 2^62).
  ClockOffsetConfig estimator{};                    ///< kEstimate.
  hal::DurationUs max_age_us = 10 * hal::kUsPerS;   ///< Oldest capture accepted, before arrival.
  hal::DurationUs max_ahead_us = 200'000;           ///< Capture at most this after arrival (clock error).
  std::int64_t rate_hz = 20;                        ///< Sustained accepted fixes per second.
  std::int64_t burst = 5;                           ///< Accepted at once after a quiet spell.
  hal::FixLimits limits{};                          ///< Plausibility (hal/plausibility.hpp).
};

class FixIngest {
 public:
  FixIngest(const hal::MessageAuthenticator& auth, const FixIngestConfig& config);

  /// One datagram, received at t_rx_us (local clock). `out` is written only for kAccepted.
  IngestVerdict onDatagram(std::span<const std::uint8_t> bytes, hal::TimeUs t_rx_us, hal::AbsoluteFix& out);

  std::uint64_t count(IngestVerdict v) const { return counts_[static_cast<std::size_t>(v)]; }
  std::uint64_t received() const { return received_; }
  std::uint64_t rejected() const { return received_ - count(IngestVerdict::kAccepted); }
  const FixIngestConfig& config() const { return config_; }
  /// The sender clock's offset in use (local = sender + offset): estimated, or the configured one.
  hal::DurationUs clockOffset() const;
  const ClockOffsetEstimator& estimator() const { return estimator_; }

 private:
  IngestVerdict checkWindow(std::uint64_t sequence) const;
  void advanceWindow(std::uint64_t sequence);
  bool takeToken(hal::TimeUs t_rx_us);
  IngestVerdict tally(IngestVerdict v);

  const hal::MessageAuthenticator& auth_;
  FixIngestConfig config_;
  ClockOffsetEstimator estimator_;
  bool any_ = false;
  std::uint64_t highest_ = 0;
  std::uint64_t seen_ = 0;  // bit i: highest_ - i accepted
  std::int64_t tokens_micro_ = 0;  // tokens × 1e6
  hal::TimeUs last_refill_us_ = hal::kTimeUnknownUs;
  std::uint64_t received_ = 0;
  std::array<std::uint64_t, static_cast<std::size_t>(IngestVerdict::kCount)> counts_{};
};

}  // namespace irbnav::drivers::fixlink
