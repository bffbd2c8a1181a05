// The live run's IMU sources (live_sources.hpp).
#include "live_sources.hpp"

#include <array>
#include <string_view>

#include <fmt/format.h>

#include "gx3_streaming.hpp"
#include "irbnav/drivers/phone_mems/phone_stream_decoder.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/platform/posix/datagram_socket.hpp"
#include "irbnav/platform/posix/serial_port.hpp"
#include "irbnav/platform/replay/capture_writer.hpp"
#include "irbnav/platform/replay/recording_byte_stream.hpp"

namespace irbnav::tools {

namespace {

/// ", stream lags taken off: accelerometer 12.9 ms, gyroscope 25.6 ms", or nothing.
std::string lagText(const LiveSourceOptions& o) {
  if (o.accel_lag_us == 0 && o.gyro_lag_us == 0) return std::string();
  return fmt::format(", stream lags taken off: accelerometer {:.1f} ms, gyroscope {:.1f} ms",
                     static_cast<double>(o.accel_lag_us) / 1000.0, static_cast<double>(o.gyro_lag_us) / 1000.0);
}

namespace gx3 = drivers::gx3;

struct Quiet final : gx3::Gx3Listener {};

// The recording decorator's sink: the capture file (if recording) and, in the same order, the navigator.
class TeeSink final : public platform::replay::CaptureSink {
 public:
  TeeSink(LiveNavigator& live, platform::replay::CaptureSink* file) : live_(live), file_(file) {}
  bool received(std::span<const std::uint8_t> bytes, hal::TimeUs t_rx_us) override {
    live_.onDeviceBytes(bytes, t_rx_us);
    return file_ == nullptr || file_->received(bytes, t_rx_us);
  }
  bool sent(std::span<const std::uint8_t> bytes, hal::TimeUs t_us) override {
    return file_ == nullptr || file_->sent(bytes, t_us);
  }
  bool event(hal::Status status, const std::string& note, hal::TimeUs t_us) override {
    return file_ == nullptr || file_->event(status, note, t_us);
  }
  const std::string& error() const override { return file_ != nullptr ? file_->error() : none_; }
  std::uint64_t bytesWritten() const override { return file_ != nullptr ? file_->bytesWritten() : 0; }

 private:
  LiveNavigator& live_;
  platform::replay::CaptureSink* file_;
  std::string none_;
};

class Gx3Source final : public LiveSource {
 public:
  explicit Gx3Source(const LiveSourceOptions& o) : o_(o) {}

  bool start(LiveNavigator& live) override {
    std::string err;
    if (!o_.record_dir.empty()) {
      capture_ = std::make_unique<platform::replay::TimestampedCaptureWriter>();
      const std::vector<std::string> header = {"format=irbnav-capture", "version=1",
                                               std::string("tool=irbnav ") + IRBNAV_VERSION + " run",
                                               "port=" + o_.port, "baud=" + std::to_string(o_.baud)};
      if (!capture_->open(o_.record_dir + "/capture.irbcap", header, err)) {
        fmt::print(stderr, "irbnav run: --record: {}\n", err);
        return false;
      }
    }
    if (!port_.open(o_.port, o_.baud)) {
      fmt::print(stderr, "irbnav run: {}\n", port_.error());
      return false;
    }
    tee_ = std::make_unique<TeeSink>(live, capture_.get());
    rec_ = std::make_unique<platform::replay::RecordingByteStream>(port_, *tee_, hal::monotonicNow);
    gx3::Gx3DeviceConfig dcfg;
    dcfg.decoder.packet_timeout_us = gx3::mipPacketTimeoutUs(o_.baud);
    dev_ = std::make_unique<gx3::Gx3Device>(*rec_, hal::monotonicNow, quiet_, dcfg);
    return configure();
  }

  bool poll(LiveNavigator& /*live*/, hal::TimeUs now) override {
    if (!link_down_) {
      for (int k = 0; k < 64; ++k) {  // everything that arrived since the last tick, bounded
        const hal::Status st = dev_->pump(0);
        if (st == hal::Status::kTimeout) break;
        if (st == hal::Status::kDisconnected || st == hal::Status::kIoError) {
          fmt::print(stderr, "\nirbnav run: {}: retrying every 0.5 s (Ctrl-C to stop)\n", port_.error());
          link_down_ = true;
          next_retry_ = now;
          break;
        }
      }
    } else if (now >= next_retry_) {
      next_retry_ = now + 500'000;
      if (port_.reconnect()) {
        ++reconnects_;
        fmt::print(stderr, "irbnav run: {} is back\n", o_.port);
        tee_->event(hal::Status::kOk, "reconnected", hal::monotonicNow());
        link_down_ = !configure();
      }
    }
    return true;
  }

  bool finish(LiveNavigator& live, std::string& error) override {
    for (int k = 0; k < 1024 && !link_down_ && dev_->pump(0) == hal::Status::kOk; ++k) {
    }
    live.finish();
    if (capture_ != nullptr && !capture_->error().empty()) {
      error = "capture: " + capture_->error();
      return false;
    }
    return true;
  }

  std::string describe() const override { return fmt::format("the GX3-35 on {} at {} baud", o_.port, o_.baud); }
  std::string replayInputArguments() const override {
    return std::string("--imu capture.irbcap --format mip") + (o_.increments ? " --increments" : "");
  }
  std::uint64_t reconnects() const override { return reconnects_; }

 private:
  bool configure() {
    return startStreaming(*dev_, StreamSetup{o_.rate_hz, 0, o_.increments}, o_.port, o_.baud, "irbnav run");
  }

  LiveSourceOptions o_;
  platform::posix::SerialPort port_;
  std::unique_ptr<platform::replay::TimestampedCaptureWriter> capture_;
  std::unique_ptr<TeeSink> tee_;
  std::unique_ptr<platform::replay::RecordingByteStream> rec_;
  Quiet quiet_;
  std::unique_ptr<gx3::Gx3Device> dev_;
  bool link_down_ = false;
  hal::TimeUs next_retry_ = 0;
  std::uint64_t reconnects_ = 0;
};

// A recording released in real time: sample k goes to the navigator when the rig's clock has advanced by
// its time since the first sample. The record keeps the samples as irbnav IMU CSV, exact.
class RecordingSource final : public LiveSource {
 public:
  explicit RecordingSource(const LiveSourceOptions& o) : o_(o) {}

  bool start(LiveNavigator& /*live*/) override {
    std::string err;
    if (!o_.record_dir.empty()) {
      if (!imu_out_.open(o_.record_dir + "/imu.csv", err)) {
        fmt::print(stderr, "irbnav run: --record: {}\n", err);
        return false;
      }
    }
    input_ = openImuInput(InputOptions{o_.imu, o_.imu_format, false, o_.accel_lag_us, o_.gyro_lag_us, o_.range_margin},
                          err);
    if (input_ == nullptr) {
      fmt::print(stderr, "irbnav run: {}\n", err);
      return false;
    }
    if (input_->formatName() == "mip") {
      fmt::print(stderr, "irbnav run: --imu takes a phone recording or irbnav IMU CSV; to stream a GX3-35 capture "
                         "live, serve it with `irbnav emulate --capture` and run on its port\n");
      return false;
    }
    writeHeader(imu_out_,
                fmt::format("irbnav {} run: the IMU samples of {} as navigated, exact; times on the recording's "
                            "own time base",
                            IRBNAV_VERSION, fmt::join(o_.imu, " ")),
                kImuCsvHeader);
    have_next_ = nextSample();
    return true;
  }

  bool poll(LiveNavigator& live, hal::TimeUs now) override {
    while (have_next_) {
      if (t_start_ == hal::kTimeUnknownUs) {
        t_start_ = now;
        t_first_ = next_.t_meas_us;
      }
      if (now - t_start_ < next_.t_meas_us - t_first_) break;
      if (imu_out_.isOpen()) imu_out_.line(formatImuRowExact(next_));
      live.onImuSample(next_, now);
      ++released_;
      have_next_ = nextSample();
    }
    return have_next_;
  }

  bool finish(LiveNavigator& live, std::string& error) override {
    live.finish();
    if (!input_->error().empty()) {
      error = input_->error();
      return false;
    }
    return !imu_out_.isOpen() || imu_out_.close(error);
  }

  std::string describe() const override {
    return fmt::format("{} ({}), paced in real time{}", fmt::join(o_.imu, " "), input_ ? input_->formatName() : "?",
                       lagText(o_));
  }
  std::string replayInputArguments() const override { return "--imu imu.csv --format csv"; }
  std::string report() const override {
    return fmt::format("recording: {} samples released{}", released_, have_next_ ? "" : ", to its end");
  }

 private:
  // The next rate sample (device attitudes do not come from these formats).
  bool nextSample() {
    InputEvent e;
    while (input_->next(e)) {
      if (e.kind == InputEvent::Kind::kImu) {
        next_ = e.imu;
        return true;
      }
    }
    return false;
  }

  LiveSourceOptions o_;
  std::unique_ptr<ImuInput> input_;
  TextWriter imu_out_;
  hal::ImuSample next_{};
  bool have_next_ = false;
  hal::TimeUs t_start_ = hal::kTimeUnknownUs, t_first_ = 0;
  std::uint64_t released_ = 0;
};

// A phone streaming its app's text lines over UDP, the header first, cut into datagrams anywhere (a line
// split across two is joined): the live phone link. Samples go to the navigator as they arrive, on the phone's time base; the record keeps them as
// irbnav IMU CSV, exact. Bad lines are counted and skipped; a datagram cut to the buffer is counted too.
class PhoneStreamSource final : public LiveSource {
 public:
  explicit PhoneStreamSource(const LiveSourceOptions& o) : o_(o), decoder_(request(o)) {
    decoder_.setStreamLags(o.accel_lag_us, o.gyro_lag_us);
    decoder_.setRangeMargin(o.range_margin);
  }

  bool start(LiveNavigator& /*live*/) override {
    std::string err;
    platform::posix::DatagramEndpoint at;
    if (!platform::posix::parseDatagramEndpoint(o_.phone_listen, at, err) || !socket_.bind(at, o_.allow_remote, err)) {
      fmt::print(stderr, "irbnav run: --phone-listen: {}\n", err);
      return false;
    }
    if (!o_.record_dir.empty()) {
      if (!imu_out_.open(o_.record_dir + "/imu.csv", err)) {
        fmt::print(stderr, "irbnav run: --record: {}\n", err);
        return false;
      }
      writeHeader(imu_out_,
                  fmt::format("irbnav {} run: the IMU samples of the phone stream on {} as navigated, exact; times "
                              "on the phone's time base",
                              IRBNAV_VERSION, o_.phone_listen),
                  kImuCsvHeader);
    }
    return true;
  }

  bool poll(LiveNavigator& live, hal::TimeUs now) override {
    for (int k = 0; k < 256; ++k) {  // drain, bounded
      const platform::posix::DatagramReceive r = socket_.receive(buf_);
      if (r.status != platform::posix::DatagramReceive::Status::kDatagram) break;
      ++datagrams_;
      if (r.truncated) {
        ++truncated_;
        continue;
      }
      // A stream of lines, cut anywhere: a line split across datagrams (a TCP relay's chunks) is joined.
      carry_.append(reinterpret_cast<const char*>(buf_.data()), r.length);
      std::size_t start = 0;
      for (std::size_t nl = carry_.find('\n'); nl != std::string::npos; nl = carry_.find('\n', start)) {
        lineIn(std::string_view(carry_).substr(start, nl - start));
        start = nl + 1;
      }
      carry_.erase(0, start);
      if (carry_.size() > drivers::phone_mems::PhoneStreamDecoder::kMaxLineBytes) {
        lineIn(carry_);  // too long: counted and skipped by the decoder
        carry_.clear();
      }
      hal::ImuSample s;
      while (decoder_.pop(s)) {
        if (imu_out_.isOpen()) imu_out_.line(formatImuRowExact(s));
        live.onImuSample(s, now);
      }
    }
    return true;
  }

  bool finish(LiveNavigator& live, std::string& error) override {
    live.finish();
    return !imu_out_.isOpen() || imu_out_.close(error);
  }

  std::string describe() const override { return "the phone stream on " + o_.phone_listen + lagText(o_); }
  std::string replayInputArguments() const override { return "--imu imu.csv --format csv"; }
  std::string report() const override {
    const auto& c = decoder_.counters();
    const auto& m = decoder_.merged();
    return fmt::format("phone stream: {} datagrams ({} too long), {} lines, {} rows, {} IMU samples; skipped: {} "
                       "before a header, {} too short, {} bad numbers, {} bad times, {} too long; dropped by the "
                       "merge: {} duplicate, {} backwards",
                       datagrams_, truncated_, c.lines, c.rows, m.imu_out, c.before_header, c.too_short,
                       c.bad_number, c.bad_time, c.too_long, m.accel_duplicates + m.gyro_duplicates,
                       m.accel_backwards + m.gyro_backwards);
  }

 private:
  void lineIn(std::string_view line) {
    if (decoder_.line(line) == drivers::phone_mems::StreamLine::kBadHeader && !warned_) {
      fmt::print(stderr, "\nirbnav run: the phone stream's first line is not a header of a known format "
                         "(waiting for one; --format names it)\n");
      warned_ = true;
    }
  }

  static drivers::phone_mems::PlanRequest request(const LiveSourceOptions& o) {
    drivers::phone_mems::PlanRequest r;
    const std::string name = o.imu_format == "csv" ? "irbnav" : o.imu_format;
    if (!drivers::phone_mems::phoneFormatFromName(name, r.format)) r.format = drivers::phone_mems::PhoneFormat::kAuto;
    return r;
  }

  LiveSourceOptions o_;
  platform::posix::DatagramSocket socket_;
  drivers::phone_mems::PhoneStreamDecoder decoder_;
  std::array<std::uint8_t, 65536> buf_{};
  TextWriter imu_out_;
  std::string carry_;  // the last datagram's incomplete line
  std::uint64_t datagrams_ = 0, truncated_ = 0;
  bool warned_ = false;
};

}  // namespace

std::unique_ptr<LiveSource> makeLiveSource(const LiveSourceOptions& o, std::string& error) {
  const int given = int(!o.port.empty()) + int(!o.imu.empty()) + int(!o.phone_listen.empty());
  if (given != 1) {
    error = "give one of --port (a GX3-35), --phone-listen (a phone's stream) or --imu (a recording in real time)";
    return nullptr;
  }
  if (!o.port.empty()) return std::make_unique<Gx3Source>(o);
  if (!o.phone_listen.empty()) return std::make_unique<PhoneStreamSource>(o);
  return std::make_unique<RecordingSource>(o);
}

}  // namespace irbnav::tools
