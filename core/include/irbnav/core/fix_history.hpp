#pragma once
/// @file
/// The applied fixes, sorted by capture time, each with what the navigator derived at it (attitude,
/// velocity and the corrections used from it on). Fixed capacity (a template parameter at the composition
/// root, capacity-erased base for the algorithms). Insertion keeps capture order, so a fix that arrives
/// out of order takes its place and everything after it is re-derived (docs/navigator.md).
/// Never allocates; single-threaded.

#include <array>
#include <cstddef>
#include <cstdint>

#include "irbnav/core/fixed_storage.hpp"
#include "irbnav/core/nav_state.hpp"
#include "irbnav/hal/absolute_fix.hpp"

namespace irbnav::core {

enum FixRecordFlags : std::uint8_t {
  kFixVelocityKnown = 1u << 0,   ///< Velocity derived (≥ 2 fixes).
  kFixBiasEstimated = 1u << 1,   ///< The 6×6 system was solved at this fix.
  kFixDriftEstimated = 1u << 2,  ///< The drift was solved from this fix and the previous one.
  kFixIllConditioned = 1u << 3,  ///< The 6×6 system was ill-conditioned: bias kept, velocity by least squares.
  kFixWindowTruncated = 1u << 4, ///< The history did not reach back to the window's first fix.
  kFixAttitudeKnown = 1u << 5,   ///< q_nb is a fix attitude or was propagated from one.
  kFixDeviceAligned = 1u << 6,   ///< device_to_n is known (DriftMode::kDevice).
};

template <typename S>
struct FixRecord {
  hal::AbsoluteFix fix{};
  NavState<S> state{};              ///< The state reset at the fix (position and attitude from it, velocity derived).
  ImuCorrections<S> corrections{};  ///< Bias and drift used from this fix on.
  std::uint8_t flags = 0;
  double condition = 0.0;           ///< Of the 6×6 system, when solved.
  /// DriftMode::kDevice: the rotation from the device's reference frame to ENU, learnt at the newest fix
  /// with an attitude (q_fix ⊗ q_dev⁻¹), so that a position-only fix takes the attitude device_to_n ⊗ q_dev.
  Quat<S> device_to_n = Quat<S>::Identity();
};

template <typename S>
class FixHistoryBase {
 public:
  std::size_t size() const { return size_; }
  std::size_t capacity() const { return capacity_; }
  bool empty() const { return size_ == 0; }
  FixRecord<S>& at(std::size_t i) { return storage_[i]; }
  const FixRecord<S>& at(std::size_t i) const { return storage_[i]; }

  /// Index a fix with this capture time would take; `*duplicate` is set if one is already there.
  std::size_t insertionIndex(hal::TimeUs t_meas_us, bool* duplicate) const {
    std::size_t i = size_;
    while (i > 0 && storage_[i - 1].fix.t_meas_us > t_meas_us) --i;
    *duplicate = i > 0 && storage_[i - 1].fix.t_meas_us == t_meas_us;
    return i;
  }

  /// Inserts at index i (shifting later records); the caller made room. Returns i.
  std::size_t insertAt(std::size_t i, const hal::AbsoluteFix& fix) {
    for (std::size_t k = size_; k > i; --k) storage_[k] = storage_[k - 1];
    storage_[i] = FixRecord<S>{};
    storage_[i].fix = fix;
    ++size_;
    return i;
  }

  /// Drops the n oldest records.
  void dropOldest(std::size_t n) {
    if (n > size_) n = size_;
    for (std::size_t k = 0; k + n < size_; ++k) storage_[k] = storage_[k + n];
    size_ -= n;
  }

 protected:
  FixHistoryBase(FixRecord<S>* storage, std::size_t capacity) : storage_(storage), capacity_(capacity) {}
  ~FixHistoryBase() = default;
  FixHistoryBase(const FixHistoryBase&) = delete;
  FixHistoryBase& operator=(const FixHistoryBase&) = delete;

 private:
  FixRecord<S>* storage_;
  std::size_t capacity_;
  std::size_t size_ = 0;
};

template <typename S, std::size_t N>
class FixHistory final : private FixedStorage<FixRecord<S>, N>, public FixHistoryBase<S> {
  static_assert(N >= 4, "the estimators need the fix and the two before it, plus one to insert");

 public:
  FixHistory() : FixedStorage<FixRecord<S>, N>(), FixHistoryBase<S>(this->storage.data(), N) {}
  static constexpr std::size_t kBytes = sizeof(FixRecord<S>) * N;
};

}  // namespace irbnav::core
