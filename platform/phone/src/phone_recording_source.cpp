#include "irbnav/platform/phone/phone_recording_source.hpp"

#include <cerrno>
#include <cstring>
#include <array>
#include <filesystem>
#include <fstream>

namespace irbnav::platform::phone {

namespace pm = drivers::phone_mems;

namespace {

constexpr std::size_t kMaxLineBytes = 1 << 16;

// "column 3 'az_mps2'" (or "column 3" in a file without a header).
std::string columnText(const std::vector<std::string>& header, int col) {
  std::string s = "column " + std::to_string(col + 1);
  if (col >= 0 && static_cast<std::size_t>(col) < header.size()) {
    s += " '" + posix::printableText(header[static_cast<std::size_t>(col)]) + "'";
  }
  return s;
}

// Sensor Logger's Metadata.csv beside a file names the platform ("android" / "ios").
pm::PhonePlatform platformFromMetadata(const std::string& file) {
  const std::filesystem::path meta = std::filesystem::path(file).parent_path() / "Metadata.csv";
  std::ifstream in(meta);
  std::string header, row;
  if (!std::getline(in, header) || !std::getline(in, row)) return pm::PhonePlatform::kUnknown;
  pm::FieldSplit h, r;
  pm::splitFields(header, ',', h);
  pm::splitFields(row, ',', r);
  for (std::size_t i = 0; i < h.count && i < r.count; ++i) {
    if (h.fields[i] == "platform") {
      if (r.fields[i] == "android") return pm::PhonePlatform::kAndroid;
      if (r.fields[i] == "ios") return pm::PhonePlatform::kIos;
    }
  }
  return pm::PhonePlatform::kUnknown;
}

}  // namespace

struct PhoneRecordingSource::File {
  std::string path;
  std::unique_ptr<posix::InputFile> in;
  pm::RowPlan plan{};
  std::vector<std::string> header;
  std::uint64_t line = 1;  // the header
  std::string line_buf;     // reused for every line: reading allocates nothing once it has grown
  // At most two readings per row wait here (a row holds at most one per sensor).
  std::array<pm::SensorSample, 2> pending{};
  std::size_t pending_count = 0, pending_head = 0;
  bool hasPending() const { return pending_count > 0; }
  const pm::SensorSample& front() const { return pending[pending_head]; }
  void popFront() {
    pending_head = (pending_head + 1) % pending.size();
    --pending_count;
  }
  void pushBack(const pm::SensorSample& x) {
    pending[(pending_head + pending_count) % pending.size()] = x;
    ++pending_count;
  }
  std::int64_t last_t_us[2] = {INT64_MIN, INT64_MIN};
  bool eof = false;
};

PhoneRecordingSource::PhoneRecordingSource() = default;
PhoneRecordingSource::~PhoneRecordingSource() = default;

std::size_t PhoneRecordingSource::files() const { return files_.size(); }
const pm::RowPlan& PhoneRecordingSource::plan(std::size_t i) const { return files_.at(i)->plan; }

bool PhoneRecordingSource::open(const PhoneSourceConfig& config) { return open(config, nullptr); }

std::uint64_t PhoneRecordingSource::sizeBytes() const {
  std::uint64_t n = 0;
  for (const auto& f : files_) n += f->in->size();
  return n;
}

bool PhoneRecordingSource::open(const PhoneSourceConfig& config, std::unique_ptr<posix::InputFile> first) {
  config_ = config;
  merger_ = pm::ImuStreamMerger(config.max_gap_us);
  if (config.files.empty() || config.files.size() > 2) {
    error_ = "give one recording, or Sensor Logger's accelerometer and gyroscope files";
    return false;
  }
  for (const std::string& path : config.files) {
    auto f = std::make_unique<File>();
    f->path = path;
    f->line_buf.reserve(4096);  // longer lines grow it once; kMaxLineBytes bounds it
    if (files_.empty() && first != nullptr) {
      f->in = std::move(first);
    } else {
      f->in = std::make_unique<posix::InputFile>();
      if (!f->in->open(path, error_)) return false;
    }
    if (!config.plans.empty()) {
      if (config.plans.size() != config.files.size()) {
        error_ = "one row plan per file is needed for header-less recordings";
        return false;
      }
      f->plan = config.plans[files_.size()];
      f->line = 0;
    } else {
      // '#' comment lines before the header are skipped (irbnav's own IMU CSV writes its provenance there).
      std::string header;
      std::uint64_t header_line = 0;
      bool have_header = false;
      for (;;) {
        const posix::InputFile::Line l = f->in->readLine(header, kMaxLineBytes);
        if (l == posix::InputFile::Line::kEnd) break;
        ++header_line;
        if (l == posix::InputFile::Line::kError) {
          error_ = f->in->error();
          return false;
        }
        if (l == posix::InputFile::Line::kTooLong) {
          error_ = path + ":" + std::to_string(header_line) + ": a line of more than " + std::to_string(kMaxLineBytes) +
                   " bytes (expected a header line)";
          return false;
        }
        const std::string_view t = pm::trimLine(header);
        if (t.empty() || t.front() != '#') {
          have_header = true;
          break;
        }
      }
      if (!have_header) {
        error_ = header_line == 0 ? path + ": the file is empty (expected a header line)"
                                  : path + ":" + std::to_string(header_line + 1) +
                                        ": no header line after the comments (the file ends there)";
        return false;
      }
      f->line = header_line;
      const std::string at = path + ":" + std::to_string(header_line) + ": ";
      pm::PlanRequest req;
      req.format = config.format;
      req.platform = config.platform;
      const std::string file_name = std::filesystem::path(path).filename().string();
      req.file_name = file_name;
      if (req.platform == pm::PhonePlatform::kUnknown) req.platform = platformFromMetadata(path);
      const pm::PlanResult r = pm::planFor(header, req);
      switch (r.status) {
        case pm::PlanStatus::kOk: break;
        case pm::PlanStatus::kUnknownFormat:
          error_ = at + "not a recognised phone recording (tried " + r.tried + "; give --format)";
          return false;
        case pm::PlanStatus::kMissingColumn:
          error_ = at + pm::phoneFormatName(r.plan.format) + " header without the column '" +
                   std::string(r.missing) + "'";
          return false;
        case pm::PlanStatus::kNeedPlatform:
          error_ = path + ": Sensor Logger's uncalibrated accelerometer is in g on iOS and m/s² on Android, and no "
                          "Metadata.csv beside it says which: give --platform ios|android";
          return false;
        case pm::PlanStatus::kLinearOnly: break;
      }
      f->plan = r.plan;
      pm::FieldSplit h;
      pm::splitFields(header, f->plan.separator, h);
      if (h.too_many) {
        error_ = at + "more than " + std::to_string(pm::kMaxFields) + " columns in the header";
        return false;
      }
      for (std::size_t i = 0; i < h.count; ++i) f->header.emplace_back(h.fields[i]);
    }
    if ((f->plan.accel.present && f->plan.accel.linear)) {
      error_ = path + ": its accelerometer column has gravity removed (linear acceleration), not a specific "
                      "force: record the accelerometer with gravity (phyphox 'Acceleration with g', Sensor "
                      "Logger TotalAcceleration or AccelerometerUncalibrated)";
      return false;
    }
    if (files_.empty()) merger_.setLimits(pm::imuLimitsOf(f->plan.format, config.range_margin));
    files_.push_back(std::move(f));
  }
  return true;
}

bool PhoneRecordingSource::readNext(File& f) {
  std::string& line = f.line_buf;
  while (!f.hasPending()) {
    const posix::InputFile::Line l = f.in->readLine(line, kMaxLineBytes);
    if (l == posix::InputFile::Line::kEnd) {
      f.eof = true;
      return false;
    }
    ++f.line;
    ++counters_.lines;
    counters_.bytes = 0;
    for (const auto& g : files_) counters_.bytes += g->in->consumed();
    if (l == posix::InputFile::Line::kError) {
      error_ = f.in->error();
      failed_ = true;
      return false;
    }
    if (l == posix::InputFile::Line::kTooLong) {
      error_ = f.path + ":" + std::to_string(f.line) + ": a line of more than " + std::to_string(kMaxLineBytes) +
               " bytes (expected at most " + std::to_string(kMaxLineBytes) + ")";
      failed_ = true;
      return false;
    }
    const pm::RowResult r = pm::decodeRow(f.plan, line);
    if (r.status != pm::RowStatus::kBlank && !f.header.empty() && (r.too_many_fields || r.fields > f.header.size())) {
      // A data row wider than its header is not a row of this file (a stray separator, two rows run
      // together): an error naming the line, as irbnav's own files' reader does. (Rows may be shorter: the
      // apps leave trailing sensors empty.)
      error_ = f.path + ":" + std::to_string(f.line) + ": " +
               (r.too_many_fields ? "more than " + std::to_string(pm::kMaxFields) : std::to_string(r.fields)) +
               " fields, expected at most " + std::to_string(f.header.size()) + " (the header's columns)";
      failed_ = true;
      return false;
    }
    if (r.status == pm::RowStatus::kBlank) {
      ++counters_.blank_lines;
      continue;
    }
    if (r.status != pm::RowStatus::kOk) {
      error_ = f.path + ":" + std::to_string(f.line) + ": " + columnText(f.header, r.error.column) + ": expected " +
               r.error.expected + ", found '" + posix::printableText(r.error.found) + "'";
      failed_ = true;
      return false;
    }
    counters_.no_value += r.no_value;
    for (std::size_t i = 0; i < r.count; ++i) {
      const pm::SensorSample& s = r.samples[i];
      const int k = s.sensor == pm::PhoneSensor::kAccelerometer ? 0 : 1;
      if (s.t_us < f.last_t_us[k]) {
        const pm::Channel& c = k == 0 ? f.plan.accel : f.plan.gyro;
        if (!config_.allow_unsorted) {
          error_ = f.path + ":" + std::to_string(f.line) + ": " + columnText(f.header, c.time_col) +
                   ": expected a time at or after the previous row's (" +
                   std::to_string(f.last_t_us[k]) + " µs), found " + std::to_string(s.t_us) +
                   " µs (unsorted file; --allow-unsorted drops and counts such rows)";
          failed_ = true;
          return false;
        }
        ++counters_.unsorted_dropped;
        continue;
      }
      f.last_t_us[k] = s.t_us;
      pm::SensorSample b = s;
      b.t_us += config_.time_offset_us - (k == 0 ? config_.accel_lag_us : config_.gyro_lag_us);
      const auto& r = config_.r_body_phone;
      for (std::size_t i = 0; i < 3; ++i) b.v[i] = r[3 * i] * s.v[0] + r[3 * i + 1] * s.v[1] + r[3 * i + 2] * s.v[2];
      f.pushBack(b);
    }
  }
  return true;
}

bool PhoneRecordingSource::feedOne() {
  File* best = nullptr;
  for (auto& f : files_) {
    if (!f->hasPending() && !f->eof && !readNext(*f) && failed_) return false;
    if (f->hasPending() && (best == nullptr || f->front().t_us < best->front().t_us)) best = f.get();
  }
  if (best == nullptr) return false;
  merger_.push(best->front());
  best->popFront();
  return true;
}

hal::Status PhoneRecordingSource::poll(hal::ImuSample& out) {
  if (failed_) return hal::Status::kIoError;
  for (;;) {
    if (merger_.pop(out)) return hal::Status::kOk;
    if (finished_) return hal::Status::kDisconnected;
    if (!feedOne()) {
      if (failed_) return hal::Status::kIoError;
      merger_.finish();
      finished_ = true;
    }
  }
}

}  // namespace irbnav::platform::phone
