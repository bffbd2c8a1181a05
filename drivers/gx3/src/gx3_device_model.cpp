#include "irbnav/drivers/gx3/gx3_device_model.hpp"

#include <cstring>

#include "irbnav/drivers/gx3/mip_data_encode.hpp"

namespace irbnav::drivers::gx3 {

namespace {
constexpr FormatEntry kDefaultAhrs[] = {{kFieldScaledAccel, 10}, {kFieldScaledGyro, 10}, {kFieldInternalTimestamp, 10}};
constexpr FormatEntry kDefaultGps[] = {{kFieldGpsLlh, 4}, {kFieldGpsNedVelocity, 4}, {kFieldGpsTime, 4}, {kFieldGpsFixInfo, 4}};





template <std::size_t N>
std::size_t copyDefault(const FormatEntry (&src)[N], std::array<FormatEntry, kMaxFormatEntries>& dst) {
  for (std::size_t i = 0; i < N; ++i) dst[i] = src[i];
  return N;
}
}  // namespace

Gx3DeviceModel::Gx3DeviceModel(Gx3ModelSource& source, const Gx3ModelIdentity& identity, hal::TimeUs start_us)
    : source_(source), identity_(identity), start_us_(start_us), baud_(identity.baud) {
  defaultFormat(true);
  defaultFormat(false);
  saved_ahrs_ = ahrs_format_;
  saved_gps_ = gps_format_;
  saved_ahrs_count_ = ahrs_count_;
  saved_gps_count_ = gps_count_;
}

void Gx3DeviceModel::defaultFormat(bool ahrs) {
  if (ahrs) {
    ahrs_count_ = copyDefault(kDefaultAhrs, ahrs_format_);
  } else {
    gps_count_ = copyDefault(kDefaultGps, gps_format_);
  }
}

std::uint32_t Gx3DeviceModel::takePendingBaud() {
  const std::uint32_t b = pending_baud_;
  pending_baud_ = 0;
  return b;
}

void Gx3DeviceModel::receive(std::span<const std::uint8_t> bytes, hal::TimeUs now_us) {
  const std::uint64_t bad_before = parser_.counters().checksum_failures;
  parser_.feed(bytes, now_us, [&](const MipPacketView& p) { onPacket(p, now_us); });
  counters_.host_checksum_failures += parser_.counters().checksum_failures - bad_before;
}

void Gx3DeviceModel::onPacket(const MipPacketView& p, hal::TimeUs now_us) {
  if (faults_.ignore_commands || !isGx3CommandSet(p.descriptor_set)) return;
  MipPacketBuilder reply(p.descriptor_set);
  MipFieldIterator it(p.payload);
  MipField f;
  bool any = false;
  poll_ahrs_ = poll_gps_ = false;
  while (it.next(f)) {
    if (f.descriptor >= 0x80) continue;  // not a command
    ++counters_.commands;
    const std::uint8_t code = handle(p.descriptor_set, f, reply);
    ++(code == 0 ? counters_.acks : counters_.nacks);
    any = true;
  }
  if (any && !suppress_ack_) {
    reply.finish();
    queue(reply.packet(), false);
  }
  suppress_ack_ = false;
  // A poll's data follows its ACK as a separate packet (DCP pp. 35-36).
  const hal::TimeUs t_dev = deviceTime(now_us);
  if (poll_ahrs_) emitPolled(true, t_dev);
  if (poll_gps_) emitPolled(false, t_dev);
}

namespace {
// The first base tick at or after `from` on which a field of the format is due.
std::uint64_t nextDueTick(std::uint64_t from, const std::array<FormatEntry, kMaxFormatEntries>& f, std::size_t n) {
  std::uint64_t best = UINT64_MAX;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint64_t d = f[i].decimation;
    best = std::min(best, (from + d - 1) / d * d);
  }
  return best;
}
}  // namespace

hal::TimeUs Gx3DeviceModel::nextDataUs() const {
  hal::TimeUs next = -1;
  const hal::DurationUs ahrs_period = 1'000'000 / identity_.ahrs_base_rate_hz;
  const hal::DurationUs gps_period = 1'000'000 / identity_.gps_base_rate_hz;
  if (ahrsStreaming() && ahrs_count_ > 0) {
    next = start_us_ + static_cast<hal::TimeUs>(nextDueTick(next_ahrs_tick_, ahrs_format_, ahrs_count_)) * ahrs_period;
  }
  if (gpsStreaming() && gps_count_ > 0) {
    const hal::TimeUs g =
        start_us_ + static_cast<hal::TimeUs>(nextDueTick(next_gps_tick_, gps_format_, gps_count_)) * gps_period;
    next = next < 0 ? g : std::min(next, g);
  }
  return next;
}

void Gx3DeviceModel::advance(hal::TimeUs now_us) {
  const hal::TimeUs t_dev = deviceTime(now_us);
  if (t_dev < 0) return;
  const hal::DurationUs ahrs_period = 1'000'000 / identity_.ahrs_base_rate_hz;
  const hal::DurationUs gps_period = 1'000'000 / identity_.gps_base_rate_hz;
  const auto last_ahrs = static_cast<std::uint64_t>(t_dev / ahrs_period);
  const auto last_gps = static_cast<std::uint64_t>(t_dev / gps_period);
  const bool stalled_window = faults_.stall_at_us >= 0;
  auto stalled = [&](hal::TimeUs t) {
    return stalled_window && t >= faults_.stall_at_us && t < faults_.stall_at_us + faults_.stall_for_us;
  };
  if (!ahrsStreaming()) next_ahrs_tick_ = last_ahrs + 1;
  if (!gpsStreaming()) next_gps_tick_ = last_gps + 1;
  for (; next_ahrs_tick_ <= last_ahrs; ++next_ahrs_tick_) {
    const hal::TimeUs t = static_cast<hal::TimeUs>(next_ahrs_tick_) * ahrs_period;
    if (!stalled(t)) emitAhrs(next_ahrs_tick_, t);
  }
  for (; next_gps_tick_ <= last_gps; ++next_gps_tick_) {
    const hal::TimeUs t = static_cast<hal::TimeUs>(next_gps_tick_) * gps_period;
    if (!stalled(t)) emitGps(next_gps_tick_, t);
  }
}

void Gx3DeviceModel::stampDeviceTime(AhrsPacket& v, hal::TimeUs t_dev_us) const {
  // 16 µs ticks since power-up (or since 0x0C 0x36), modulo 2³² (docs/mip-protocol.md §6).
  v.timestamp_ticks = static_cast<std::uint32_t>(tick_offset_ + static_cast<std::uint64_t>(t_dev_us) / 16u);
  v.beaconed.status = 0;  // no PPS: the internal pseudo-PPS
  v.beaconed.seconds = static_cast<std::uint32_t>(t_dev_us / 1'000'000);
  v.beaconed.nanoseconds = static_cast<std::uint32_t>((t_dev_us % 1'000'000) * 1000);
}

void Gx3DeviceModel::emitAhrs(std::uint64_t tick, hal::TimeUs t_dev_us) {
  bool any = false;
  hal::DurationUs increment_period = 0;
  for (std::size_t i = 0; i < ahrs_count_; ++i) {
    if (tick % ahrs_format_[i].decimation == 0) {
      any = true;
      increment_period = static_cast<hal::DurationUs>(ahrs_format_[i].decimation) * 1'000'000 / identity_.ahrs_base_rate_hz;
    }
  }
  if (!any) return;
  AhrsPacket v;
  source_.ahrs(start_us_ + t_dev_us, increment_period, v);
  stampDeviceTime(v, t_dev_us);
  MipPacketBuilder b(kDataSetAhrs);
  for (std::size_t i = 0; i < ahrs_count_; ++i) {
    if (tick % ahrs_format_[i].decimation == 0) encodeAhrsField(b, ahrs_format_[i].descriptor, v);
  }
  if (b.finish()) {
    ++counters_.ahrs_packets;
    queue(b.packet(), true);
  }
}

void Gx3DeviceModel::emitGps(std::uint64_t tick, hal::TimeUs t_dev_us) {
  bool any = false, sv = false;
  for (std::size_t i = 0; i < gps_count_; ++i) {
    if (tick % gps_format_[i].decimation == 0) (gps_format_[i].descriptor == kFieldGpsSvInfo ? sv : any) = true;
  }
  if (!any && !sv) return;
  GpsPacket v;
  source_.gps(start_us_ + t_dev_us, v);
  if (any) {
    MipPacketBuilder b(kDataSetGps);
    for (std::size_t i = 0; i < gps_count_; ++i) {
      const FormatEntry& e = gps_format_[i];
      if (tick % e.decimation == 0 && e.descriptor != kFieldGpsSvInfo) encodeGpsField(b, e.descriptor, v);
    }
    if (b.finish()) {
      ++counters_.gps_packets;
      queue(b.packet(), true);
    }
  }
  if (sv) {  // SV info always arrives in its own packet (docs/mip-protocol.md §2.5)
    MipPacketBuilder b(kDataSetGps);
    encodeGpsField(b, kFieldGpsSvInfo, v);
    if (b.finish()) {
      ++counters_.gps_packets;
      queue(b.packet(), true);
    }
  }
}

void Gx3DeviceModel::emitPolled(bool ahrs, hal::TimeUs t_dev_us) {
  MipPacketBuilder b(ahrs ? kDataSetAhrs : kDataSetGps);
  const auto& entries = ahrs ? poll_ahrs_entries_ : poll_gps_entries_;
  const std::size_t n = ahrs ? poll_ahrs_count_ : poll_gps_count_;
  if (ahrs) {
    AhrsPacket v;
    source_.ahrs(start_us_ + t_dev_us, 1'000'000 / identity_.ahrs_base_rate_hz, v);
    stampDeviceTime(v, t_dev_us);
    for (std::size_t i = 0; i < n; ++i) encodeAhrsField(b, entries[i].descriptor, v);
  } else {
    GpsPacket v;
    source_.gps(start_us_ + t_dev_us, v);
    for (std::size_t i = 0; i < n; ++i) encodeGpsField(b, entries[i].descriptor, v);
  }
  if (b.finish()) queue(b.packet(), true);
}

void Gx3DeviceModel::queue(const MipPacket& p, bool data) {
  if (!p.ok()) return;
  std::array<std::uint8_t, kMipMaxPacketSize> bytes = p.data;
  if (data && faults_.corrupt_every_nth_packet != 0 &&
      (counters_.ahrs_packets + counters_.gps_packets) % faults_.corrupt_every_nth_packet == 0) {
    bytes[p.size - 1] ^= 0x01;
    ++counters_.packets_corrupted;
  }
  for (std::size_t i = 0; i < p.size; ++i) {
    ++out_index_;
    if (faults_.drop_every_nth_byte != 0 && out_index_ % faults_.drop_every_nth_byte == 0) {
      ++counters_.bytes_dropped;
      continue;
    }
    if (out_len_ == out_.size()) {
      ++counters_.output_overflow;
      continue;
    }
    out_[(out_head_ + out_len_) % out_.size()] = bytes[i];
    ++out_len_;
  }
}

std::size_t Gx3DeviceModel::takeOutput(std::span<std::uint8_t> dst) {
  const std::size_t n = std::min(dst.size(), out_len_);
  for (std::size_t i = 0; i < n; ++i) dst[i] = out_[(out_head_ + i) % out_.size()];
  out_head_ = (out_head_ + n) % out_.size();
  out_len_ -= n;
  counters_.bytes_out += n;
  return n;
}

}  // namespace irbnav::drivers::gx3
