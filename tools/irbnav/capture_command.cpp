// `irbnav capture --port P --baud B [--rate HZ] [--duration S] --out F`: records a GX3-35 session through the
// live code path (the recording decorator sits between the port and the driver), flushing as it goes and
// showing bytes, packets and errors while it runs. Unplugging is reported and the port retried.
#include <chrono>
#include <ctime>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "gx3_streaming.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/platform/posix/pseudo_terminal.hpp"
#include "irbnav/platform/posix/serial_port.hpp"
#include "irbnav/platform/replay/capture_writer.hpp"
#include "irbnav/platform/replay/recording_byte_stream.hpp"

namespace irbnav::tools {

namespace {

namespace gx3 = drivers::gx3;

struct CaptureOptions {
  std::string port;
  std::uint32_t baud = 115200;
  std::uint16_t rate_hz = 0;  // 0: keep the device's stored format
  std::uint16_t gps_rate_hz = 0;
  bool increments = false;
  double duration_s = 0.0;    // 0: until Ctrl-C
  std::string out;
};

struct Quiet final : gx3::Gx3Listener {};

std::string utcNow() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

int runCapture(const CaptureOptions& o) {
  platform::posix::SerialPort port;
  if (!port.open(o.port, o.baud)) {
    fmt::print(stderr, "irbnav capture: {}\n", port.error());
    return 1;
  }
  const bool raw = endsWith(o.out, ".bin");
  std::unique_ptr<platform::replay::CaptureSink> sink;
  std::string err;
  if (raw) {
    auto w = std::make_unique<platform::replay::RawCaptureWriter>();
    if (!w->open(o.out, err)) {
      fmt::print(stderr, "irbnav capture: {}\n", err);
      return 1;
    }
    sink = std::move(w);
  } else {
    auto w = std::make_unique<platform::replay::TimestampedCaptureWriter>();
    const std::vector<std::string> header = {"format=irbnav-capture", "version=1",
                                             std::string("tool=irbnav ") + IRBNAV_VERSION, "port=" + o.port,
                                             "baud=" + std::to_string(o.baud), "started_utc=" + utcNow()};
    if (!w->open(o.out, header, err)) {
      fmt::print(stderr, "irbnav capture: {}\n", err);
      return 1;
    }
    sink = std::move(w);
  }
  platform::replay::RecordingByteStream rec(port, *sink, hal::monotonicNow);
  Quiet quiet;
  gx3::Gx3DeviceConfig config;
  config.decoder.packet_timeout_us = gx3::mipPacketTimeoutUs(o.baud);  // partial packets expire per the line rate
  gx3::Gx3Device dev(rec, hal::monotonicNow, quiet, config);
  auto configure = [&]() -> bool {
    std::string identity;
    if (!startStreaming(dev, StreamSetup{o.rate_hz, o.gps_rate_hz, o.increments}, o.port, o.baud, "irbnav capture",
                        &identity)) {
      return false;
    }
    if (!identity.empty()) sink->event(hal::Status::kOk, identity, hal::monotonicNow());
    return true;
  };
  if (!configure()) return 1;

  platform::posix::installInterruptHandler();
  const bool tty = platform::posix::stderrIsTerminal();
  const hal::TimeUs t0 = hal::monotonicNow();
  const hal::TimeUs end = o.duration_s > 0 ? t0 + hal::secondsToDuration(o.duration_s) : INT64_MAX;
  hal::TimeUs next_progress = t0;
  std::uint32_t reconnects = 0;
  auto progress = [&](bool final_line) {
    const auto& f = dev.decoder().framing();
    const auto& c = dev.decoder().counters();
    const std::string line = fmt::format(
        "{:7.1f} s  {} bytes  {} packets ({} AHRS, {} GPS)  {} checksum errors  {} skipped  {} gaps  {} reconnects",
        hal::durationToSeconds(hal::monotonicNow() - t0), rec.bytesReceived(), f.packets, c.ahrs_packets,
        c.gps_packets, f.checksum_failures, f.bytes_skipped, c.ahrs_gaps, reconnects);
    if (tty && !final_line) {
      fmt::print(stderr, "\r{}", line);
    } else {
      fmt::print(stderr, "{}{}\n", tty ? "\r" : "", line);
    }
  };
  while (!platform::posix::interruptRequested() && hal::monotonicNow() < end) {
    const hal::Status s = dev.pump(50'000);
    if (s == hal::Status::kDisconnected || s == hal::Status::kIoError) {
      fmt::print(stderr, "\nirbnav capture: {}: retrying every 0.5 s (Ctrl-C to stop)\n", port.error());
      while (!platform::posix::interruptRequested() && hal::monotonicNow() < end && !port.reconnect()) {
        const hal::TimeUs wake = hal::monotonicNow() + 500'000;
        while (hal::monotonicNow() < wake && !platform::posix::interruptRequested()) {
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
      }
      if (port.isOpen()) {
        ++reconnects;
        fmt::print(stderr, "irbnav capture: {} is back\n", o.port);
        sink->event(hal::Status::kOk, "reconnected", hal::monotonicNow());
        if (!configure()) return 1;
      }
    }
    if (!sink->error().empty()) {
      fmt::print(stderr, "\nirbnav capture: {}\n", sink->error());
      return 1;
    }
    if (hal::monotonicNow() >= next_progress) {
      progress(false);
      next_progress += tty ? 250'000 : 5'000'000;
    }
  }
  progress(true);
  fmt::print("{}: {} bytes recorded ({} capture){}\n", o.out, rec.bytesReceived(), raw ? "raw" : "timestamped",
             platform::posix::interruptRequested() ? ", stopped by the user" : "");
  return 0;
}

}  // namespace

CommandAction addCaptureCommand(CLI::App& app) {
  auto opts = std::make_shared<CaptureOptions>();
  CLI::App* cmd = app.add_subcommand("capture", "Record a GX3-35 session to a capture file (docs/formats.md)");
  addStreamingPortOptions(cmd, opts->port, opts->baud, opts->rate_hz, "Serial port (/dev/ttyACM0, ...)");
  cmd->add_option("--gps-rate", opts->gps_rate_hz, "GPS rate with --rate, Hz (1, 2 or 4; 0 = off)")
      ->check(CLI::IsMember({0, 1, 2, 4}));
  cmd->add_flag("--increments", opts->increments, "With --rate: stream Δθ/Δv instead of accel/gyro");
  cmd->add_option("--duration", opts->duration_s, "Seconds to record (default: until Ctrl-C)")->check(finiteRange(0.0, 1e7));
  cmd->add_option("--out", opts->out, "Capture file: .bin = raw bytes, anything else = timestamped .irbcap")->required();
  cmd->footer("Every record is flushed when written. Exit code 0 when the capture ended by duration or Ctrl-C, 1 on\n"
              "an error (port, device, file), 2 on bad usage.");
  return [opts]() { return runCapture(*opts); };
}

}  // namespace irbnav::tools
