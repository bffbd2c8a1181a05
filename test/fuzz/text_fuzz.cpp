// libFuzzer target for every text (and MAT) reader an input door has: irbnav's fixes, reference and trajectory
// CSV (tools/nav/nav_files.hpp), the IMU input with format detection (imu_input.hpp: irbnav CSV, the phone apps'
// formats, a MIP capture), each phone format forced, a Tyrex walk's sensor files and motion capture (CSV and
// MAT), and the phone's live line stream. Built by the host-fuzz preset (ASan + UBSan) and run by ctest for a
// fixed number of runs from a fixed seed, the corpus seeded from ../shared/data (text_fuzz_seeds.sh).
//
// Input layout: byte 0 selects the reader (mod kReaders); the rest is the file's content, written to a scratch
// file that the reader opens by its path, as a user's file would be.
// Invariants (abort = a finding): no crash, no sanitizer report; whatever a reader accepts is plausible
// (hal/plausibility.hpp: fixes pass checkFix, every IMU sample's values checkImuValues against the widest range,
// its time plausible or unknown); read
// times increase where the format says so; an error message never carries a control byte (input text in it
// is escaped).
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "irbnav/drivers/phone_mems/phone_stream_decoder.hpp"
#include "irbnav/hal/plausibility.hpp"
#include "irbnav/platform/phone/mat_v5_reader.hpp"
#include "irbnav/platform/phone/phone_recording_source.hpp"
#include "irbnav/platform/phone/tyrex_recording.hpp"
#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace fs = std::filesystem;
namespace pm = irbnav::drivers::phone_mems;
namespace tools = irbnav::tools;

namespace {

constexpr unsigned kReaders = 12;

const fs::path& scratchDir() {
  static const fs::path dir = [] {
    const fs::path base = fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("irbnav-text-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

std::string writeScratch(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = (scratchDir() / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) std::abort();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) std::abort();
  std::fclose(f);
  return path;
}

void checkMessage(const std::string& error) {
  for (unsigned char c : error) {
    if (c < 0x20 || c == 0x7F) std::abort();  // a control byte reached a message unescaped
  }
}

void checkImu(const irbnav::hal::ImuSample& s) {
  static const irbnav::hal::ImuLimits kLimits =
      irbnav::hal::withMargin(irbnav::hal::kAnyImuRange, irbnav::hal::kDefaultRangeMargin);
  if (irbnav::hal::checkImuValues(s, kLimits) != irbnav::hal::ImuCheck::kPlausible) std::abort();
  // A raw MIP capture without device timestamps yields untimed samples (the replay skips and counts them).
  if (s.t_meas_us != irbnav::hal::kTimeUnknownUs && !irbnav::hal::isPlausibleTime(s.t_meas_us)) std::abort();
}

void fixes(const std::string& path) {
  std::vector<irbnav::hal::AbsoluteFix> out;
  std::string err;
  if (!tools::readFixes(path, out, err)) return checkMessage(err);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const irbnav::hal::AbsoluteFix& f = out[i];
    if (irbnav::hal::checkFix(f, irbnav::hal::FixLimits{}) != irbnav::hal::FixCheck::kPlausible) std::abort();
    if (f.sequence != i) std::abort();
  }
}

void reference(const std::string& path) {
  std::vector<tools::ReferencePose> out;
  std::string err;
  if (!tools::readReference(path, out, err)) return checkMessage(err);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (!out[i].p_n_m.allFinite() || std::fabs(out[i].q_nb.norm() - 1.0) > 1e-12) std::abort();
    if (i > 0 && out[i].t_us <= out[i - 1].t_us) std::abort();
  }
}

void trajectory(const std::string& path) {
  std::vector<tools::TrajectoryRow> out;
  std::string err;
  if (!tools::readTrajectory(path, out, err)) return checkMessage(err);
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i].position_valid && (!out[i].p_n_m.allFinite() || !out[i].v_n_mps.allFinite())) std::abort();
    if (i > 0 && out[i].t_us <= out[i - 1].t_us) std::abort();
  }
}

void imuInput(const std::string& path, const char* format) {
  tools::InputOptions o;
  o.files = {path};
  o.format = format;
  std::string err;
  const std::unique_ptr<tools::ImuInput> in = tools::openImuInput(o, err);
  if (!in) return checkMessage(err);
  tools::InputEvent e;
  while (in->next(e)) {
    if (e.kind == tools::InputEvent::Kind::kImu) checkImu(e.imu);
  }
  checkMessage(in->error());
}

void tyrexWalk(const std::uint8_t* data, std::size_t size) {
  // An iOS walk folder whose sensor files are the input (the description and alignment are fixed).
  const std::string dir = (scratchDir() / "walk").string();
  fs::create_directories(dir);
  static const std::string kDescription = "[Time] BootTime = 100.0\n";
  static const std::string kAlignment = "-100.5\n";
  writeScratch("walk/description.txt", reinterpret_cast<const std::uint8_t*>(kDescription.data()),
               kDescription.size());
  writeScratch("walk/timeAlignment.txt", reinterpret_cast<const std::uint8_t*>(kAlignment.data()), kAlignment.size());
  writeScratch("walk/accelerometer.txt", data, size / 2);
  writeScratch("walk/gyroscope.txt", data + size / 2, size - size / 2);
  irbnav::platform::phone::PhoneSourceConfig cfg;
  std::string err;
  if (!irbnav::platform::phone::tyrexConfig(dir, irbnav::platform::phone::TyrexGyro::kRaw, cfg, err)) {
    return checkMessage(err);
  }
  irbnav::platform::phone::PhoneRecordingSource src;
  if (!src.open(cfg)) return checkMessage(src.error());
  irbnav::hal::ImuSample s;
  while (src.poll(s) == irbnav::hal::Status::kOk) checkImu(s);
  checkMessage(src.error());
}

void mocap(const std::string& path) {
  irbnav::platform::phone::TyrexMocap m;
  std::string err;
  if (!irbnav::platform::phone::readTyrexMocap(path, m, err)) return checkMessage(err);
  for (const auto& f : m.frames) {
    if (!f.valid) continue;
    for (double v : f.p_m) {
      if (!std::isfinite(v)) std::abort();
    }
  }
}

void mat(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::uint8_t> bytes(data, data + size);
  std::vector<std::unique_ptr<irbnav::platform::phone::MatNode>> vars;
  std::string err;
  if (!irbnav::platform::phone::readMatV5Bytes(bytes, "fuzz.mat", vars, err)) checkMessage(err);
}

void phoneStream(const std::uint8_t* data, std::size_t size) {
  pm::PhoneStreamDecoder d;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= size; ++i) {
    if (i < size && data[i] != '\n') continue;
    d.line(std::string_view(reinterpret_cast<const char*>(data + start), i - start));
    start = i + 1;
    irbnav::hal::ImuSample s;
    while (d.pop(s)) checkImu(s);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const unsigned reader = data[0] % kReaders;
  ++data;
  --size;
  switch (reader) {
    case 0: fixes(writeScratch("fixes.csv", data, size)); break;
    case 1: reference(writeScratch("truth.csv", data, size)); break;
    case 2: trajectory(writeScratch("trajectory.csv", data, size)); break;
    case 3: imuInput(writeScratch("imu.csv", data, size), "auto"); break;
    case 4: imuInput(writeScratch("imu.csv", data, size), "androsensor"); break;
    case 5: imuInput(writeScratch("imu.csv", data, size), "sensorlog"); break;
    case 6: imuInput(writeScratch("AccelerometerUncalibrated.csv", data, size), "sensorlogger"); break;
    case 7: imuInput(writeScratch("Raw Data.csv", data, size), "phyphox"); break;
    case 8: tyrexWalk(data, size); break;
    case 9: mocap(writeScratch("mocap.csv", data, size)); break;
    case 10: mat(data, size); break;
    default: phoneStream(data, size); break;
  }
  return 0;
}
