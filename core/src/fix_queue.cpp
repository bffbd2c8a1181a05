#include "irbnav/core/fix_queue.hpp"

#include <cmath>

namespace irbnav::core {

const char* fixVerdictName(FixVerdict v) {
  switch (v) {
    case FixVerdict::kAccepted: return "accepted";
    case FixVerdict::kNonFinite: return "non-finite";
    case FixVerdict::kBadQuaternion: return "bad-quaternion";
    case FixVerdict::kCaptureAfterArrival: return "capture-after-arrival";
    case FixVerdict::kTooOld: return "too-old";
    case FixVerdict::kDuplicate: return "duplicate";
    case FixVerdict::kQueueFull: return "queue-full";
    case FixVerdict::kTimeOutOfRange: return "time-out-of-range";
    case FixVerdict::kOutsideArea: return "outside-area";
    case FixVerdict::kSigmaOutOfRange: return "sigma-out-of-range";
    case FixVerdict::kCount: break;
  }
  return "unknown";
}

FixVerdict FixQueueBase::validate(hal::AbsoluteFix& fix) {
  switch (hal::checkFix(fix, limits_)) {
    case hal::FixCheck::kPlausible: break;
    case hal::FixCheck::kNonFinite: return FixVerdict::kNonFinite;
    case hal::FixCheck::kTimeOutOfRange: return FixVerdict::kTimeOutOfRange;
    case hal::FixCheck::kOutsideArea: return FixVerdict::kOutsideArea;
    case hal::FixCheck::kSigmaOutOfRange: return FixVerdict::kSigmaOutOfRange;
    case hal::FixCheck::kBadQuaternion:
    case hal::FixCheck::kCount: return FixVerdict::kBadQuaternion;
  }
  if (fix.has_attitude) {
    double n = 1.0;
    hal::isUnitQuaternion(fix.q_nb, &n);
    if (n != 1.0) {
      for (double& x : fix.q_nb) x /= n;
      renormalised_.fetch_add(1, std::memory_order_relaxed);
    }
  }
  // Both times are within ±2^52 µs (checkFix): the difference cannot overflow.
  if (fix.t_meas_us > fix.t_rx_us) return FixVerdict::kCaptureAfterArrival;
  if (fix.t_rx_us - fix.t_meas_us > horizon_us_) return FixVerdict::kTooOld;
  for (std::size_t i = 0; i < recent_count_; ++i) {
    if (recent_[i] == fix.t_meas_us) return FixVerdict::kDuplicate;
  }
  return FixVerdict::kAccepted;
}

FixVerdict FixQueueBase::push(const hal::AbsoluteFix& in) {
  hal::AbsoluteFix fix = in;
  FixVerdict v = validate(fix);
  if (v == FixVerdict::kAccepted) {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    const std::size_t next = (head + 1) % slots_;
    if (next == tail_.load(std::memory_order_acquire)) {
      v = FixVerdict::kQueueFull;
    } else {
      slots_storage_[head] = fix;
      head_.store(next, std::memory_order_release);
      recent_[recent_next_] = fix.t_meas_us;
      recent_next_ = (recent_next_ + 1) % n_recent_;
      if (recent_count_ < n_recent_) ++recent_count_;
    }
  }
  tally(v);
  return v;
}

bool FixQueueBase::peek(hal::AbsoluteFix& out) const {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return false;
  out = slots_storage_[tail];
  return true;
}

bool FixQueueBase::pop(hal::AbsoluteFix& out) {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return false;
  out = slots_storage_[tail];
  tail_.store((tail + 1) % slots_, std::memory_order_release);
  return true;
}

std::size_t FixQueueBase::size() const {
  const std::size_t head = head_.load(std::memory_order_acquire);
  const std::size_t tail = tail_.load(std::memory_order_acquire);
  return (head + slots_ - tail) % slots_;
}

std::uint32_t FixQueueBase::rejected() const {
  std::uint32_t n = 0;
  for (std::size_t i = 1; i < counts_.size(); ++i) n += counts_[i].load(std::memory_order_relaxed);
  return n;
}

}  // namespace irbnav::core
