// Bench tests, label hil-emulated: the real driver (Gx3Device) through the real serial backend (libserialport,
// platform/posix/serial_port.hpp) against the emulated GX3-35 on a pseudo-terminal (tools/gx3_emulator),
// in real time. libserialport 0.1.1 needs the documented workaround on ptys, in this test binary only: the
// port path /dev/../../..<link> and the modem-line shim preloaded by ctest
// (docs/decisions/0005-bench-tests-on-pseudo-terminals.md).
#include <atomic>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "irbnav/drivers/gx3/gx3_device.hpp"
#include "irbnav/hal/clock.hpp"
#include "irbnav/platform/posix/serial_port.hpp"
#include "irbnav/tools/gx3_sources.hpp"
#include "irbnav/tools/pty_emulator.hpp"

#include "CppUTest/TestHarness.h"

namespace gx3 = irbnav::drivers::gx3;
using irbnav::hal::TimeUs;

namespace {

std::string linkPath(const char* name) {
  static const std::string run = std::to_string(std::random_device{}());
  return (std::filesystem::temp_directory_path() / ("irbnav-hil-" + run + "-" + name)).string();
}

// The libserialport workaround: a /dev/ prefix that resolves back to the symlink (toolchain.md §5).
std::string serialPath(const std::string& link) { return "/dev/../../.." + link; }

struct Received final : gx3::Gx3Listener {
  std::vector<std::uint32_t> ticks;
  std::size_t gnss = 0;
  void onAhrs(const gx3::AhrsPacket& p, TimeUs, const gx3::MipPacketView&) override {
    if (p.fields & gx3::kHasTimestamp) ticks.push_back(p.timestamp_ticks);
  }
  void onGnss(const irbnav::hal::GnssFix&) override { ++gnss; }
  // Packets lost between the first and last tick seen since `from` (the ticks must step by `step`).
  std::size_t lostSince(std::size_t from, std::uint32_t step) const {
    std::size_t lost = 0;
    for (std::size_t i = from + 1; i < ticks.size(); ++i) lost += (ticks[i] - ticks[i - 1]) / step - 1;
    return lost;
  }
};

// An emulator running in its own thread for the lifetime of the object.
class Bench {
 public:
  explicit Bench(const char* name, irbnav::tools::PtyEmulatorConfig cfg = {})
      : source_(irbnav::core::SyntheticMotion::handheldWalk(), irbnav::tools::GeoOrigin{}, irbnav::hal::monotonicNow()) {
    cfg.link_path = linkPath(name);
    if (cfg.baud == 115200) cfg.baud = 921600;
    link_ = cfg.link_path;
    emu_ = std::make_unique<irbnav::tools::PtyEmulator>(source_, gx3::Gx3ModelIdentity{}, cfg);
    std::string err;
    ok_ = emu_->open(err);
    CHECK_TEXT(ok_, err.c_str());
    thread_ = std::thread([this]() {
      std::string e;
      emu_->run(stop_, e);
    });
  }
  ~Bench() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  const std::string& link() const { return link_; }
  irbnav::tools::PtyEmulator& emulator() { return *emu_; }

 private:
  irbnav::tools::SyntheticGx3Source source_;
  std::unique_ptr<irbnav::tools::PtyEmulator> emu_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::string link_;
  bool ok_ = false;
};

void pumpFor(gx3::Gx3Device& dev, irbnav::hal::DurationUs d) {
  const TimeUs end = irbnav::hal::monotonicNow() + d;
  while (irbnav::hal::monotonicNow() < end) dev.pump(20'000);
}

gx3::BringUpResult bringUp(gx3::Gx3Device& dev, std::uint16_t rate_hz, std::uint16_t gps_hz = 0) {
  gx3::StreamRequest req;
  req.ahrs_rate_hz = rate_hz;
  req.gps_rate_hz = gps_hz;
  req.baud = 921600;
  return dev.bringUp(req);
}

}  // namespace

TEST_GROUP(HilEmulated){};

TEST(HilEmulated, BringUpThroughLibserialport) {
  Bench bench("bringup");
  irbnav::platform::posix::SerialPort port;
  CHECK_TEXT(port.open(serialPath(bench.link()), 921600), port.error().c_str());
  Received rx;
  gx3::Gx3Device dev(port, irbnav::hal::monotonicNow, rx);
  const gx3::BringUpResult r = bringUp(dev, 100, 1);
  CHECK_TEXT(r.ok(), gx3::bringUpStepName(r.step));
  STRCMP_EQUAL("6225-4220", r.device_info.model_number.data());
  pumpFor(dev, 1'200'000);
  CHECK(rx.gnss >= 1u);
}

static void streamWithoutLoss(std::uint16_t rate_hz, irbnav::hal::DurationUs duration_us) {
  Bench bench(rate_hz == 1000 ? "s1000" : "s100");
  irbnav::platform::posix::SerialPort port;
  CHECK_TEXT(port.open(serialPath(bench.link()), 921600), port.error().c_str());
  Received rx;
  gx3::Gx3Device dev(port, irbnav::hal::monotonicNow, rx);
  CHECK(bringUp(dev, rate_hz).ok());
  const std::size_t from = rx.ticks.size();
  const std::uint64_t bad0 = dev.decoder().framing().checksum_failures, skip0 = dev.decoder().framing().bytes_skipped;
  pumpFor(dev, duration_us);
  // Stop the stream; its ACK follows the last data packet on the line, so everything sent has arrived.
  CHECK(dev.command(gx3::encodeSetIdle(), gx3::kCmdSetIdle).ok());
  const std::size_t got = rx.ticks.size() - from;
  const std::uint32_t step = 62'500u / rate_hz;
  CHECK_EQUAL(0u, rx.lostSince(from, step));
  CHECK_EQUAL(bad0, dev.decoder().framing().checksum_failures);
  CHECK_EQUAL(skip0, dev.decoder().framing().bytes_skipped);
  const double expected = rate_hz * irbnav::hal::durationToSeconds(duration_us);
  CHECK(got >= static_cast<std::size_t>(0.95 * expected));
  bench.stop();
  CHECK_EQUAL(0u, bench.emulator().model().output_overflow);
}

TEST(HilEmulated, Streams100HzAt921600WithNoPacketLost) { streamWithoutLoss(100, 2'000'000); }

TEST(HilEmulated, Streams1000HzAt921600WithNoPacketLost) { streamWithoutLoss(1000, 2'000'000); }

TEST(HilEmulated, DroppedBytesAreCountedAndTheStreamRecovers) {
  irbnav::tools::PtyEmulatorConfig cfg;
  cfg.faults.drop_every_nth_byte = 3001;
  Bench bench("drop", cfg);
  irbnav::platform::posix::SerialPort port;
  CHECK(port.open(serialPath(bench.link()), 921600));
  Received rx;
  gx3::Gx3Device dev(port, irbnav::hal::monotonicNow, rx);
  gx3::BringUpResult r = bringUp(dev, 500);
  for (int i = 0; i < 3 && !r.ok(); ++i) r = bringUp(dev, 500);  // a dropped byte may hit a reply: retried
  CHECK_TEXT(r.ok(), gx3::bringUpStepName(r.step));
  const std::size_t from = rx.ticks.size();
  pumpFor(dev, 1'500'000);
  const auto& f = dev.decoder().framing();
  CHECK(f.checksum_failures + f.bad_field_lengths + f.timeouts > 0);  // every damaged packet was caught
  CHECK(rx.ticks.size() - from > 600u);                              // and the stream went on
  CHECK(dev.decoder().counters().ahrs_gaps > 0);                      // the lost packets show as gaps
}

TEST(HilEmulated, CorruptChecksumsAreRejectedAndCounted) {
  irbnav::tools::PtyEmulatorConfig cfg;
  cfg.faults.corrupt_every_nth_packet = 50;
  Bench bench("corrupt", cfg);
  irbnav::platform::posix::SerialPort port;
  CHECK(port.open(serialPath(bench.link()), 921600));
  Received rx;
  gx3::Gx3Device dev(port, irbnav::hal::monotonicNow, rx);
  CHECK(bringUp(dev, 100).ok());
  const std::size_t from = rx.ticks.size();
  const std::uint64_t refused0 = dev.decoder().framing().checksum_failures;
  pumpFor(dev, 1'500'000);
  CHECK(dev.command(gx3::encodeSetIdle(), gx3::kCmdSetIdle).ok());
  bench.stop();
  CHECK(bench.emulator().model().packets_corrupted >= 3u);
  // Since the bring-up, every packet missing from the tick sequence is one the checksum refused, and nothing
  // else was refused or lost (independent of how long the port took to open).
  const std::uint64_t refused = dev.decoder().framing().checksum_failures - refused0;
  CHECK(refused >= 2u);
  CHECK_EQUAL(refused, rx.lostSince(from, 625));
}

TEST(HilEmulated, AStallShowsAsAGapAndTheStreamResumes) {
  irbnav::tools::PtyEmulatorConfig cfg;
  cfg.faults.stall_at_us = 1'500'000;
  cfg.faults.stall_for_us = 300'000;
  Bench bench("stall", cfg);
  irbnav::platform::posix::SerialPort port;
  CHECK(port.open(serialPath(bench.link()), 921600));
  Received rx;
  gx3::Gx3Device dev(port, irbnav::hal::monotonicNow, rx);
  const TimeUs t0 = irbnav::hal::monotonicNow();
  CHECK(bringUp(dev, 100).ok());
  CHECK_TEXT(irbnav::hal::monotonicNow() - t0 < 1'000'000, "bring-up took too long to see the stall after it");
  const std::size_t from = rx.ticks.size();
  const std::uint64_t gaps0 = dev.decoder().counters().ahrs_gaps;
  pumpFor(dev, 2'500'000);
  CHECK_EQUAL(1u, dev.decoder().counters().ahrs_gaps - gaps0);
  const std::size_t n = rx.ticks.size();
  CHECK(n > from + 100u);
  // After the bring-up, one step is the stall (about 0.3 s of ticks) and every other is one period.
  std::uint32_t max_step = 0;
  std::size_t long_steps = 0;
  for (std::size_t i = from + 1; i < n; ++i) {
    const std::uint32_t step = rx.ticks[i] - rx.ticks[i - 1];
    max_step = std::max(max_step, step);
    long_steps += step != 625u ? 1 : 0;
  }
  CHECK_EQUAL(1u, long_steps);
  CHECK(max_step >= 62'500u * 28 / 100 && max_step <= 62'500u * 32 / 100);
}

TEST(HilEmulated, AHangUpIsDetectedAndTheReconnectedPortStreamsAgain) {
  irbnav::tools::PtyEmulatorConfig cfg;
  cfg.hangup_at_us = 1'500'000;
  cfg.hangup_for_us = 500'000;
  Bench bench("hangup", cfg);
  irbnav::platform::posix::SerialPort port;
  CHECK(port.open(serialPath(bench.link()), 921600));
  Received rx;
  gx3::Gx3Device dev(port, irbnav::hal::monotonicNow, rx);
  CHECK(bringUp(dev, 100).ok());
  irbnav::hal::Status s = irbnav::hal::Status::kOk;
  const TimeUs deadline = irbnav::hal::monotonicNow() + 4'000'000;
  while (irbnav::hal::monotonicNow() < deadline && (s = dev.pump(20'000)) != irbnav::hal::Status::kDisconnected) {
  }
  CHECK(s == irbnav::hal::Status::kDisconnected);
  CHECK(port.error().find("hang-up") != std::string::npos || port.error().find("end of file") != std::string::npos ||
        port.error().find("read failed") != std::string::npos);
  CHECK_EQUAL(1u, port.disconnects());
  bool back = false;
  for (int i = 0; i < 60 && !(back = port.reconnect()); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  CHECK_TEXT(back, port.error().c_str());
  CHECK(bringUp(dev, 100).ok());
  const std::size_t before = rx.ticks.size();
  pumpFor(dev, 500'000);
  CHECK(rx.ticks.size() - before >= 40u);
}

TEST(HilEmulated, AMissingPortIsAClearError) {
  irbnav::platform::posix::SerialPort port;
  CHECK_FALSE(port.open("/dev/irbnav-no-such-port", 115200));
  CHECK(port.error().find("/dev/irbnav-no-such-port: does not exist") != std::string::npos);
}

// The recorded walk's source (no pseudo-terminal): the device's AHRS values at its times are the walk's
// rates interpolated, the increments their trapezoid over the period, and the last sample is held after the end.
TEST_GROUP(RecordedGx3Source){};

TEST(RecordedGx3Source, TheWalksRatesAtTheDevicesTimes) {
  std::vector<irbnav::hal::ImuSample> walk(2);
  walk[0].t_meas_us = -500'000;  // the walk's own time base (the first sample's time ↔ the device's t0)
  walk[0].f_b_mps2 = {0.0, 0.0, 9.80665};
  walk[0].omega_b_radps = {0.1, 0.0, -0.2};
  walk[1].t_meas_us = -490'000;
  walk[1].f_b_mps2 = {1.0, 0.0, 9.80665};
  walk[1].omega_b_radps = {0.3, 0.0, -0.2};
  const irbnav::hal::TimeUs t0 = 7'000'000;
  irbnav::tools::RecordedGx3Source src(walk, t0);
  irbnav::drivers::gx3::AhrsPacket p;
  src.ahrs(t0 + 5'000, 5'000, p);  // halfway between the two samples
  DOUBLES_EQUAL(0.5 / irbnav::drivers::gx3::kGx3GravityMps2, p.accel_g[0], 1e-7);
  DOUBLES_EQUAL(1.0, p.accel_g[2], 1e-6);
  DOUBLES_EQUAL(0.2, p.gyro_radps[0], 1e-7);
  DOUBLES_EQUAL((0.1 + 0.2) / 2 * 0.005, p.delta_theta_rad[0], 1e-9);  // the trapezoid over the 5 ms before
  DOUBLES_EQUAL(-0.2 * 0.005, p.delta_theta_rad[2], 1e-9);
  CHECK_EQUAL(1.0f, p.q[0]);
  src.ahrs(t0 + 1'000'000, 0, p);  // after the walk: its last sample
  DOUBLES_EQUAL(0.3, p.gyro_radps[0], 1e-7);
  DOUBLES_EQUAL(1.0 / irbnav::drivers::gx3::kGx3GravityMps2, p.accel_g[0], 1e-7);
}
