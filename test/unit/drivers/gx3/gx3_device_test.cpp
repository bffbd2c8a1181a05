// Gx3Device (the host side) against the device model behind an in-process port on a fake clock: the bring-up
// of docs/mip-protocol.md §3, NACK codes, timeouts and retries, data passed through while a command
// waits, the bandwidth check, baud changes and link errors.
#include "irbnav/drivers/gx3/gx3_device.hpp"

#include <cstring>

#include "emulated_gx3_port.hpp"

#include "CppUTest/TestHarness.h"

namespace gx3 = irbnav::drivers::gx3;
using irbnav::test::FakeClock;

namespace {

struct Samples final : gx3::Gx3Listener {
  std::vector<irbnav::hal::ImuSample> imu;
  std::vector<irbnav::hal::AttitudeSample> att;
  std::vector<irbnav::hal::GnssFix> gnss;
  void onImu(const irbnav::hal::ImuSample& s) override { imu.push_back(s); }
  void onAttitude(const irbnav::hal::AttitudeSample& a) override { att.push_back(a); }
  void onGnss(const irbnav::hal::GnssFix& f) override { gnss.push_back(f); }
};

struct RecordingBaudSwitch final : irbnav::hal::BaudRateControl {
  std::vector<std::uint32_t> bauds;
  irbnav::hal::Status setBaud(std::uint32_t baud) override {
    bauds.push_back(baud);
    return irbnav::hal::Status::kOk;
  }
};

}  // namespace

TEST_GROUP(Gx3Device) {
  irbnav::test::StillSource source;
  void setup() override { FakeClock::value() = 1'000'000; }
};

TEST(Gx3Device, BringUpConfiguresTheStreamsAndDataFlows) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model);
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  gx3::StreamRequest req;
  req.ahrs_rate_hz = 100;
  req.quaternion = true;
  req.gps_rate_hz = 1;
  const gx3::BringUpResult r = dev.bringUp(req);
  CHECK_TEXT(r.ok(), gx3::bringUpStepName(r.step));
  CHECK(r.step == gx3::BringUpStep::kDone);
  STRCMP_EQUAL("6225-4220", r.device_info.model_number.data());
  CHECK_EQUAL(1000u, r.ahrs_base_rate_hz);
  CHECK_EQUAL(4u, r.gps_base_rate_hz);
  CHECK_EQUAL(4u, model.ahrsFormat().size());  // accel, gyro, quaternion, ticks
  CHECK_EQUAL(10u, model.ahrsFormat()[0].decimation);
  CHECK_EQUAL(4u, model.gpsFormat()[0].decimation);
  CHECK(model.ahrsStreaming());
  CHECK(r.load_bytes_per_s < r.capacity_bytes_per_s);
  s.imu.clear();
  const irbnav::hal::TimeUs t0 = FakeClock::now();
  while (FakeClock::now() < t0 + 2'000'000) dev.pump(50'000);
  CHECK(s.imu.size() >= 199u && s.imu.size() <= 201u);  // 100 Hz for 2 s
  CHECK(s.att.size() >= 199u);
  CHECK(s.gnss.size() >= 2u);
  CHECK_EQUAL(0u, dev.decoder().counters().ahrs_gaps);
  for (std::size_t i = 1; i < s.imu.size(); ++i) CHECK_EQUAL(10'000, s.imu[i].t_meas_us - s.imu[i - 1].t_meas_us);
}

TEST(Gx3Device, IncrementsAtTheOrientationRateSetTheSignalConditioning) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model);
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  gx3::StreamRequest req;
  req.ahrs_rate_hz = 500;
  req.increments = true;
  req.baud = 921600;
  const gx3::BringUpResult r = dev.bringUp(req);
  CHECK_TEXT(r.ok(), gx3::bringUpStepName(r.step));
  s.imu.clear();
  const irbnav::hal::TimeUs t0 = FakeClock::now();
  while (FakeClock::now() < t0 + 100'000) dev.pump(10'000);
  CHECK(s.imu.size() >= 49u);
  CHECK(s.imu.back().kind == irbnav::hal::ImuKind::kIncrement);
  CHECK_EQUAL(2'000, s.imu.back().dt_us);
  DOUBLES_EQUAL(-9.80665 * 0.002, s.imu.back().dv_b_mps[2], 1e-7);
}

TEST(Gx3Device, AFormatTheBaudCannotCarryIsRefusedBeforeItIsSent) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model);
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  gx3::StreamRequest req;
  req.ahrs_rate_hz = 1000;  // accel + gyro + ticks: 40 bytes × 1000/s
  req.baud = 115200;        // 11,520 bytes/s
  gx3::BringUpResult r = dev.bringUp(req);
  CHECK(r.error == gx3::BringUpError::kBandwidth);
  CHECK_EQUAL(40'000u, r.load_bytes_per_s);
  CHECK_EQUAL(11'520u, r.capacity_bytes_per_s);
  CHECK_EQUAL(10u, model.ahrsFormat()[0].decimation);  // the device's format was not touched
  // DCP p. 26: accel + timestamp at 100 Hz works at 115200 but not at 19200.
  const gx3::FormatEntry accel_ts[] = {{0x04, 10}, {0x0E, 10}};
  const std::uint32_t load = gx3::formatBytesPerSecond(gx3::Gx3Stream::kAhrs, accel_ts, 1000);
  CHECK(load * 10 <= gx3::linkBytesPerSecond(115200) * 9);
  CHECK(load * 10 > gx3::linkBytesPerSecond(19200) * 9);
  // GPS: LLH (44) + NED velocity (36) + GPS time (14) + fix info (8) + 6 of framing, once a second.
  const gx3::FormatEntry gps[] = {{0x03, 4}, {0x05, 4}, {0x09, 4}, {0x0B, 4}};
  CHECK_EQUAL(108u, gx3::formatBytesPerSecond(gx3::Gx3Stream::kGps, gps, 4));
  req.baud = 921600;
  r = dev.bringUp(req);
  CHECK(r.ok());
}

TEST(Gx3Device, ARateThatDoesNotDivideTheBaseRateIsRefused) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model);
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  gx3::StreamRequest req;
  req.ahrs_rate_hz = 300;
  CHECK(dev.bringUp(req).error == gx3::BringUpError::kUnsupportedRate);
}

TEST(Gx3Device, ADeviceThatIsNotAGx335IsRefused) {
  gx3::Gx3ModelIdentity id;
  id.model_number = "6228-4220";  // a GX3-45
  gx3::Gx3DeviceModel model(source, id, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model);
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  const gx3::BringUpResult r = dev.bringUp(gx3::StreamRequest{});
  CHECK(r.error == gx3::BringUpError::kWrongModel);
  STRCMP_EQUAL("6228-4220", r.device_info.model_number.data());
}

TEST(Gx3Device, NacksAreReportedWithTheirCode) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model);
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  const gx3::FormatEntry bad[] = {{0x7A, 10}};
  const gx3::CommandResult r =
      dev.command(gx3::encodeMessageFormat(gx3::Gx3Stream::kAhrs, gx3::MipFunction::kApply, bad), gx3::kCmdAhrsMessageFormat);
  CHECK(r.outcome == gx3::CommandOutcome::kNack);
  CHECK_EQUAL(3u, r.nack_code);
  STRCMP_EQUAL("parameter invalid", gx3::mipAckCodeName(r.nack_code));
  CHECK_EQUAL(1u, r.attempts);  // a NACK is an answer: no retry
}

TEST(Gx3Device, AHungDeviceTimesOutAfterEveryAttempt) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  gx3::Gx3Faults f;
  f.ignore_commands = true;
  model.setFaults(f);
  irbnav::test::EmulatedGx3Port port(model);
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  const irbnav::hal::TimeUs t0 = FakeClock::now();
  const gx3::CommandResult r = dev.command(gx3::encodePing(), gx3::kCmdPing);
  CHECK(r.outcome == gx3::CommandOutcome::kTimeout);
  CHECK_EQUAL(3u, r.attempts);
  CHECK_EQUAL(3u * 8u, port.written);  // the ping was sent three times
  const irbnav::hal::DurationUs waited = FakeClock::now() - t0;
  CHECK(waited >= 3'000'000 && waited < 3'100'000);
  CHECK(s.imu.size() > 250u);  // the device kept streaming and nothing of it was lost meanwhile
  CHECK_EQUAL(0u, dev.decoder().counters().ahrs_gaps);
}

TEST(Gx3Device, StreamingDataPassesThroughWhileACommandWaits) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model, 7);  // tiny reads: replies arrive interleaved with data
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  for (int i = 0; i < 50; ++i) {
    while (s.imu.size() < static_cast<std::size_t>(i)) dev.pump(20'000);
    CHECK(dev.command(gx3::encodePing(), gx3::kCmdPing).ok());
  }
  CHECK(s.imu.size() >= 49u);
  CHECK_EQUAL(0u, dev.decoder().framing().checksum_failures);
}

TEST(Gx3Device, BaudChangeIsAckedAtTheOldRateThenConfirmed) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model);
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  RecordingBaudSwitch sw;
  const gx3::CommandResult r = dev.changeBaud(921600, sw);
  CHECK(r.ok());
  CHECK_EQUAL(1u, sw.bauds.size());
  CHECK_EQUAL(921600u, sw.bauds[0]);
  CHECK_EQUAL(921600u, model.baud());
  CHECK(dev.changeBaud(57600, sw).outcome == gx3::CommandOutcome::kNack);  // not a GX3-35 rate
  CHECK_EQUAL(1u, sw.bauds.size());
}

TEST(Gx3Device, ALinkErrorEndsTheCommandAtOnce) {
  gx3::Gx3DeviceModel model(source, {}, FakeClock::now());
  irbnav::test::EmulatedGx3Port port(model);
  port.disconnect_at_us = FakeClock::now();
  Samples s;
  gx3::Gx3Device dev(port, FakeClock::now, s);
  const gx3::CommandResult r = dev.command(gx3::encodePing(), gx3::kCmdPing);
  CHECK(r.outcome == gx3::CommandOutcome::kLinkError);
  CHECK(r.link_status == irbnav::hal::Status::kDisconnected);
  CHECK_EQUAL(1u, r.attempts);
  CHECK(dev.pump(1000) == irbnav::hal::Status::kDisconnected);
}
