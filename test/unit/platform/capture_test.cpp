// Capture files (docs/formats.md): round trips of both formats, the recording decorator, replay through the
// GX3-35 receive path, and damaged files (truncated at every offset, corrupt records, foreign files).
#include <cstdio>
#include <algorithm>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "irbnav/drivers/gx3/gx3_stream_decoder.hpp"
#include "irbnav/platform/replay/capture_reader.hpp"
#include "irbnav/platform/replay/capture_writer.hpp"
#include "irbnav/platform/replay/recording_byte_stream.hpp"
#include "pipe_feeder.hpp"
#include "scripted_byte_stream.hpp"

#include "CppUTest/TestHarness.h"

namespace replay = irbnav::platform::replay;
using Bytes = std::vector<std::uint8_t>;

namespace {

std::string tempPath(const char* name) {
  static const std::string run = std::to_string(std::random_device{}());  // one tag per test process
  return (std::filesystem::temp_directory_path() / ("irbnav-test-" + run + "-" + name)).string();
}

Bytes readFile(const std::string& path) {
  Bytes out;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return out;
  for (int c; (c = std::fgetc(f)) != EOF;) out.push_back(static_cast<std::uint8_t>(c));
  std::fclose(f);
  return out;
}

void writeFile(const std::string& path, const Bytes& b) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!b.empty()) std::fwrite(b.data(), 1, b.size(), f);
  std::fclose(f);
}

irbnav::hal::TimeUs fakeNow() {
  static irbnav::hal::TimeUs t = 5'000;
  return t += 10;
}

const Bytes kPing = {0x75, 0x65, 0x01, 0x02, 0x02, 0x01, 0xE0, 0xC6};
const Bytes kPingAck = {0x75, 0x65, 0x01, 0x04, 0x04, 0xF1, 0x01, 0x00, 0xD5, 0x6A};
const Bytes kAccel = {0x75, 0x65, 0x80, 0x0E, 0x0E, 0x04, 0x3F, 0x80, 0x00, 0x00, 0x40, 0x00,
                      0x00, 0x00, 0xC0, 0x40, 0x00, 0x00, 0x79, 0xED};

// A live session through the decorator: the host pings, the device ACKs in two chunks, then streams; the link
// drops once and comes back.
std::string recordSession(const char* name, replay::CaptureSink& sink, const std::string& path) {
  irbnav::test::ScriptedByteStream port;
  port.push(Bytes(kPingAck.begin(), kPingAck.begin() + 3), 1'000);
  port.push(Bytes(kPingAck.begin() + 3, kPingAck.end()), 1'400);
  port.pushStatus(irbnav::hal::Status::kDisconnected);
  port.push(kAccel, 2'000);
  replay::RecordingByteStream rec(port, sink, fakeNow);
  CHECK(rec.write(kPing) == irbnav::hal::Status::kOk);
  std::uint8_t buf[64];
  for (int i = 0; i < 6; ++i) rec.read(buf, 0);
  CHECK_EQUAL(kPingAck.size() + kAccel.size(), rec.bytesReceived());
  CHECK_EQUAL(kPing.size(), rec.bytesSent());
  CHECK(rec.recordError().empty());
  (void)name;
  return path;
}

// Reads a timestamped capture whose first record is good and whose second is corrupt: that error.
std::string secondRecordError(const std::string& path) {
  replay::TimestampedCaptureReader r;
  std::string err;
  CHECK(r.open(path, err));
  replay::CaptureRecord rec;
  CHECK(r.next(rec, err) == replay::TimestampedCaptureReader::Next::kRecord);
  CHECK(r.next(rec, err) == replay::TimestampedCaptureReader::Next::kCorrupt);
  return err;
}

}  // namespace

TEST_GROUP(Capture){};

TEST(Capture, RawCaptureHoldsExactlyTheReceivedBytes) {
  const std::string path = tempPath("raw.bin");
  {
    replay::RawCaptureWriter w;
    std::string err;
    CHECK(w.open(path, err));
    recordSession("raw", w, path);
    CHECK_EQUAL(3u, w.notRecorded());  // one sent chunk and two link events cannot be represented
  }
  Bytes expected = kPingAck;
  expected.insert(expected.end(), kAccel.begin(), kAccel.end());
  CHECK(expected == readFile(path));
  CHECK(replay::captureFormatOf(expected) == replay::CaptureFormat::kRaw);
  const Bytes magic = {'I', 'R', 'B', 'N', 'A', 'V', 'C', '1', 0};
  CHECK(replay::captureFormatOf(magic) == replay::CaptureFormat::kTimestamped);
  std::remove(path.c_str());
}

TEST(Capture, TimestampedCaptureRoundTrip) {
  const std::string path = tempPath("ts.irbcap");
  {
    replay::TimestampedCaptureWriter w;
    std::string err;
    const std::string header[] = {"format=irbnav-capture", "port=/dev/ttyACM0", "baud=921600"};
    CHECK(w.open(path, header, err));
    recordSession("ts", w, path);
  }
  replay::TimestampedCaptureReader r;
  std::string err;
  CHECK(r.open(path, err));
  STRCMP_EQUAL("921600", r.headerValue("baud").c_str());
  STRCMP_EQUAL("/dev/ttyACM0", r.headerValue("port").c_str());
  STRCMP_EQUAL("", r.headerValue("missing").c_str());
  std::vector<replay::CaptureRecord> recs;
  replay::CaptureRecord rec;
  while (r.next(rec, err) == replay::TimestampedCaptureReader::Next::kRecord) recs.push_back(rec);
  CHECK(err.empty());
  CHECK_EQUAL(6u, recs.size());  // sent, rx, rx, link down, link up, rx
  CHECK(recs[0].kind == replay::RecordKind::kSent);
  CHECK(recs[0].bytes == kPing);
  CHECK(recs[1].kind == replay::RecordKind::kReceived);
  CHECK_EQUAL(1'000, recs[1].t_us);
  CHECK_EQUAL(1'400, recs[2].t_us);
  CHECK(recs[3].kind == replay::RecordKind::kEvent);
  CHECK(recs[3].status == irbnav::hal::Status::kDisconnected);
  CHECK(recs[4].status == irbnav::hal::Status::kOk);
  CHECK(recs[5].bytes == kAccel);
  CHECK_EQUAL(2'000, recs[5].t_us);
  std::remove(path.c_str());
}

TEST(Capture, AReplayFeedsTheDriverAsTheLiveSessionDid) {
  const std::string path = tempPath("replay.irbcap");
  {
    replay::TimestampedCaptureWriter w;
    std::string err;
    CHECK(w.open(path, {}, err));
    recordSession("replay", w, path);
  }
  replay::CaptureReplayStream s;
  std::string err;
  CHECK(s.open(path, err));
  CHECK(s.format() == replay::CaptureFormat::kTimestamped);
  struct Times final : irbnav::drivers::gx3::Gx3Listener {
    std::vector<irbnav::hal::TimeUs> rx;
    void onPacket(const irbnav::drivers::gx3::MipPacketView& p) override { rx.push_back(p.t_rx_us); }
  } listener;
  irbnav::drivers::gx3::Gx3StreamDecoder d;
  std::uint8_t buf[7];  // smaller than a record: records are split
  for (;;) {
    const irbnav::hal::ReadResult r = s.read(buf, 0);
    if (r.count == 0) {
      CHECK(r.status == irbnav::hal::Status::kDisconnected);  // the end of the file
      break;
    }
    d.feed(std::span<const std::uint8_t>(buf, r.count), r.t_rx_us, listener);
  }
  CHECK_EQUAL(2u, listener.rx.size());
  CHECK_EQUAL(1'000, listener.rx[0]);  // the ACK's first byte arrived at 1 ms
  CHECK_EQUAL(2'000, listener.rx[1]);
  CHECK_EQUAL(1u, s.sentRecords());
  CHECK_EQUAL(2u, s.eventRecords());
  CHECK(s.write(kPing) == irbnav::hal::Status::kUnsupported);
  std::remove(path.c_str());
}

TEST(Capture, TruncationAtEveryOffsetIsReportedNeverMisread) {
  const std::string path = tempPath("full.irbcap");
  {
    replay::TimestampedCaptureWriter w;
    std::string err;
    const std::string header[] = {"format=irbnav-capture"};
    CHECK(w.open(path, header, err));
    recordSession("trunc", w, path);
  }
  const Bytes full = readFile(path);
  const std::string cut_path = tempPath("cut.irbcap");
  const std::size_t header_end = 8 + 4 + std::string("format=irbnav-capture\n").size();
  for (std::size_t cut = 0; cut < full.size(); ++cut) {
    writeFile(cut_path, Bytes(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(cut)));
    replay::CaptureReplayStream s;
    std::string err;
    if (cut < header_end) {
      // Too short for the magic: read as a raw file; past the magic: a clear header error.
      const bool opened = s.open(cut_path, err);
      if (cut >= 8) {
        CHECK_FALSE(opened);
        CHECK(err.find("offset") != std::string::npos);
      }
      continue;
    }
    CHECK(s.open(cut_path, err));
    Bytes got;
    std::uint8_t buf[64];
    irbnav::hal::ReadResult r;
    while ((r = s.read(buf, 0)).count > 0) got.insert(got.end(), buf, buf + r.count);
    // Whatever came back is a prefix of what was received; a cut inside a record is reported.
    Bytes received = kPingAck;
    received.insert(received.end(), kAccel.begin(), kAccel.end());
    CHECK(got.size() <= received.size());
    CHECK(std::equal(got.begin(), got.end(), received.begin()));
    const bool at_boundary = r.status == irbnav::hal::Status::kDisconnected;
    if (!at_boundary) {
      CHECK(r.status == irbnav::hal::Status::kIoError);
      CHECK(s.truncated());
      CHECK(s.error().find("truncated") != std::string::npos);
    }
  }
  std::remove(path.c_str());
  std::remove(cut_path.c_str());
}

TEST(Capture, ACorruptRecordIsReportedWithItsOffset) {
  const std::string path = tempPath("corrupt.irbcap");
  {
    replay::TimestampedCaptureWriter w;
    std::string err;
    CHECK(w.open(path, {}, err));
    CHECK(w.received(kAccel, 10));
    CHECK(w.received(kAccel, 20));
  }
  Bytes b = readFile(path);
  const std::size_t second = 12 + 16 + kAccel.size();
  b[second] = 7;  // record kind 7
  writeFile(path, b);
  const std::string err = secondRecordError(path);
  CHECK(err.find("offset " + std::to_string(second)) != std::string::npos);
  CHECK(err.find("record kind 7") != std::string::npos);
  std::remove(path.c_str());
}

TEST(Capture, AMissingFileIsAClearError) {
  replay::CaptureReplayStream s;
  std::string err;
  CHECK_FALSE(s.open("/nonexistent/irbnav/capture.bin", err));
  CHECK(err.find("/nonexistent/irbnav/capture.bin: cannot open") != std::string::npos);
  replay::TimestampedCaptureWriter w;
  CHECK_FALSE(w.open("/nonexistent/irbnav/out.irbcap", {}, err));
  CHECK(err.find("cannot create") != std::string::npos);
}

TEST(Capture, ARecordTimeNoClockGivesIsCorruptAndAPipeReadsAsAFile) {
  for (const irbnav::hal::TimeUs t : {INT64_MAX, INT64_MIN, (irbnav::hal::TimeUs{1} << 52) + 1}) {
    const std::string path = tempPath("time.irbcap");
    {
      replay::TimestampedCaptureWriter w;
      std::string err;
      CHECK(w.open(path, {}, err));
      CHECK(w.received(kAccel, 10));
      CHECK(w.received(kAccel, t));
    }
    const std::string err = secondRecordError(path);
    CHECK(err.find("record time " + std::to_string(t) + " µs (expected within ±2^52 µs)") != std::string::npos);
    std::remove(path.c_str());
  }
  // The same bytes through a pipe: the format is detected on the prefix, which is then read again.
  const std::string path = tempPath("pipe.irbcap");
  {
    replay::TimestampedCaptureWriter w;
    std::string err;
    const std::vector<std::string> header = {"k=v"};
    CHECK(w.open(path, header, err));
    for (int i = 0; i < 500; ++i) CHECK(w.received(kAccel, 10 * i));
  }
  irbnav::test::PipeFeeder feeder(readFile(path), 1000);
  CHECK(feeder.ok());
  replay::CaptureReplayStream s;
  std::string err;
  CHECK(s.open(feeder.path(), err));
  CHECK(s.format() == replay::CaptureFormat::kTimestamped);
  std::size_t got = 0;
  std::uint8_t buf[64];
  for (irbnav::hal::ReadResult r; (r = s.read(buf, 0)).count > 0;) got += r.count;
  feeder.join();
  CHECK_EQUAL(500 * kAccel.size(), got);
  CHECK_EQUAL("v", s.timestamped()->headerValue("k"));
  std::remove(path.c_str());
}
