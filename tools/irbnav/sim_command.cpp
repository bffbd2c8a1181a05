// `irbnav sim`: a synthetic handheld walk seen by a simulated sensor, as files (tools/nav/walk_simulator.hpp).
#include <cmath>
#include <memory>
#include <string>

#include <fmt/core.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "fix_options.hpp"
#include "irbnav/core/sensor_error_model.hpp"
#include "irbnav/tools/walk_simulator.hpp"

namespace irbnav::tools {

namespace {

struct SimOptions {
  SimSpec spec;
  FixNoiseOptions noise;
};

int run(SimOptions o) {
  std::string noise_err;
  if (!applyFixNoiseOptions(o.noise, o.spec.fixes, noise_err)) {
    fmt::print(stderr, "irbnav sim: {}\n", noise_err);
    return 1;
  }
  SimResult r;
  std::string err;
  if (!simulateWalk(o.spec, r, err)) {
    fmt::print(stderr, "irbnav sim: {}\n", err);
    return 1;
  }
  fmt::print("irbnav sim: courtyard walk, {} s at {} Hz, sensor {} (seed {})\n", o.spec.duration_s, o.spec.rate_hz,
             o.spec.sensor, o.spec.seed);
  fmt::print("  turn-on bias: accel ({:.4f}, {:.4f}, {:.4f}) m/s², gyro ({:.5f}, {:.5f}, {:.5f}) rad/s\n",
             r.accel_bias_mps2[0], r.accel_bias_mps2[1], r.accel_bias_mps2[2], r.gyro_bias_radps[0],
             r.gyro_bias_radps[1], r.gyro_bias_radps[2]);
  fmt::print("  {}: reference, {} rows\n  {}: IMU CSV, {} samples\n  {}: GX3-35 MIP capture, {} bytes\n"
             "  {}: {} fixes (every {} s, latency {} s)\n",
             r.truth_csv, r.samples, r.imu_csv, r.samples, r.imu_bin, r.mip_bytes, r.fixes_csv, r.fixes,
             o.spec.fixes.interval_s, o.spec.fixes.latency_s);
  return 0;
}

}  // namespace

CommandAction addSimCommand(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  o->spec.fixes.latency_s = 2.0;
  CLI::App* cmd = app.add_subcommand(
      "sim", "Simulate a handheld walk: truth.csv, imu.csv, imu.bin (GX3-35 MIP) and fixes.csv in a folder");
  cmd->add_option("--sensor", o->spec.sensor, "Simulated sensor (docs/phone-formats.md, \"Simulated sensors\")")
      ->check(CLI::IsMember({"gx3-35", "galaxy-s5", "iphone-4"}))
      ->capture_default_str();
  cmd->add_option("--duration", o->spec.duration_s, "Length of the walk, s")
      ->check(finiteRange(1.0, 86'400.0))
      ->capture_default_str();
  cmd->add_option("--rate-hz", o->spec.rate_hz, "IMU rate, Hz (must divide 1,000,000)")
      ->check(finiteRange(1, 10'000))
      ->capture_default_str();
  cmd->add_option("--seed", o->spec.seed, "Random seed of the sensor errors and the fixes")->capture_default_str();
  cmd->add_option("--interval", o->spec.fixes.interval_s, "Seconds between fixes")
      ->check(finiteRange(0.01, 3600.0))
      ->capture_default_str();
  addFixNoiseOptions(cmd, o->spec.fixes, o->noise, false);
  cmd->add_option("--out", o->spec.out_dir, "Folder to write (created if needed)")->required();
  cmd->footer("Exit codes: 0 written; 1 a file could not be written; 2 bad usage.");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
