#include "irbnav/platform/phone/tyrex_recording.hpp"

#include "irbnav/drivers/phone_mems/text_fields.hpp"
#include "irbnav/hal/plausibility.hpp"
#include "irbnav/platform/phone/mat_v5_reader.hpp"
#include "irbnav/platform/posix/input_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace irbnav::platform::phone {

namespace pm = drivers::phone_mems;

namespace {

bool readFileText(const std::filesystem::path& p, std::string& out) {
  std::ifstream in(p);
  if (!in) return false;
  std::stringstream ss;
  ss << in.rdbuf();
  out = ss.str();
  return true;
}

pm::RowPlan plan(pm::PhoneSensor sensor, double scale) {
  pm::RowPlan p;
  p.format = pm::PhoneFormat::kAuto;
  p.separator = ' ';
  p.time_base = "motion-capture time (first Qualisys frame)";
  pm::Channel& c = sensor == pm::PhoneSensor::kAccelerometer ? p.accel : p.gyro;
  c.present = true;
  c.time_col = 0;
  c.time_unit = pm::TimeUnit::kSeconds;
  c.cols = {1, 2, 3};
  c.scale = scale;
  return p;
}

}  // namespace

bool tyrexConfig(const std::string& dir, TyrexGyro gyro, PhoneSourceConfig& out, std::string& error) {
  const std::filesystem::path d(dir);
  const bool ios = std::filesystem::exists(d / "description.txt");
  const bool android = std::filesystem::exists(d / "record.properties");
  if (!ios && !android) {
    error = dir + ": not a Tyrex recording (expected description.txt for iOS or record.properties for Android)";
    return false;
  }
  std::string text;
  if (!readFileText(d / "timeAlignment.txt", text)) {
    error = (d / "timeAlignment.txt").string() + ": cannot read the time alignment";
    return false;
  }
  double offset_s = 0.0;
  if (!pm::parseDouble(pm::trimLine(text), offset_s)) {
    error = (d / "timeAlignment.txt").string() + ":1: expected one number (seconds), found '" + posix::printableText(text) + "'";
    return false;
  }
  double boot_s = 0.0;
  if (ios) {
    std::ifstream in(d / "description.txt");
    std::string line;
    bool found = false;
    for (int n = 1; std::getline(in, line); ++n) {
      const std::size_t eq = line.find('=');
      if (line.find("BootTime") == std::string::npos || eq == std::string::npos) continue;
      if (!pm::parseDouble(pm::trimLine(std::string_view(line).substr(eq + 1)), boot_s)) {
        error = (d / "description.txt").string() + ":" + std::to_string(n) + ": BootTime: expected seconds";
        return false;
      }
      found = true;
    }
    if (!found) {
      error = (d / "description.txt").string() + ": no BootTime (expected '[Time] BootTime = <s>')";
      return false;
    }
  }
  const char* gyro_file = gyro == TyrexGyro::kCalibrated ? "gyroscope-calibrated.txt" : "gyroscope.txt";
  if (ios && gyro == TyrexGyro::kCalibrated) {
    error = dir + ": iOS Tyrex recordings have only the raw gyroscope (gyroscope.txt)";
    return false;
  }
  out = PhoneSourceConfig{};
  out.files = {(d / "accelerometer.txt").string(), (d / gyro_file).string()};
  for (const std::string& f : out.files) {
    if (!std::filesystem::exists(f)) {
      error = f + ": missing from the Tyrex recording";
      return false;
    }
  }
  out.plans = {plan(pm::PhoneSensor::kAccelerometer, ios ? -9.80665 : 1.0), plan(pm::PhoneSensor::kGyroscope, 1.0)};
  out.platform = ios ? pm::PhonePlatform::kIos : pm::PhonePlatform::kAndroid;
  out.time_offset_us = static_cast<std::int64_t>((offset_s - boot_s) * 1e6 + (offset_s - boot_s >= 0 ? 0.5 : -0.5));
  return true;
}

}  // namespace irbnav::platform::phone

namespace irbnav::platform::phone {

namespace {

// A motion capture's frame rate: Qualisys systems run from 1 Hz to 10 kHz. Beyond, the frame times a reader
// rebuilds from it could overflow.
constexpr double kMinFrameRateHz = 1.0, kMaxFrameRateHz = 10'000.0;
bool plausibleFrameRate(double hz) { return hz >= kMinFrameRateHz && hz <= kMaxFrameRateHz; }

bool finiteFrame(const TyrexMocapFrame& f) {
  for (double v : f.p_m) {
    if (!std::isfinite(v)) return false;
  }
  for (double v : f.r_wb) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// Component c of frame k of a [bodies, comps, frames] or [comps, frames] array (column-major), body 0.
bool component(const MatNode& a, std::size_t comps, std::size_t c, std::size_t k, double& out) {
  std::size_t bodies = 1, n = 0;
  if (a.dims.size() == 3 && static_cast<std::size_t>(a.dims[1]) == comps) {
    bodies = static_cast<std::size_t>(a.dims[0]);
    n = static_cast<std::size_t>(a.dims[2]);
  } else if (a.dims.size() == 2 && static_cast<std::size_t>(a.dims[0]) == comps) {
    n = static_cast<std::size_t>(a.dims[1]);
  } else {
    return false;
  }
  if (k >= n || bodies == 0) return false;
  out = a.data[bodies * (c + comps * k)];
  return true;
}

std::size_t framesOf(const MatNode& a) {
  return a.dims.empty() ? 0 : static_cast<std::size_t>(a.dims.back());
}

bool readMat(posix::InputFile& in, TyrexMocap& out, std::string& error) {
  const std::string& path = in.path();
  std::vector<std::uint8_t> bytes;
  std::vector<std::unique_ptr<MatNode>> vars;
  if (!in.readAll(bytes, kMatMaxBytes, error) || !readMatV5Bytes(bytes, path, vars, error)) return false;
  const MatNode& top = *vars.front();
  const MatNode* rate = top.field("FrameRate");
  const MatNode* rb = top.field("RigidBodies");
  const MatNode* pos = rb != nullptr ? rb->field("Positions") : nullptr;
  const MatNode* rot = rb != nullptr ? rb->field("Rotations") : nullptr;
  if (rate == nullptr || rate->data.empty() || pos == nullptr || rot == nullptr) {
    error = path + ": not a Qualisys export: expected " + posix::printableText(top.name) +
            ".FrameRate and .RigidBodies.Positions, .Rotations";
    return false;
  }
  const MatNode* name = rb->field("Name");
  if (name != nullptr && name->kind == MatNode::Kind::kCell && !name->children.empty()) out.body = name->children[0]->text;
  out.frame_rate_hz = rate->data[0];
  const std::size_t n = framesOf(*pos);
  if (n == 0 || framesOf(*rot) != n) {
    error = path + ": RigidBodies.Positions and .Rotations disagree on the frame count";
    return false;
  }
  if (!plausibleFrameRate(out.frame_rate_hz)) {
    error = path + ": FrameRate " + std::to_string(out.frame_rate_hz) + " (expected " +
            std::to_string(kMinFrameRateHz) + "-" + std::to_string(kMaxFrameRateHz) + " Hz)";
    return false;
  }
  out.frames.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    TyrexMocapFrame& f = out.frames[k];
    f.t_us = std::llround(static_cast<double>(k) / out.frame_rate_hz * 1e6);
    bool ok = true;
    for (std::size_t i = 0; i < 3; ++i) {
      ok = ok && component(*pos, 3, i, k, f.p_m[i]);
      f.p_m[i] *= 1e-3;
    }
    for (std::size_t i = 0; i < 9; ++i) ok = ok && component(*rot, 9, i, k, f.r_wb[i]);
    if (!ok) {
      error = path + ": unexpected dimensions of RigidBodies.Positions / .Rotations";
      return false;
    }
    f.valid = finiteFrame(f);
  }
  return true;
}

bool readCsv(posix::InputFile& in, TyrexMocap& out, std::string& error) {
  const std::string& path = in.path();
  std::string line;
  std::size_t line_no = 0;
  bool header = false;
  pm::FieldSplit fs;
  for (;;) {
    const posix::InputFile::Line l = in.readLine(line, 1 << 16);
    if (l == posix::InputFile::Line::kEnd) break;
    ++line_no;
    if (l == posix::InputFile::Line::kError) {
      error = in.error();
      return false;
    }
    if (l == posix::InputFile::Line::kTooLong) {
      error = path + ":" + std::to_string(line_no) + ": a line of more than 65536 bytes";
      return false;
    }
    const std::string_view t = pm::trimLine(line);
    if (t.empty() || t.front() == '#') continue;
    pm::splitFields(t, ',', fs);
    if (!header) {
      if (fs.count < 13 || fs.fields[0] != "t_s" || fs.fields[1] != "x_mm" || fs.fields[4] != "r0") {
        error = path + ":" + std::to_string(line_no) + ": expected the header 't_s,x_mm,y_mm,z_mm,r0,...,r8,...'";
        return false;
      }
      header = true;
      continue;
    }
    if (fs.count < 13) {
      error = path + ":" + std::to_string(line_no) + ": " + std::to_string(fs.count) + " fields, expected at least 13";
      return false;
    }
    TyrexMocapFrame f;
    if (!pm::parseSecondsToUs(fs.fields[0], f.t_us) || !irbnav::hal::isPlausibleTime(f.t_us)) {
      error = path + ":" + std::to_string(line_no) + ": column 1 't_s': expected a time in seconds within ±2^52 µs";
      return false;
    }
    if (!out.frames.empty() && f.t_us <= out.frames.back().t_us) {
      error = path + ":" + std::to_string(line_no) + ": column 1 't_s': expected a time after the previous frame's";
      return false;
    }
    bool finite = true;
    for (std::size_t i = 0; i < 12; ++i) {
      double v = NAN;
      const std::string_view field = fs.fields[1 + i];
      if (!pm::parseDouble(field, v)) {
        if (field != "NaN" && field != "nan") {
          error = path + ":" + std::to_string(line_no) + ": column " + std::to_string(2 + i) +
                  ": expected a number or NaN, found '" + posix::printableText(field) + "'";
          return false;
        }
        finite = false;
      }
      if (i < 3) {
        f.p_m[i] = v * 1e-3;
      } else {
        f.r_wb[i - 3] = v;
      }
    }
    f.valid = finite;
    out.frames.push_back(f);
  }
  if (out.frames.size() < 2) {
    error = path + ": fewer than two frames";
    return false;
  }
  // The CSV's times are rounded to 0.1 ms; the frames are regular, so the times are rebuilt from the index
  // and the frame rate (the span's, rounded to 1 mHz), exactly as from the .mat.
  const double span_s = static_cast<double>(out.frames.back().t_us - out.frames.front().t_us) * 1e-6;
  out.frame_rate_hz = std::round(static_cast<double>(out.frames.size() - 1) / span_s * 1000.0) / 1000.0;
  if (!plausibleFrameRate(out.frame_rate_hz)) {
    error = path + ": a frame rate of " + std::to_string(out.frame_rate_hz) + " Hz from its times (expected " +
            std::to_string(kMinFrameRateHz) + "-" + std::to_string(kMaxFrameRateHz) + " Hz)";
    return false;
  }
  for (std::size_t k = 0; k < out.frames.size(); ++k) {
    out.frames[k].t_us = out.frames.front().t_us + std::llround(static_cast<double>(k) / out.frame_rate_hz * 1e6);
  }
  return true;
}

}  // namespace

bool readTyrexMocap(const std::string& path, TyrexMocap& out, std::string& error) {
  out = TyrexMocap{};
  // A MAT-file is known by its header's version and endian bytes (124-127), whatever its name; the input is
  // opened once and detected on its prefix (a pipe works).
  posix::InputFile in;
  if (!in.open(path, error)) return false;
  const std::span<const std::uint8_t> head = in.peek(128);
  const bool mat = (head.size() == 128 && head[124] == 0 && head[125] == 1) ||
                   std::filesystem::path(path).extension() == ".mat";
  if (!(mat ? readMat(in, out, error) : readCsv(in, out, error))) return false;
  for (const TyrexMocapFrame& f : out.frames) out.dropouts += f.valid ? 0 : 1;
  return true;
}

}  // namespace irbnav::platform::phone
