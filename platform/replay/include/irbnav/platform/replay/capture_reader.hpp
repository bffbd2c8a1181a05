#pragma once
/// @file
/// Reading captures back (formats in capture_format.hpp, docs/formats.md).
/// TimestampedCaptureReader walks the records of a .irbcap file and reports a damaged file precisely: a
/// record cut short by the end of the file is kTruncated (what a capture killed mid-write leaves), anything
/// else out of layout is kCorrupt, each with the file, the byte offset and what was expected.
/// CaptureReplayStream serves either format as a hal::ByteStream: received records come back with their
/// recorded t_rx_us; a raw file comes back in read-sized chunks with t_rx_us unknown. At the end of the file
/// read() returns kDisconnected; on a damaged record, kIoError with error() set. Each reads its input once
/// (platform/posix/input_file.hpp): a pipe or standard input works as a file does. Owns its input.

#include <memory>
#include <string>
#include <vector>

#include "irbnav/hal/byte_stream.hpp"
#include "irbnav/platform/posix/input_file.hpp"
#include "irbnav/platform/replay/capture_format.hpp"

namespace irbnav::platform::replay {

class TimestampedCaptureReader {
 public:
  enum class Next : std::uint8_t { kRecord, kEnd, kTruncated, kCorrupt };

  TimestampedCaptureReader() = default;
  TimestampedCaptureReader(const TimestampedCaptureReader&) = delete;
  TimestampedCaptureReader& operator=(const TimestampedCaptureReader&) = delete;

  /// Opens and checks magic and header. False with `error` ("<path>: ...").
  bool open(const std::string& path, std::string& error);
  /// The same on an input already open (its format detected on its prefix).
  bool open(std::unique_ptr<posix::InputFile> in, std::string& error);
  /// The next record; on kTruncated/kCorrupt `error` says where and what.
  Next next(CaptureRecord& out, std::string& error);

  const std::vector<std::string>& headerLines() const { return header_; }
  /// The value of "key=value" in the header, or empty.
  std::string headerValue(const std::string& key) const;
  std::uint64_t offset() const { return offset_; }

 private:
  bool readExactly(std::uint8_t* dst, std::size_t n, std::size_t& got);

  std::unique_ptr<posix::InputFile> in_;
  std::string path_;
  std::vector<std::string> header_;
  std::uint64_t offset_ = 0;
};

class CaptureReplayStream final : public hal::ByteStream {
 public:
  /// Opens either format (detected by the magic on the input's prefix). False with `error`.
  bool open(const std::string& path, std::string& error);
  /// The same on an input already open (nothing of it consumed yet).
  bool open(std::unique_ptr<posix::InputFile> in, std::string& error);
  /// The input's size in bytes (0 for a pipe: unknown).
  std::uint64_t sizeBytes() const { return size_; }

  hal::ReadResult read(std::span<std::uint8_t> dst, hal::DurationUs timeout_us) override;
  /// Replays never send: kUnsupported (the bytes are counted).
  hal::Status write(std::span<const std::uint8_t> src) override;

  CaptureFormat format() const { return format_; }
  const std::string& error() const { return error_; }
  /// The timestamped reader, for its header (nullptr for raw files).
  const TimestampedCaptureReader* timestamped() const { return reader_.get(); }
  std::uint64_t sentRecords() const { return sent_records_; }   ///< Recorded host→device chunks seen.
  std::uint64_t eventRecords() const { return event_records_; }  ///< Recorded link events seen.
  std::uint64_t bytesRead() const { return bytes_read_; }
  bool truncated() const { return truncated_; }  ///< The file ended inside a record.


 private:
  CaptureFormat format_ = CaptureFormat::kRaw;
  std::unique_ptr<posix::InputFile> raw_;
  std::unique_ptr<TimestampedCaptureReader> reader_;
  std::uint64_t size_ = 0;
  CaptureRecord pending_{};
  std::size_t pending_pos_ = 0;
  std::string path_;
  std::string error_;
  std::uint64_t sent_records_ = 0, event_records_ = 0, bytes_read_ = 0;
  bool truncated_ = false;
  bool ended_ = false;
};

}  // namespace irbnav::platform::replay
