// `irbnav import-tyrex RUN_DIR MOCAP --out DIR`: a Tyrex walk as irbnav IMU CSV and reference
// (tools/nav/tyrex_import.hpp).
#include <memory>
#include <string>

#include <fmt/core.h>

#include "commands.hpp"
#include "irbnav/tools/tyrex_import.hpp"

namespace irbnav::tools {

namespace {

struct ImportOptions {
  std::string run_dir, mocap, out;
  bool calibrated_gyro = false;
  std::string stream_lags = "none";
};

int run(const ImportOptions& o) {
  TyrexImport r;
  std::string err;
  if (!importTyrex(o.run_dir, o.mocap, o.out,
                   o.calibrated_gyro ? platform::phone::TyrexGyro::kCalibrated : platform::phone::TyrexGyro::kRaw, r,
                   err, o.stream_lags == "estimate")) {
    fmt::print(stderr, "irbnav import-tyrex: {}\n", err);
    return 1;
  }
  fmt::print("irbnav import-tyrex: {}\n", o.run_dir);
  fmt::print("  {}: {} IMU samples, {:.3f} s to {:.3f} s on the motion-capture time base\n", r.imu_csv, r.imu_samples,
             r.imu_first_s, r.imu_last_s);
  fmt::print("  {}: {} frames of '{}' ({} dropouts left out), to {:.3f} s\n", r.truth_csv,
             r.mocap_frames - r.dropouts, r.body, r.dropouts, r.truth_last_s);
  if (r.lags_estimated) {
    fmt::print("  stream lags taken off: accelerometer {}; gyroscope {}\n", describeLag(r.lags.accel),
               describeLag(r.lags.gyro));
  }
  return 0;
}

}  // namespace

CommandAction addImportTyrexCommand(CLI::App& app) {
  auto o = std::make_shared<ImportOptions>();
  CLI::App* cmd = app.add_subcommand("import-tyrex", "Import a Tyrex walk (phone + motion capture) as imu.csv and truth.csv");
  cmd->add_option("run_dir", o->run_dir, "The recording's folder (tyrex/ios/... or tyrex/android/...)")->required();
  cmd->add_option("mocap", o->mocap, "Its Qualisys export: the .mat, or the derived qualisys-csv/*.csv")->required();
  cmd->add_option("--out", o->out, "Folder to write")->required();
  cmd->add_flag("--calibrated-gyro", o->calibrated_gyro, "Android: gyroscope-calibrated.txt instead of the raw one");
  cmd->add_option("--stream-lags", o->stream_lags,
                  "none: the recording's own alignment; estimate: each stream's lag behind the motion capture "
                  "estimated and taken off (see stream-lags)")
      ->check(CLI::IsMember({"none", "estimate"}))
      ->capture_default_str();
  cmd->footer("Exit codes: 0 written; 1 unreadable input, a lag that cannot be estimated, or a write failure; 2 bad "
              "usage.");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
