#pragma once
/// @file
/// DurationHistogram: figures of a live run (`irbnav run`, docs/live.md "Figures"): durations binned, so an hour
/// at 1 kHz costs no memory growth, with the mean, percentiles (to the 10 µs bin) and maximum. Never allocates.
#include <array>
#include <cstdint>
#include <string>

#include <fmt/core.h>

namespace irbnav::tools {

/// Durations in 10 µs bins up to 50 ms (the last bin holds everything longer); exact mean and maximum.
class DurationHistogram {
 public:
  void add(std::int64_t us) {
    if (us < 0) us = 0;
    const std::size_t bin = static_cast<std::size_t>(us / kBinUs);
    ++bins_[bin < kBins ? bin : kBins - 1];
    ++n_;
    sum_us_ += us;
    if (us > max_us_) max_us_ = us;
  }
  std::uint64_t count() const { return n_; }
  std::int64_t maxUs() const { return max_us_; }
  double meanUs() const { return n_ == 0 ? 0.0 : static_cast<double>(sum_us_) / static_cast<double>(n_); }
  /// The upper edge of the bin holding the q-quantile (q in [0, 1]), µs.
  std::int64_t quantileUs(double q) const {
    if (n_ == 0) return 0;
    const auto need = static_cast<std::uint64_t>(q * static_cast<double>(n_) + 0.5);
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= need && seen > 0) return static_cast<std::int64_t>(i + 1) * kBinUs;
    }
    return max_us_;
  }
  /// "mean 12 µs, p50 ≤ 10 µs, p99 ≤ 40 µs, p99.9 ≤ 90 µs, max 230 µs (n 36000)"
  std::string text() const {
    return fmt::format("mean {:.0f} µs, p50 ≤ {} µs, p99 ≤ {} µs, p99.9 ≤ {} µs, max {} µs (n {})", meanUs(),
                       quantileUs(0.5), quantileUs(0.99), quantileUs(0.999), max_us_, n_);
  }

 private:
  static constexpr std::int64_t kBinUs = 10;
  static constexpr std::size_t kBins = 5000;
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t n_ = 0;
  std::int64_t sum_us_ = 0, max_us_ = 0;
};

}  // namespace irbnav::tools
