// `irbnav stream-lags --imu F --truth REF`: how late a phone's accelerometer and gyroscope are behind the
// motion, against a reference on the same clock (tools/nav/stream_lags.hpp; method-notes.md).
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "reference_input.hpp"
#include "irbnav/tools/stream_lags.hpp"

namespace irbnav::tools {

namespace {

struct StreamLagsCliOptions {
  ReferenceInputOptions in;
  double max_lag_ms = 200.0, min_r = 0.5;
  int stencil_frames = 3;
};

int run(const StreamLagsCliOptions& o) {
  std::string err, format;
  std::vector<hal::ImuSample> imu;
  std::vector<ReferencePose> ref;
  if (!readReferenceInput(o.in, imu, ref, format, err)) {
    fmt::print(stderr, "irbnav stream-lags: {}\n", err);
    return 1;
  }
  StreamLagOptions lo;
  lo.max_lag_us = static_cast<hal::DurationUs>(o.max_lag_ms * 1000.0);
  lo.min_r = o.min_r;
  lo.stencil_frames = o.stencil_frames;
  const StreamLags lags = estimateStreamLags(imu, ref, lo);
  fmt::print("irbnav stream-lags: {} ({}), {} IMU samples, against {} ({} frames)\n", fmt::join(o.in.input.files, " "),
             format, imu.size(), o.in.truth, ref.size());
  if (o.in.input.accel_lag_us != 0 || o.in.input.gyro_lag_us != 0) {
    fmt::print("  already taken off: accelerometer {:.1f} ms, gyroscope {:.1f} ms (the lags below are what is left)\n",
               static_cast<double>(o.in.input.accel_lag_us) / 1000.0,
               static_cast<double>(o.in.input.gyro_lag_us) / 1000.0);
  }
  fmt::print("  accelerometer: {}\n  gyroscope:     {}\n", describeLag(lags.accel), describeLag(lags.gyro));
  if (!lags.accel.ok || !lags.gyro.ok) {
    fmt::print(stderr, "irbnav stream-lags: a lag could not be estimated (see above)\n");
    return 1;
  }
  fmt::print("  to take them off: --accel-lag-ms {:.1f} --gyro-lag-ms {:.1f} (replay, table)\n",
             static_cast<double>(o.in.input.accel_lag_us + lags.accel.lag_us) / 1000.0,
             static_cast<double>(o.in.input.gyro_lag_us + lags.gyro.lag_us) / 1000.0);
  return 0;
}

}  // namespace

CommandAction addStreamLagsCommand(CLI::App& app) {
  auto o = std::make_shared<StreamLagsCliOptions>();
  CLI::App* cmd = app.add_subcommand(
      "stream-lags", "How late a phone's accelerometer and gyroscope are behind the motion, against a reference");
  addReferenceInputOptions(cmd, o->in);
  cmd->add_option("--max-lag-ms", o->max_lag_ms, "Search the lags within ± this, ms")
      ->check(finiteRange(5.0, 2000.0))
      ->capture_default_str();
  cmd->add_option("--min-r", o->min_r, "Refuse a lag whose correlation is below this")
      ->check(finiteRange(0.0, 1.0))
      ->capture_default_str();
  addStencilFramesOption(cmd, o->stencil_frames);
  cmd->footer(
      "Signals that do not depend on the frames: |gyro| against the reference's rotation rate, |accel| against\n"
      "|a - g| from the reference's positions. A lag L means a reading stamped t was true at t - L.\n"
      "Exit codes: 0 both lags estimated; 1 unreadable input, or a lag that cannot be trusted (the reason is\n"
      "printed); 2 bad usage.");
  return [o] { return run(*o); };
}

}  // namespace irbnav::tools
