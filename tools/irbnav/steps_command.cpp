// `irbnav steps --imu F [--truth REF] [--out STEPS.csv]`: the walker's steps detected from a recording's
// accelerometer (core/step_detector.hpp; docs/eskf.md, "Steps"), their cadence, and with a reference of the
// phone the comparison with its vertical bounces (tools/nav/step_count.hpp).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "stream_lag_options.hpp"
#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/step_count.hpp"

namespace irbnav::tools {

namespace {

struct StepsCliOptions {
  InputOptions input;
  std::string truth;
  std::string out;
};

bool writeSteps(const std::string& path, const std::vector<hal::TimeUs>& steps, std::string& err) {
  TextWriter w;
  if (!w.open(path, err)) return false;
  w.line("# irbnav steps: each step's time (its bounce's peak) and the interval since the previous step");
  w.line("t_s,interval_s");
  for (std::size_t i = 0; i < steps.size() && !w.failed(); ++i) {
    const double t = hal::durationToSeconds(steps[i]);
    w.line(i == 0 ? fmt::format("{:.3f},", t)
                  : fmt::format("{:.3f},{:.3f}", t, hal::durationToSeconds(steps[i] - steps[i - 1])));
  }
  return w.close(err);
}

int run(const StepsCliOptions& o) {
  std::string err;
  std::vector<hal::ImuSample> imu;
  std::unique_ptr<ImuInput> in = openImuInput(o.input, err);
  if (!in || !readRateSamples(*in, imu, err)) {
    fmt::print(stderr, "irbnav steps: {}\n", err);
    return 1;
  }
  std::vector<ReferencePose> ref;
  if (!o.truth.empty() && !readReference(o.truth, ref, err)) {
    fmt::print(stderr, "irbnav steps: {}\n", err);
    return 1;
  }
  if (imu.size() < 2) {
    fmt::print(stderr, "irbnav steps: {}: fewer than two samples\n", fmt::join(o.input.files, " "));
    return 1;
  }
  const StepCountOptions so;
  const std::vector<hal::TimeUs> steps = detectSteps(imu, so.detector);
  std::FILE* report = reportStream({o.out});
  const double span_s = hal::durationToSeconds(imu.back().t_meas_us - imu.front().t_meas_us);
  fmt::print(report, "irbnav steps: {} ({}), {} samples over {:.1f} s: {} steps, {:.2f} per second\n",
             fmt::join(o.input.files, " "), in->formatName(), imu.size(), span_s, steps.size(),
             span_s > 0.0 ? static_cast<double>(steps.size()) / span_s : 0.0);
  if (!ref.empty()) {
    const StepComparison c = compareSteps(steps, ref, so);
    fmt::print(report,
               "  against {} (its vertical bounces, {} stretches without dropouts, {:.1f} s compared): {} steps "
               "detected, {} in the reference ({:.2f} and {:.2f} per second); {} of the detected within {:.2f} s "
               "of a reference step\n",
               o.truth, c.stretches, c.compared_s, c.imu_steps, c.reference_steps, c.imu_cadence_hz,
               c.reference_cadence_hz, c.matched, so.match_s);
    const SpeedFromSteps v = speedFromSteps(imu, ref, so);
    fmt::print(report,
               "  the reference's speed over 1 s ({} points): {:.2f} m/s median; about it rms {:.3f} m/s, about "
               "{:.2f} m a step x the cadence (the best fit) rms {:.3f} m/s\n",
               v.points, v.median_speed_mps, v.rms_about_median_mps, v.step_length_m, v.rms_about_steps_mps);
  }
  if (!o.out.empty() && !writeSteps(o.out, steps, err)) {
    fmt::print(stderr, "irbnav steps: {}\n", err);
    return 1;
  }
  return 0;
}

}  // namespace

CommandAction addStepsCommand(CLI::App& app) {
  auto o = std::make_shared<StepsCliOptions>();
  CLI::App* cmd = app.add_subcommand("steps", "The walker's steps and cadence from a recording's accelerometer");
  cmd->add_option("--imu", o->input.files, "The recording (Sensor Logger: its two files)")->required()->expected(1, 2);
  cmd->add_option("--format", o->input.format, "The recording's format")
      ->check(CLI::IsMember(inputFormatNames()))
      ->capture_default_str();
  addStreamLagOptions(cmd, o->input);
  cmd->add_option("--truth", o->truth,
                  "A reference trajectory of the phone on the recording's clock (e.g. import-tyrex's): compare "
                  "the steps with its vertical bounces");
  cmd->add_option("--out", o->out, "Write each step's time and interval (CSV; - for standard output)");
  cmd->footer(
      "A step is a bounce of the specific force's magnitude above its 1 s mean, higher than 0.6 m/s^2 and than\n"
      "its rms, at least 0.35 s after the previous one (docs/eskf.md, \"Steps\"). A phone swinging in the hand\n"
      "bounces once a swing: its steps are the swings. Exit codes: 0 done; 1 unreadable input or a failed\n"
      "write; 2 bad usage.");
  return [o] { return run(*o); };
}

}  // namespace irbnav::tools
