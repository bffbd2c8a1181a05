#include "irbnav/platform/replay/capture_reader.hpp"

#include <cerrno>
#include <cstring>

#include "irbnav/hal/plausibility.hpp"

namespace irbnav::platform::replay {

namespace {

std::uint64_t getLe(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(p[i]) << (8 * i);
  return v;
}

}  // namespace

CaptureFormat captureFormatOf(std::span<const std::uint8_t> prefix) {
  return prefix.size() >= sizeof kCaptureMagic && std::memcmp(prefix.data(), kCaptureMagic, sizeof kCaptureMagic) == 0
             ? CaptureFormat::kTimestamped
             : CaptureFormat::kRaw;
}

bool TimestampedCaptureReader::readExactly(std::uint8_t* dst, std::size_t n, std::size_t& got) {
  got = 0;
  while (got < n) {
    const std::size_t k = in_->read(std::span<std::uint8_t>(dst + got, n - got));
    if (k == 0) break;
    got += k;
  }
  return got == n;
}

bool TimestampedCaptureReader::open(const std::string& path, std::string& error) {
  auto in = std::make_unique<posix::InputFile>();
  if (!in->open(path, error)) return false;
  return open(std::move(in), error);
}

bool TimestampedCaptureReader::open(std::unique_ptr<posix::InputFile> in, std::string& error) {
  in_ = std::move(in);
  path_ = in_->path();
  std::uint8_t head[sizeof kCaptureMagic + 4];
  std::size_t got = 0;
  if (!readExactly(head, sizeof head, got) || std::memcmp(head, kCaptureMagic, sizeof kCaptureMagic) != 0) {
    error = !in_->error().empty() ? in_->error()
                                  : path_ + ": offset 0: not an irbnav timestamped capture (expected the magic "
                                            "\"IRBNAVC1\" and a header length)";
    return false;
  }
  const std::uint64_t h = getLe(head + sizeof kCaptureMagic, 4);
  if (h > kCaptureMaxHeaderBytes) {
    error = path_ + ": offset 8: header length " + std::to_string(h) + " (expected at most " +
            std::to_string(kCaptureMaxHeaderBytes) + ")";
    return false;
  }
  std::string text(h, '\0');
  if (!readExactly(reinterpret_cast<std::uint8_t*>(text.data()), h, got)) {
    error = path_ + ": offset 12: header cut short (expected " + std::to_string(h) + " bytes)";
    return false;
  }
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    header_.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  offset_ = sizeof head + h;
  return true;
}

std::string TimestampedCaptureReader::headerValue(const std::string& key) const {
  for (const std::string& l : header_) {
    if (l.size() > key.size() && l.compare(0, key.size(), key) == 0 && l[key.size()] == '=') {
      return l.substr(key.size() + 1);
    }
  }
  return {};
}

TimestampedCaptureReader::Next TimestampedCaptureReader::next(CaptureRecord& out, std::string& error) {
  out.bytes.clear();
  out.kind = RecordKind::kEvent;
  std::uint8_t h[kCaptureRecordHeaderSize];
  std::size_t got = 0;
  readExactly(h, sizeof h, got);
  if (!in_->error().empty()) {
    error = in_->error();
    return Next::kCorrupt;
  }
  if (got == 0) return Next::kEnd;
  const std::string where = path_ + ": offset " + std::to_string(offset_) + ": ";
  if (got < sizeof h) {
    error = where + "record header cut short (" + std::to_string(got) + " of 16 bytes): the capture was truncated";
    return Next::kTruncated;
  }
  const std::uint8_t kind = h[0];
  if (kind < 1 || kind > 3) {
    error = where + "record kind " + std::to_string(kind) + " (expected 1 received, 2 sent or 3 event)";
    return Next::kCorrupt;
  }
  if (h[2] != 0 || h[3] != 0) {
    error = where + "reserved bytes not zero (expected 00 00)";
    return Next::kCorrupt;
  }
  const std::uint64_t n = getLe(h + 4, 4);
  if (n > kCaptureMaxRecordBytes) {
    error = where + "record length " + std::to_string(n) + " (expected at most " +
            std::to_string(kCaptureMaxRecordBytes) + ")";
    return Next::kCorrupt;
  }
  out.kind = static_cast<RecordKind>(kind);
  out.status = static_cast<hal::Status>(h[1]);
  out.t_us = static_cast<hal::TimeUs>(getLe(h + 8, 8));
  if (!hal::isPlausibleTime(out.t_us)) {
    // No host clock gives such a time, and every sum with it downstream could overflow.
    error = where + "record time " + std::to_string(out.t_us) + " µs (expected within ±2^52 µs)";
    out.bytes.clear();
    return Next::kCorrupt;
  }
  out.bytes.resize(n);
  std::size_t body = 0;
  if (n > 0) readExactly(out.bytes.data(), n, body);
  if (!in_->error().empty()) {
    error = in_->error();
    return Next::kCorrupt;
  }
  if (body < n) {
    error = where + "record of " + std::to_string(n) + " bytes cut short after " + std::to_string(body) +
            ": the capture was truncated";
    out.bytes.resize(body);
    return Next::kTruncated;
  }
  offset_ += sizeof h + n;
  return Next::kRecord;
}

bool CaptureReplayStream::open(const std::string& path, std::string& error) {
  auto in = std::make_unique<posix::InputFile>();
  if (!in->open(path, error)) return false;
  return open(std::move(in), error);
}

bool CaptureReplayStream::open(std::unique_ptr<posix::InputFile> in, std::string& error) {
  path_ = in->path();
  size_ = in->size();
  format_ = captureFormatOf(in->peek(sizeof kCaptureMagic));  // the prefix stays for the reader: read once
  if (!in->error().empty()) {
    error = in->error();
    return false;
  }
  if (format_ == CaptureFormat::kTimestamped) {
    reader_ = std::make_unique<TimestampedCaptureReader>();
    return reader_->open(std::move(in), error);
  }
  raw_ = std::move(in);
  return true;
}

hal::ReadResult CaptureReplayStream::read(std::span<std::uint8_t> dst, hal::DurationUs /*timeout_us*/) {
  hal::ReadResult r;
  if (dst.empty()) return r;
  if (format_ == CaptureFormat::kRaw) {
    r.count = raw_ == nullptr ? 0 : raw_->read(dst);
    r.t_rx_us = hal::kTimeUnknownUs;
    if (r.count == 0) {
      if (raw_ != nullptr && !raw_->error().empty()) {
        error_ = raw_->error();
        r.status = hal::Status::kIoError;
      } else {
        r.status = hal::Status::kDisconnected;
      }
    }
    bytes_read_ += r.count;
    return r;
  }
  while (pending_pos_ >= pending_.bytes.size()) {
    if (ended_) {
      r.status = error_.empty() ? hal::Status::kDisconnected : hal::Status::kIoError;
      return r;
    }
    std::string err;
    const TimestampedCaptureReader::Next n = reader_->next(pending_, err);
    pending_pos_ = 0;
    if (n == TimestampedCaptureReader::Next::kEnd) {
      ended_ = true;
      pending_.bytes.clear();
      continue;
    }
    if (n != TimestampedCaptureReader::Next::kRecord) {
      ended_ = true;
      truncated_ = n == TimestampedCaptureReader::Next::kTruncated;
      error_ = err;
      // A truncated received record still hands over the bytes it has; a corrupt one hands over nothing.
      if (!(truncated_ && pending_.kind == RecordKind::kReceived)) pending_.bytes.clear();
      continue;
    }
    if (pending_.kind == RecordKind::kSent) {
      ++sent_records_;
      pending_.bytes.clear();
    } else if (pending_.kind == RecordKind::kEvent) {
      ++event_records_;
      pending_.bytes.clear();
    }
  }
  r.count = std::min(dst.size(), pending_.bytes.size() - pending_pos_);
  std::memcpy(dst.data(), pending_.bytes.data() + pending_pos_, r.count);
  pending_pos_ += r.count;
  r.t_rx_us = pending_.t_us;
  bytes_read_ += r.count;
  return r;
}

hal::Status CaptureReplayStream::write(std::span<const std::uint8_t> /*src*/) { return hal::Status::kUnsupported; }

}  // namespace irbnav::platform::replay
