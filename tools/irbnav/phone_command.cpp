// `irbnav phone FILE [FILE2]`: reads a phone app's recording (docs/phone-formats.md) through the phone reader
// and merge, prints what it held (format, time base, readings, merged samples, everything dropped and why),
// and optionally writes the merged samples as irbnav's own IMU CSV.
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "irbnav/platform/phone/phone_recording_source.hpp"
#include "irbnav/platform/phone/tyrex_recording.hpp"
#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

namespace {

namespace pm = drivers::phone_mems;

struct PhoneOptions {
  std::vector<std::string> files;
  std::string format = "auto";
  std::string platform;
  std::string csv;
  bool tyrex = false;
  bool calibrated_gyro = false;
  bool allow_unsorted = false;
  double max_gap_ms = 100.0;
};

int run(const PhoneOptions& o) {
  platform::phone::PhoneSourceConfig cfg;
  std::string err;
  if (o.tyrex) {
    if (o.files.size() != 1) {
      fmt::print(stderr, "irbnav phone: --tyrex takes one recording folder\n");
      return 2;
    }
    if (!platform::phone::tyrexConfig(o.files[0],
                                      o.calibrated_gyro ? platform::phone::TyrexGyro::kCalibrated
                                                        : platform::phone::TyrexGyro::kRaw,
                                      cfg, err)) {
      fmt::print(stderr, "irbnav phone: {}\n", err);
      return 1;
    }
  } else {
    cfg.files = o.files;
    pm::phoneFormatFromName(o.format, cfg.format);  // validated by the option's check
    if (o.platform == "ios") cfg.platform = pm::PhonePlatform::kIos;
    if (o.platform == "android") cfg.platform = pm::PhonePlatform::kAndroid;
  }
  cfg.allow_unsorted = o.allow_unsorted;
  cfg.max_gap_us = static_cast<std::int64_t>(o.max_gap_ms * 1000.0);
  platform::phone::PhoneRecordingSource src;
  if (!src.open(cfg)) {
    fmt::print(stderr, "irbnav phone: {}\n", src.error());
    return 1;
  }
  TextWriter out;
  if (!o.csv.empty()) {
    if (!out.open(o.csv, err)) {
      fmt::print(stderr, "irbnav phone: {}\n", err);
      return 1;
    }
    writeHeader(out, "", kImuCsvHeader);
  }
  hal::ImuSample s;
  hal::Status st;
  hal::TimeUs first = hal::kTimeUnknownUs, last = hal::kTimeUnknownUs;
  while ((st = src.poll(s)) == hal::Status::kOk) {
    if (first == hal::kTimeUnknownUs) first = s.t_meas_us;
    last = s.t_meas_us;
    if (out.isOpen()) out.line(formatImuRow(s));
    if (out.failed()) break;  // a full disk or a closed pipe: close() reports it
  }
  if (out.isOpen() && !out.close(err)) {
    fmt::print(stderr, "irbnav phone: {}\n", err);
    return 1;
  }
  std::FILE* info = o.csv == "-" ? stderr : stdout;  // with the samples on standard output, the report goes aside
  for (std::size_t i = 0; i < src.files(); ++i) {
    const pm::RowPlan& p = src.plan(i);
    fmt::print(info, "{}: {}{}{}, time base: {}\n", cfg.files[i], o.tyrex ? "tyrex" : pm::phoneFormatName(p.format),
               p.accel.present ? ", accelerometer" : "", p.gyro.present ? ", gyroscope" : "", p.time_base);
  }
  const auto& m = src.merged();
  const auto& c = src.counters();
  fmt::print(info, "lines {} ({} blank); readings: {} accelerometer, {} gyroscope; {} sensor fields with no value\n", c.lines,
             c.blank_lines, m.accel_in, m.gyro_in, c.no_value);
  fmt::print(info, "dropped: {} duplicate and {} backwards accelerometer, {} duplicate and {} backwards gyroscope, {} "
             "unsorted rows, {} gyroscope readings without an accelerometer bracket, {} overflow\n",
             m.accel_duplicates, m.accel_backwards, m.gyro_duplicates, m.gyro_backwards, c.unsorted_dropped,
             m.unmatched_gyro, m.overflow);
  fmt::print(info, "{}\n", implausibleReadingsText(m, src.mergerLimits()));
  fmt::print(info, "gaps over {:.0f} ms: {} accelerometer, {} gyroscope\n", o.max_gap_ms, m.accel_gaps, m.gyro_gaps);
  fmt::print(info, "merged: {} IMU samples ({} with the accelerometer interpolated)", m.imu_out, m.interpolated);
  if (m.imu_out > 1) {
    const double span = hal::durationToSeconds(last - first);
    fmt::print(info, ", {:.3f} s, {:.1f} Hz", span, static_cast<double>(m.imu_out - 1) / span);
  }
  fmt::print(info, "\n");
  if (!o.csv.empty()) fmt::print(info, "IMU CSV: {}\n", o.csv);
  if (st == hal::Status::kIoError) {
    fmt::print(stderr, "irbnav phone: {}\n", src.error());
    return 1;
  }
  if (m.imu_out == 0) {
    fmt::print(stderr, "irbnav phone: no IMU sample: the recording needs both an accelerometer and a gyroscope\n");
    return 1;
  }
  return 0;
}

}  // namespace

CommandAction addPhoneCommand(CLI::App& app) {
  auto o = std::make_shared<PhoneOptions>();
  CLI::App* cmd = app.add_subcommand(
      "phone", "Read a phone app's recording (AndroSensor, SensorLog, Sensor Logger, phyphox, irbnav CSV, Tyrex)");
  cmd->add_option("files", o->files, "The recording; for Sensor Logger the accelerometer and gyroscope files; with "
                                     "--tyrex the recording's folder")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--format", o->format, "Override the detection")
      ->check(CLI::IsMember({"auto", "irbnav", "androsensor", "sensorlog", "sensorlogger", "phyphox"}))
      ->capture_default_str();
  cmd->add_option("--platform", o->platform, "Sensor Logger's platform when no Metadata.csv says it")
      ->check(CLI::IsMember({"ios", "android"}));
  cmd->add_flag("--tyrex", o->tyrex, "The argument is a Tyrex recording folder (time-aligned to its motion capture)");
  cmd->add_flag("--calibrated-gyro", o->calibrated_gyro, "Tyrex Android: use gyroscope-calibrated.txt");
  cmd->add_flag("--allow-unsorted", o->allow_unsorted, "Drop and count rows whose time goes backwards");
  cmd->add_option("--max-gap-ms", o->max_gap_ms, "No interpolation across a longer accelerometer step")
      ->check(finiteRange(1.0, 10'000.0))
      ->capture_default_str();
  cmd->add_option("--csv", o->csv, "Write the merged samples as irbnav IMU CSV (t_s,ax_mps2,...,gz_radps)");
  cmd->footer("Exit code 0 with merged samples, 1 on unreadable input or none merged, 2 on bad usage.");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
