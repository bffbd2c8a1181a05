#include "irbnav/tools/imu_input.hpp"

#include <array>
#include <cstring>

#include <fmt/format.h>

#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "irbnav/platform/phone/phone_recording_source.hpp"
#include "irbnav/platform/posix/input_file.hpp"
#include "irbnav/platform/replay/capture_reader.hpp"

namespace irbnav::tools {

namespace {

namespace gx3 = drivers::gx3;
namespace pm = drivers::phone_mems;

class MipInput final : public ImuInput, private gx3::Gx3Listener {
 public:
  MipInput(bool prefer_increments, double range_margin)
      : decoder_(replayDecoderConfig(prefer_increments, range_margin)) {}

  bool open(std::unique_ptr<platform::posix::InputFile> in, std::string& error) {
    if (!stream_.open(std::move(in), error)) return false;
    total_ = stream_.sizeBytes();
    return true;
  }

  bool next(InputEvent& out) override {
    while (queue_.empty() && !ended_) pump();
    if (queue_.empty()) return false;
    out = queue_.front();
    queue_.pop_front();
    return true;
  }
  const std::string& error() const override { return error_; }
  std::uint64_t bytesDone() const override { return stream_.bytesRead(); }
  std::uint64_t bytesTotal() const override { return total_; }
  std::string formatName() const override { return "mip"; }

  std::vector<std::string> report() const override {
    const gx3::MipParserCounters& f = decoder_.framing();
    const gx3::Gx3DecodeCounters& c = decoder_.counters();
    std::vector<std::string> r;
    r.push_back(fmt::format("capture: {} bytes, {} MIP packets; {} AHRS, {} GPS, {} replies", stream_.bytesRead(),
                            f.packets, c.ahrs_packets, c.gps_packets, c.reply_packets));
    r.push_back(fmt::format("corrupt bytes skipped: {} checksum failures, {} bad field lengths, {} resyncs, {} bytes "
                            "skipped, {} truncated at the end",
                            f.checksum_failures, f.bad_field_lengths, f.resyncs, f.bytes_skipped, f.truncated));
    r.push_back(fmt::format("AHRS packets rejected: {} malformed, {} non-finite, {} out of range, {} accelerometer "
                            "and {} gyro readings beyond the sensor's range (±{:.4g} m/s², ±{:.4g} rad/s); {} without "
                            "the internal timestamp; {} gaps in the device clock, {} steps back (re-anchored)",
                            c.malformed, c.non_finite, c.out_of_range, c.accel_beyond_range, c.gyro_beyond_range,
                            decoder_.config().limits.accel_max_mps2, decoder_.config().limits.gyro_max_radps,
                            c.untimed_ahrs, c.ahrs_gaps, c.clock_steps_back));
    r.push_back(fmt::format("decoded: {} IMU samples, {} device attitudes", c.imu_samples, c.attitude_samples));
    if (stream_.truncated()) r.push_back("the capture file ends inside a record (truncated): read up to the cut");
    return r;
  }

 private:
  void pump() {
    std::array<std::uint8_t, 4096> buf{};
    const hal::ReadResult r = stream_.read(buf, 0);
    if (r.count > 0) {
      // Receive times are ignored: the device clock is the time base (see the header).
      decoder_.feed(std::span<const std::uint8_t>(buf.data(), r.count), hal::kTimeUnknownUs, *this);
      return;
    }
    decoder_.finish(*this);
    ended_ = true;
    if (!stream_.error().empty() && !stream_.truncated()) error_ = stream_.error();
  }
  void onImu(const hal::ImuSample& s) override {
    InputEvent e;
    e.kind = InputEvent::Kind::kImu;
    e.imu = s;
    e.imu.t_rx_us = hal::kTimeUnknownUs;
    queue_.push_back(e);
  }
  void onAttitude(const hal::AttitudeSample& a) override {
    InputEvent e;
    e.kind = InputEvent::Kind::kAttitude;
    e.attitude = a;
    queue_.push_back(e);
  }

  platform::replay::CaptureReplayStream stream_;
  gx3::Gx3StreamDecoder decoder_;
  std::deque<InputEvent> queue_;
  std::string error_;
  std::uint64_t total_ = 0;
  bool ended_ = false;
};

class PhoneInput final : public ImuInput {
 public:
  bool open(const platform::phone::PhoneSourceConfig& cfg, std::unique_ptr<platform::posix::InputFile> first,
            std::string& error) {
    cfg_ = cfg;
    if (!src_.open(cfg, std::move(first))) {
      error = src_.error();
      return false;
    }
    total_ = src_.sizeBytes();
    return true;
  }
  bool next(InputEvent& out) override {
    out.kind = InputEvent::Kind::kImu;
    const hal::Status st = src_.poll(out.imu);
    if (st == hal::Status::kOk) return true;
    if (st == hal::Status::kIoError) error_ = src_.error();
    return false;
  }
  const std::string& error() const override { return error_; }
  std::uint64_t bytesDone() const override { return src_.counters().bytes; }
  std::uint64_t bytesTotal() const override { return total_; }
  std::string formatName() const override { return pm::phoneFormatName(src_.plan(0).format); }
  std::vector<std::string> report() const override {
    const auto& m = src_.merged();
    const auto& c = src_.counters();
    std::vector<std::string> r;
    r.push_back(fmt::format("{}: {} lines ({} blank); readings: {} accelerometer, {} gyroscope", fmt::join(cfg_.files, ", "),
                            c.lines, c.blank_lines, m.accel_in, m.gyro_in));
    r.push_back(fmt::format("dropped: {} duplicate and {} backwards accelerometer, {} duplicate and {} backwards "
                            "gyroscope, {} gyroscope readings without an accelerometer bracket",
                            m.accel_duplicates, m.accel_backwards, m.gyro_duplicates, m.gyro_backwards,
                            m.unmatched_gyro));
    r.push_back(implausibleReadingsText(m, src_.mergerLimits()));
    r.push_back(fmt::format("merged: {} IMU samples ({} interpolated); gaps: {} accelerometer, {} gyroscope", m.imu_out,
                            m.interpolated, m.accel_gaps, m.gyro_gaps));
    if (cfg_.accel_lag_us != 0 || cfg_.gyro_lag_us != 0) {
      r.push_back(fmt::format("stream lags taken off: accelerometer {:.1f} ms, gyroscope {:.1f} ms",
                              static_cast<double>(cfg_.accel_lag_us) / 1000.0,
                              static_cast<double>(cfg_.gyro_lag_us) / 1000.0));
    }
    return r;
  }

 private:
  platform::phone::PhoneSourceConfig cfg_;
  platform::phone::PhoneRecordingSource src_;
  std::string error_;
  std::uint64_t total_ = 0;
};

}  // namespace

gx3::Gx3DecoderConfig replayDecoderConfig(bool prefer_increments, double range_margin) {
  gx3::Gx3DecoderConfig c;
  c.prefer_increments = prefer_increments;
  c.limits = hal::withMargin(hal::kGx3ImuRange, range_margin);
  return c;
}

std::string implausibleReadingsText(const pm::MergerCounters& m, const hal::ImuLimits& limits) {
  return fmt::format("implausible readings skipped: {} accelerometer beyond ±{:.4g} m/s², {} gyroscope beyond "
                     "±{:.4g} rad/s (or not finite), {} with a time beyond ±2^52 µs",
                     m.accel_beyond_range, limits.accel_max_mps2, m.gyro_beyond_range, limits.gyro_max_radps,
                     m.time_out_of_range);
}

bool MemoryImuInput::next(InputEvent& out) {
  if (i_ >= events_.size()) return false;
  out = events_[i_++];
  return true;
}

bool readAllEvents(ImuInput& in, std::vector<InputEvent>& out, std::string& error) {
  out.clear();
  InputEvent e;
  while (in.next(e)) out.push_back(e);
  if (!in.error().empty()) {
    error = in.error();
    return false;
  }
  return true;
}

bool readRateSamples(ImuInput& in, std::vector<hal::ImuSample>& out, std::string& error) {
  out.clear();
  InputEvent e;
  while (in.next(e)) {
    if (e.kind == InputEvent::Kind::kImu && e.imu.kind == hal::ImuKind::kRate) out.push_back(e.imu);
  }
  if (!in.error().empty()) {
    error = in.error();
    return false;
  }
  return true;
}

const std::vector<std::string>& inputFormatNames() {
  static const std::vector<std::string> names{"auto",      "mip",          "csv",    "androsensor",
                                              "sensorlog", "sensorlogger", "phyphox"};
  return names;
}

std::unique_ptr<ImuInput> openImuInput(const InputOptions& o, std::string& error) {
  if (o.files.empty()) {
    error = "no IMU file given";
    return nullptr;
  }
  // The first file is opened once and its format detected on its buffered prefix, which the reader then
  // reads again: a pipe or a FIFO works as a file does.
  auto first = std::make_unique<platform::posix::InputFile>();
  if (!first->open(o.files[0], error)) return nullptr;
  const std::span<const std::uint8_t> head = first->peek(8);
  const bool looks_mip = (head.size() >= 8 && std::memcmp(head.data(), "IRBNAVC1", 8) == 0) ||
                         (head.size() >= 2 && head[0] == 0x75 && head[1] == 0x65);
  if (!first->error().empty()) {
    error = first->error();
    return nullptr;
  }
  const bool mip = o.format == "mip" || (o.format == "auto" && o.files.size() == 1 && looks_mip);
  if (mip) {
    if (o.accel_lag_us != 0 || o.gyro_lag_us != 0) {
      error = "stream lags apply to a phone's recording: a GX3-35 capture's streams share one device clock";
      return nullptr;
    }
    if (o.files.size() != 1) {
      error = "a MIP capture is one file";
      return nullptr;
    }
    auto in = std::make_unique<MipInput>(o.prefer_increments, o.range_margin);
    if (!in->open(std::move(first), error)) return nullptr;
    return in;
  }
  platform::phone::PhoneSourceConfig cfg;
  cfg.files = o.files;
  cfg.accel_lag_us = o.accel_lag_us;
  cfg.gyro_lag_us = o.gyro_lag_us;
  cfg.range_margin = o.range_margin;
  const std::string name = o.format == "csv" ? "irbnav" : o.format;
  if (!pm::phoneFormatFromName(name, cfg.format)) {
    error = fmt::format("unknown format '{}' (one of {})", o.format, fmt::join(inputFormatNames(), ", "));
    return nullptr;
  }
  auto in = std::make_unique<PhoneInput>();
  if (!in->open(cfg, std::move(first), error)) return nullptr;
  return in;
}

}  // namespace irbnav::tools
