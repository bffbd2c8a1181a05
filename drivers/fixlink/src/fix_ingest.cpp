// The fix link's admission policy (fix_ingest.hpp).
#include "irbnav/drivers/fixlink/fix_ingest.hpp"

namespace irbnav::drivers::fixlink {

namespace {

constexpr std::uint64_t kWindow = 64;
constexpr std::int64_t kMicro = 1'000'000;

IngestVerdict fromDatagram(DatagramVerdict v) {
  switch (v) {
    case DatagramVerdict::kOk: return IngestVerdict::kAccepted;
    case DatagramVerdict::kBadLength: return IngestVerdict::kBadLength;
    case DatagramVerdict::kBadMagic: return IngestVerdict::kBadMagic;
    case DatagramVerdict::kBadVersion: return IngestVerdict::kBadVersion;
    case DatagramVerdict::kBadFlags: return IngestVerdict::kBadFlags;
    case DatagramVerdict::kBadTag: return IngestVerdict::kBadTag;
    case DatagramVerdict::kBadValue: return IngestVerdict::kBadValue;
  }
  return IngestVerdict::kBadValue;
}

}  // namespace

const char* ingestVerdictName(IngestVerdict v) {
  switch (v) {
    case IngestVerdict::kAccepted: return "accepted";
    case IngestVerdict::kBadLength: return "bad-length";
    case IngestVerdict::kBadMagic: return "bad-magic";
    case IngestVerdict::kBadVersion: return "bad-version";
    case IngestVerdict::kBadFlags: return "bad-flags";
    case IngestVerdict::kBadTag: return "bad-tag";
    case IngestVerdict::kBadValue: return "bad-value";
    case IngestVerdict::kReplayed: return "replayed";
    case IngestVerdict::kBeforeWindow: return "before-window";
    case IngestVerdict::kCaptureOutOfBounds: return "capture-out-of-bounds";
    case IngestVerdict::kRateLimited: return "rate-limited";
    case IngestVerdict::kImplausible: return "implausible";
    case IngestVerdict::kCount: break;
  }
  return "unknown";
}

FixIngest::FixIngest(const hal::MessageAuthenticator& auth, const FixIngestConfig& config)
    : auth_(auth), config_(config), estimator_(config.estimator), tokens_micro_(config.burst * kMicro) {}

hal::DurationUs FixIngest::clockOffset() const {
  return config_.clock == SenderClock::kFixed ? config_.clock_offset_us : estimator_.offset();
}

IngestVerdict FixIngest::tally(IngestVerdict v) {
  ++counts_[static_cast<std::size_t>(v)];
  return v;
}

IngestVerdict FixIngest::checkWindow(std::uint64_t sequence) const {
  if (!any_ || sequence > highest_) return IngestVerdict::kAccepted;
  const std::uint64_t back = highest_ - sequence;
  if (back >= kWindow) return IngestVerdict::kBeforeWindow;
  return (seen_ >> back) & 1u ? IngestVerdict::kReplayed : IngestVerdict::kAccepted;
}

void FixIngest::advanceWindow(std::uint64_t sequence) {
  if (!any_) {
    any_ = true;
    highest_ = sequence;
    seen_ = 1;
    return;
  }
  if (sequence > highest_) {
    const std::uint64_t shift = sequence - highest_;
    seen_ = shift >= kWindow ? 1u : (seen_ << shift) | 1u;
    highest_ = sequence;
    return;
  }
  seen_ |= std::uint64_t{1} << (highest_ - sequence);
}

bool FixIngest::takeToken(hal::TimeUs t_rx_us) {
  const std::int64_t cap = config_.burst * kMicro;
  if (last_refill_us_ != hal::kTimeUnknownUs && t_rx_us > last_refill_us_) {
    const std::int64_t dt = t_rx_us - last_refill_us_;
    // dt × rate µ-tokens per µs = dt × rate tokens × 1e-6 × 1e6; capped before it can overflow.
    const std::int64_t gain = dt > cap ? cap : dt * config_.rate_hz;
    tokens_micro_ = tokens_micro_ + gain > cap ? cap : tokens_micro_ + gain;
  }
  if (last_refill_us_ == hal::kTimeUnknownUs || t_rx_us > last_refill_us_) last_refill_us_ = t_rx_us;
  if (tokens_micro_ < kMicro) return false;
  tokens_micro_ -= kMicro;
  return true;
}

IngestVerdict FixIngest::onDatagram(std::span<const std::uint8_t> bytes, hal::TimeUs t_rx_us, hal::AbsoluteFix& out) {
  ++received_;
  FixDatagram d;
  const DatagramVerdict dv = decodeFixDatagram(bytes, auth_, d);
  if (dv != DatagramVerdict::kOk) return tally(fromDatagram(dv));
  const IngestVerdict w = checkWindow(d.sequence);
  if (w != IngestVerdict::kAccepted) return tally(w);
  // An authenticated but absurd time (|t| ≥ 2^62 µs, 146,000 years) is out of bounds before any sum can
  // overflow (the configured offset is below 2^62 too: fix_ingest.hpp; so is every bound the estimate takes).
  constexpr hal::TimeUs kLimit = hal::TimeUs{1} << 62;
  const auto in_range = [](hal::TimeUs t) { return t > -kLimit && t < kLimit; };
  const bool sane = in_range(d.t_capture_us) && in_range(d.t_send_us) && in_range(t_rx_us) &&
                    in_range(t_rx_us - d.t_send_us);
  if (sane && config_.clock == SenderClock::kEstimate) estimator_.observe(d.t_send_us, t_rx_us);
  const hal::TimeUs t_meas = sane ? d.t_capture_us + clockOffset() : hal::kTimeUnknownUs;
  if (!sane || t_meas < t_rx_us - config_.max_age_us || t_meas > t_rx_us + config_.max_ahead_us) {
    return tally(IngestVerdict::kCaptureOutOfBounds);
  }
  hal::AbsoluteFix f{};
  f.t_meas_us = t_meas;
  f.t_rx_us = t_rx_us;
  f.p_n_m = d.p_n_m;
  f.has_attitude = d.has_attitude;
  for (std::size_t i = 0; i < 4; ++i) f.q_nb[i] = static_cast<double>(d.q_nb[i]);
  f.sigma_pos_m = static_cast<double>(d.sigma_pos_m);
  f.sigma_att_rad = f.has_attitude ? static_cast<double>(d.sigma_att_rad) : 0.0;
  f.sequence = static_cast<std::uint32_t>(d.sequence);  // the low word: the queue's duplicate check is by time
  // The one plausibility check of every fix door, on the values as the rig will use them.
  if (hal::checkFix(f, config_.limits) != hal::FixCheck::kPlausible) return tally(IngestVerdict::kImplausible);
  if (!takeToken(t_rx_us)) return tally(IngestVerdict::kRateLimited);
  advanceWindow(d.sequence);
  out = f;
  return tally(IngestVerdict::kAccepted);
}

}  // namespace irbnav::drivers::fixlink
