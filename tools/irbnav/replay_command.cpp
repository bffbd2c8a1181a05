// `irbnav replay`: a recording with late fixes through the navigator in its timed loop on the virtual
// clock, writing what the rig would have shown live (docs/formats.md, "Trajectory out").
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "trajectory_format_option.hpp"
#include "finite_range.hpp"
#include "commands.hpp"
#include "stream_lag_options.hpp"
#include "filter_options.hpp"
#include "plausibility_options.hpp"
#include "progress.hpp"
#include "irbnav/platform/posix/process_stats.hpp"
#include "irbnav/tools/imu_denoise.hpp"
#include "irbnav/tools/replay_runner.hpp"

namespace irbnav::tools {

namespace {

struct ReplayOptions {
  std::vector<std::string> imu;
  std::string format = "auto";
  std::string fixes;
  std::string bias = "on";
  std::string drift = "fixes";
  std::string denoise = "none";
  std::string method = "dabove";
  std::string scalar = "double";
  std::string out;
  std::string out_format = "auto";
  double horizon_s = 30.0;
  std::uint64_t budget_steps = 20'000;
  bool increments = false;
  bool quiet = false;
  FilterOptions filter;
  InputOptions lags;  ///< Its stream lags only (--accel-lag-ms, --gyro-lag-ms).
  PlausibilityOptions limits;
};

int run(const ReplayOptions& o) {
  std::string err;
  if (const std::string why = leverArmMethodError(o.filter, o.method); !why.empty()) {
    fmt::print(stderr, "irbnav replay: {}\n", why);
    return 2;
  }
  core::dsp::DenoiseConfig denoise;
  const bool denoising = parseDenoiseSpec(o.denoise, denoise, err);
  if (!err.empty()) {
    fmt::print(stderr, "irbnav replay: {}\n", err);
    return 2;
  }
  std::vector<hal::AbsoluteFix> fixes;
  if (!readFixes(o.fixes, fixes, err, fixLimits(o.limits))) {
    fmt::print(stderr, "irbnav replay: {}\n", err);
    return 1;
  }
  InputOptions in_opts{o.imu, o.format, o.increments, o.lags.accel_lag_us, o.lags.gyro_lag_us, o.limits.range_margin};
  std::unique_ptr<ImuInput> input = openImuInput(in_opts, err);
  if (!input) {
    fmt::print(stderr, "irbnav replay: {}\n", err);
    return 1;
  }
  ReplayConfig cfg;
  replayMethodFromName(o.method, cfg.method);
  cfg.nav.bias = o.bias == "on" ? core::BiasMode::kOn : core::BiasMode::kOff;
  cfg.nav.drift = o.drift == "fixes" ? core::DriftMode::kFixes
                                     : (o.drift == "device" ? core::DriftMode::kDevice : core::DriftMode::kOff);
  cfg.loop.budget_replay_steps = o.budget_steps;
  cfg.horizon_us = hal::secondsToDuration(o.horizon_s);
  cfg.fix_limits = fixLimits(o.limits);
  cfg.use_float = o.scalar == "float";
  cfg.filter = filterConfig(o.filter);
  ReplayRunner runner(cfg, fixes);
  TrajectoryFormat out_format = TrajectoryFormat::kIrbnav;
  trajectoryFormatFromName(o.out_format, o.out, out_format);  // the option's check admits the names only
  TextWriter out;
  if (!o.out.empty()) {
    if (!out.open(o.out, err)) {
      fmt::print(stderr, "irbnav replay: {}\n", err);
      return 1;
    }
    const std::string comment =
                fmt::format("irbnav {} replay: imu {} ({}), fixes {}, method {}, bias {}, drift {}, denoise {}, "
                            "scalar {}{}\ntimes: seconds on the IMU's time base{}",
                            IRBNAV_VERSION, fmt::join(o.imu, " "), input->formatName(), o.fixes, o.method, o.bias,
                            o.drift, o.denoise, o.scalar,
                            o.filter.lever_arm_m.size() == 3
                                ? fmt::format("\nposition: the fixes' reference point, {:.4f},{:.4f},{:.4f} m from "
                                              "the IMU in its frame (--lever-arm-m)",
                                              o.filter.lever_arm_m[0], o.filter.lever_arm_m[1], o.filter.lever_arm_m[2])
                                : std::string(),
                            input->formatName() == "mip"
                                ? " (the GX3-35's internal timestamp, unwrapped, 0 at the capture's first AHRS packet)"
                                : in_opts.accel_lag_us != 0 || in_opts.gyro_lag_us != 0
                                      ? fmt::format(", with stream lags taken off: accelerometer {:.1f} ms, gyroscope "
                                                    "{:.1f} ms", static_cast<double>(in_opts.accel_lag_us) / 1000.0,
                                                    static_cast<double>(in_opts.gyro_lag_us) / 1000.0)
                                      : std::string());
    if (out_format == TrajectoryFormat::kTum) {
      writeTumHeader(out, comment);
    } else {
      writeHeader(out, comment, kTrajectoryHeader);
    }
  }
  // --denoise: the whole recording is read and denoised first (offline, as the paper did: imu_denoise.hpp).
  std::vector<InputEvent> events;
  std::unique_ptr<ImuInput> memory;
  ImuInput* source = input.get();
  if (denoising) {
    if (!readAllEvents(*input, events, err) || !denoiseEvents(events, denoise, err)) {
      fmt::print(stderr, "irbnav replay: {}\n", err);
      return 1;
    }
    memory = std::make_unique<MemoryImuInput>(events, input->formatName());
    source = memory.get();
  }
  Progress bar("replay", !o.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = replayInput(*source, runner, &out, nullptr,
                              [&](std::uint64_t d, std::uint64_t t) { bar.update(d, t); }, err, out_format);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bar.done();
  std::string close_err;
  const bool closed = out.close(close_err);
  const ReplaySummary s = runner.summary();
  // With the trajectory on standard output (--out -), standard output carries the data only.
  std::FILE* info = o.out == "-" ? stderr : stdout;
  fmt::print(info, "irbnav replay: {} ({}), {} fixes, method {}{}\n", fmt::join(o.imu, " "), input->formatName(),
             fixes.size(), o.method,
             denoising ? fmt::format(", denoise {} (the whole recording, offline)", o.denoise) : std::string());
  for (const std::string& line : input->report()) fmt::print(info, "  {}\n", line);
  for (const std::string& line : summaryLines(s, wall_s)) fmt::print(info, "  {}\n", line);
  fmt::print(info, "  peak memory {:.1f} MiB (resident), CPU {:.3f} s\n",
             static_cast<double>(platform::posix::peakResidentBytes()) / (1024.0 * 1024.0),
             platform::posix::cpuSeconds());
  if (!o.out.empty() && o.out != "-") fmt::print(info, "  trajectory: {}\n", o.out);
  if (!ok) {
    fmt::print(stderr, "irbnav replay: {}\n", err);
    return 1;
  }
  if (!closed) {
    fmt::print(stderr, "irbnav replay: {}\n", close_err);
    return 1;
  }
  if (s.samples == 0 && s.samples_untimed > 0) {
    fmt::print(stderr, "irbnav replay: {}: its {} IMU samples have no usable time ({})\n", fmt::join(o.imu, ", "),
               s.samples_untimed,
               input->formatName() == "mip" ? "the AHRS packets lack the internal timestamp 0x0E and a raw capture "
                                              "has no receive times: stream 0x0E, or capture timestamped (.irbcap)"
                                            : "times unknown, or none after the first");
    return 1;
  }
  if (s.samples == 0) {
    fmt::print(stderr, "irbnav replay: {}: no IMU sample in it, read as {} ({}; the counts above say what was read "
                       "and dropped)\n",
               fmt::join(o.imu, ", "), input->formatName(),
               input->formatName() == "mip" ? "expected MIP packets starting 75 65 with valid checksums, holding "
                                              "the accelerometer and gyro or their increments"
                                            : "expected rows with both an accelerometer and a gyroscope reading");
    return 1;
  }
  if (cfg.method == ReplayMethod::kImu && cfg.nav.drift == core::DriftMode::kDevice && s.device_attitudes == 0) {
    fmt::print(stderr, "irbnav replay: --drift device needs the device's attitude (a GX3-35 capture with the "
                       "quaternion or orientation matrix); this input has none\n");
    return 1;
  }
  return 0;
}

}  // namespace

CommandAction addReplayCommand(CLI::App& app) {
  auto o = std::make_shared<ReplayOptions>();
  CLI::App* cmd = app.add_subcommand(
      "replay", "Replay an IMU recording with late fixes and write what the rig would have shown live");
  cmd->add_option("--imu", o->imu, "The IMU recording (Sensor Logger: its accelerometer and gyroscope files)")
      ->required()
      ->expected(1, 2);
  cmd->add_option("--format", o->format, "The recording's format")
      ->check(CLI::IsMember(inputFormatNames()))
      ->capture_default_str();
  addStreamLagOptions(cmd, o->lags);
  cmd->add_option("--fixes", o->fixes, "Fixes CSV (docs/formats.md)")->required();
  cmd->add_option("--method", o->method, "dabove (or imu): the paper's method; eskf: the error-state filter; eskf-ped: with pedestrian constraints; hold, constant-velocity: baselines without the IMU")
      ->check(CLI::IsMember({"dabove", "imu", "eskf", "eskf-ped", "hold", "constant-velocity"}))
      ->capture_default_str();
  addFilterOptions(cmd, o->filter);
  cmd->add_option("--bias", o->bias, "Estimate the accelerometer bias from the last three fixes")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  cmd->add_option("--drift", o->drift, "Gyro drift from the fixes' attitudes, from the device's AHRS, or none")
      ->check(CLI::IsMember({"fixes", "device", "off"}))
      ->capture_default_str();
  cmd->add_option("--denoise", o->denoise,
                  "Wavelet denoising of the whole recording first (offline, as the paper): none or dbN:L, e.g. db4:7")
      ->capture_default_str();
  cmd->add_option("--scalar", o->scalar, "The core's scalar: double, or float as on the firmware")
      ->check(CLI::IsMember({"double", "float"}))
      ->capture_default_str();
  cmd->add_option("--out", o->out, "Trajectory to write (- for standard output: the summary then goes to standard error)");
  addTrajectoryFormatOption(cmd, "--out-format", o->out_format,
                            "The trajectory's form: irbnav (CSV, every row, docs/formats.md), tum (t x y z qx qy qz "
                            "qw, the rows with a position), auto (tum when --out ends in .tum)");
  cmd->add_option("--horizon-s", o->horizon_s, "Longest fix latency accepted, s")
      ->check(finiteRange(0.1, 600.0))
      ->capture_default_str();
  cmd->add_option("--budget-steps", o->budget_steps, "Strapdown steps one loop step may spend on a replay")
      ->check(finiteRange(std::uint64_t{1}, std::uint64_t{100'000'000}))
      ->capture_default_str();
  cmd->add_flag("--increments", o->increments, "GX3-35: integrate delta theta / delta velocity when present");
  addPlausibilityOptions(cmd, o->limits);
  cmd->add_flag("--quiet", o->quiet, "No progress bar");
  cmd->footer("Exit codes: 0 done; 1 unreadable input, a write failure, or no sample; 2 bad usage.\n"
              "A fix becomes visible at its t_arrival on the IMU's clock. The summary counts every fix applied\n"
              "and every one rejected, by reason.");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
