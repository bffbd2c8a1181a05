// `irbnav demo`: the README's main job. A simulated handheld walk with a GX3-35 (sim), its MIP capture
// replayed with late fixes through the driver and the navigator (replay), measured (eval), then the paper's
// tables and the no-IMU baselines (table). No input files; a few seconds.
#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "irbnav/tools/paper_tables.hpp"
#include "irbnav/tools/walk_simulator.hpp"

namespace irbnav::tools {

namespace {

struct DemoOptions {
  std::string out;
  std::string sensor = "gx3-35";
  double duration_s = 180.0;
  double latency_s = 2.0;
  double sigma_pos_m = 0.0;
  std::uint64_t seed = 1;
};

int run(const DemoOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::string dir =
      o.out.empty() ? (std::filesystem::temp_directory_path() / fmt::format("irbnav-demo-{}", o.seed)).string() : o.out;
  fmt::print("irbnav demo: a {:.0f} s handheld walk with a simulated {}, fixes every 1 s arriving {} s late.\n\n",
             o.duration_s, o.sensor, o.latency_s);
  // 1. Simulate.
  SimSpec sim;
  sim.sensor = o.sensor;
  sim.duration_s = o.duration_s;
  sim.seed = o.seed;
  sim.out_dir = dir;
  sim.fixes.interval_s = 1.0;
  sim.fixes.latency_s = o.latency_s;
  sim.fixes.sigma_pos_m = o.sigma_pos_m;
  SimResult sr;
  std::string err;
  if (!simulateWalk(sim, sr, err)) {
    fmt::print(stderr, "irbnav demo: {}\n", err);
    return 1;
  }
  fmt::print("1. sim: {} samples at 100 Hz; {} ({} bytes of MIP), {} fixes; files in {}\n", sr.samples, sr.imu_bin,
             sr.mip_bytes, sr.fixes, dir);
  // 2. Replay the MIP capture with the late fixes.
  std::vector<hal::AbsoluteFix> fixes;
  if (!readFixes(sr.fixes_csv, fixes, err)) {
    fmt::print(stderr, "irbnav demo: {}\n", err);
    return 1;
  }
  std::unique_ptr<ImuInput> in = openImuInput(InputOptions{{sr.imu_bin}, "mip", false}, err);
  if (!in) {
    fmt::print(stderr, "irbnav demo: {}\n", err);
    return 1;
  }
  ReplayRunner runner(ReplayConfig{}, fixes);
  TextWriter traj;
  const std::string traj_path = (std::filesystem::path(dir) / "traj.csv").string();
  if (!traj.open(traj_path, err)) {
    fmt::print(stderr, "irbnav demo: {}\n", err);
    return 1;
  }
  writeHeader(traj, "irbnav demo replay of imu.bin with fixes.csv", kTrajectoryHeader);
  std::vector<TrajectoryRow> rows;
  const auto r0 = std::chrono::steady_clock::now();
  if (!replayInput(*in, runner, &traj, &rows, nullptr, err) || !traj.close(err)) {
    fmt::print(stderr, "irbnav demo: {}\n", err);
    return 1;
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
  fmt::print("2. replay: the capture through the GX3-35 driver, the navigator in its timed loop; {}\n", traj_path);
  for (const std::string& l : in->report()) fmt::print("     {}\n", l);
  for (const std::string& l : summaryLines(runner.summary(), wall_s)) fmt::print("     {}\n", l);
  // 3. Measure.
  std::vector<ReferencePose> truth;
  EvalResult ev;
  if (!readReference(sr.truth_csv, truth, err) || !evaluate(truth, rows, truth.front().t_us, ev, err)) {
    fmt::print(stderr, "irbnav demo: {}\n", err);
    return 1;
  }
  fmt::print("3. eval: 2D error mean {:.3f} m, 67 % {:.3f} m, 95 % {:.3f} m over {} rows (E {:.3f}/{:.3f}/{:.3f}, N "
             "{:.3f}/{:.3f}/{:.3f})\n\n",
             ev.horizontal.mean_m, ev.horizontal.p67_m, ev.horizontal.p95_m, ev.rows_used, ev.east.mean_m,
             ev.east.p67_m, ev.east.p95_m, ev.north.mean_m, ev.north.p67_m, ev.north.p95_m);
  // 4. The paper's tables on the same capture.
  TableSpec ts;
  ts.input = InputOptions{{sr.imu_bin}, "mip", false};
  ts.truth_path = sr.truth_csv;
  ts.fixes = sim.fixes;
  TableResult tr;
  if (!runTables(ts, tr, nullptr, err)) {
    fmt::print(stderr, "irbnav demo: {}\n", err);
    return 1;
  }
  fmt::print("4. table: the paper's configurations at fix intervals of 1, 2 and 5 s\n\n{}\n", tablesMarkdown(ts, tr));
  fmt::print(
      "What the numbers mean: each row of the trajectory is what the user would have seen at that instant, the\n"
      "fix of an image taken earlier arriving {} s late. Between fixes the position comes from the inertial\n"
      "sensors alone, so the error grows with the time since the last fix, and the velocity, accelerometer bias\n"
      "and gyro drift estimated from the last fixes decide how fast. table-4 is the paper's full method; the\n"
      "hold and constant-velocity rows are what you get with no IMU at all. The paper reports 0.14 m mean 2D\n"
      "error at 1 s, 0.5 m (67 %) at 2 s and 2-4 m at 5 s on real walks; this walk is simulated with the\n"
      "GX3-35's datasheet errors and exact fixes, so it shows the method's own limit. The eskf rows are\n"
      "irbnav's error-state filter (docs/eskf.md): it weighs each fix by its sigma instead of resetting to it,\n"
      "so with exact fixes the paper's method is ahead, and with noisy ones like image positioning's\n"
      "(--sigma-pos 0.3) the filter is. Real walks: docs/accuracy.md. Total time {:.1f} s.\n",
      o.latency_s, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return 0;
}

}  // namespace

CommandAction addDemoCommand(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  CLI::App* cmd = app.add_subcommand("demo", "Simulate a walk, replay its GX3-35 capture with late fixes, print the "
                                             "paper's tables (no input files)");
  cmd->add_option("--out", o->out, "Folder for the files (default: a folder in the temporary directory)");
  cmd->add_option("--sensor", o->sensor, "Simulated sensor")
      ->check(CLI::IsMember({"gx3-35", "galaxy-s5", "iphone-4"}))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Length of the walk, s")
      ->check(finiteRange(10.0, 3600.0))
      ->capture_default_str();
  cmd->add_option("--latency", o->latency_s, "Fix latency, s")->check(finiteRange(0.0, 30.0))->capture_default_str();
  cmd->add_option("--sigma-pos", o->sigma_pos_m, "Fix position noise, 1 sigma, m")
      ->check(finiteRange(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the simulated errors")->capture_default_str();
  cmd->footer("Exit codes: 0 done; 1 a file could not be written; 2 bad usage.");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
