#pragma once
/// @file
/// TimedRingBase<Record>: a fixed-capacity ring of records ordered by their `t_meas_us`, oldest first,
/// capacity-erased (the sized rings pass their storage in: SampleHistory<S, N>, AttitudeHistory<S, N>).
/// Appending to a full ring overwrites the oldest record (counted); reading never removes anything.
/// Times must increase (the caller checks). Never allocates; single-threaded.

#include <cstddef>
#include <cstdint>

#include "irbnav/hal/time.hpp"

namespace irbnav::core {

template <typename Record>
class TimedRingBase {
 public:
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }
  /// i = 0 is the oldest record. Precondition: i < size().
  const Record& at(std::size_t i) const { return storage_[(head_ + i) % capacity_]; }
  const Record& newest() const { return at(size_ - 1); }
  hal::TimeUs oldestTimeUs() const { return empty() ? hal::kTimeUnknownUs : at(0).t_meas_us; }
  hal::TimeUs newestTimeUs() const { return empty() ? hal::kTimeUnknownUs : newest().t_meas_us; }

  /// Appends (times must increase; the caller checks). Overwrites the oldest record when full.
  void push(const Record& r) { pushSlot() = r; }

  /// Appends a slot and returns it for the caller to fill in place (large records: no copy on the stack);
  /// it holds whatever was there (the evicted oldest record when full). The caller sets its t_meas_us,
  /// after the newest's, before anything else reads the ring.
  Record& pushSlot() {
    if (size_ == capacity_) {
      Record& slot = storage_[head_];
      head_ = (head_ + 1) % capacity_;
      ++overwritten_;
      return slot;
    }
    Record& slot = storage_[(head_ + size_) % capacity_];
    ++size_;
    return slot;
  }

  /// Index of the first record with t_meas_us > t (size() if none). Binary search.
  std::size_t upperBound(hal::TimeUs t) const {
    std::size_t lo = 0;
    std::size_t hi = size_;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (at(mid).t_meas_us <= t) lo = mid + 1; else hi = mid;
    }
    return lo;
  }

  /// Drops the newest records with t_meas_us ≥ t (rewinding: what was derived after t is void).
  void dropFrom(hal::TimeUs t) { size_ = t == INT64_MIN ? 0 : upperBound(t - 1); }

  std::uint64_t overwritten() const { return overwritten_; }
  void clear() { head_ = size_ = 0; }

 protected:
  TimedRingBase(Record* storage, std::size_t capacity) : storage_(storage), capacity_(capacity) {}
  ~TimedRingBase() = default;
  TimedRingBase(const TimedRingBase&) = delete;
  TimedRingBase& operator=(const TimedRingBase&) = delete;

 private:
  Record* storage_;
  std::size_t capacity_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t overwritten_ = 0;
};

}  // namespace irbnav::core
