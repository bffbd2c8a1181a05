// `irbnav noise --imu FILE`: a static recording's noise: Table 2's RMS per axis and the Allan deviations with
// their fitted terms (tools/nav/noise_analysis.hpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/nav_files.hpp"
#include "irbnav/tools/noise_analysis.hpp"

namespace irbnav::tools {

namespace {

struct NoiseOptions {
  std::vector<std::string> imu;
  std::string format = "auto", plot, csv, markdown;
  std::size_t octaves = 17;
};

int run(const NoiseOptions& o) {
  std::string err;
  std::unique_ptr<ImuInput> in = openImuInput(InputOptions{o.imu, o.format, false}, err);
  if (!in) {
    fmt::print(stderr, "irbnav noise: {}\n", err);
    return 1;
  }
  NoiseAnalyzer an(o.octaves);
  Progress bar("noise");
  InputEvent e;
  std::uint64_t n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (in->next(e)) {
    if (e.kind != InputEvent::Kind::kImu) continue;
    an.add(e.imu);
    if ((++n & 65535u) == 0) bar.update(in->bytesDone(), in->bytesTotal());
  }
  bar.done();
  if (!in->error().empty()) {
    fmt::print(stderr, "irbnav noise: {}\n", in->error());
    return 1;
  }
  if (n < 16) {
    fmt::print(stderr, "irbnav noise: {} samples: too few for an Allan deviation\n", n);
    return 1;
  }
  const NoiseReport r = an.report();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string title = fmt::format("{} ({})", fmt::join(o.imu, " "), in->formatName());
  const std::string md = noiseMarkdown(r, title);
  fmt::print(reportStream({o.markdown, o.csv, o.plot}), "{}\n{:.3f} s to read and analyse.\n", md, wall);
  // The fitted terms assume a static recording: say so when this one moved.
  double gyro_std_max = 0.0;
  for (std::size_t i = 3; i < 6; ++i) gyro_std_max = std::max(gyro_std_max, r.axes[i].stddev);
  const double f_norm = std::sqrt(r.axes[0].mean * r.axes[0].mean + r.axes[1].mean * r.axes[1].mean +
                                  r.axes[2].mean * r.axes[2].mean);
  if (gyro_std_max > 0.05 || std::abs(f_norm - 9.80665) > 0.5) {
    fmt::print(stderr, "irbnav noise: note: this recording does not look static (gyro standard deviation up to {:.3f} "
                       "rad/s, mean specific force {:.2f} m/s²): the fitted terms describe its motion, not the "
                       "sensor's noise\n", gyro_std_max, f_norm);
  }
  if ((!o.markdown.empty() && !writeTextFile(o.markdown, md, err)) ||
      (!o.csv.empty() && !writeTextFile(o.csv, noiseCsv(r), err)) ||
      (!o.plot.empty() && !writeTextFile(o.plot, noiseSvg(r, title), err))) {
    fmt::print(stderr, "irbnav noise: {}\n", err);
    return 1;
  }
  return 0;
}

}  // namespace

CommandAction addNoiseCommand(CLI::App& app) {
  auto o = std::make_shared<NoiseOptions>();
  CLI::App* cmd = app.add_subcommand("noise", "A static recording's noise: RMS per axis and Allan deviation with ARW, "
                                              "VRW, bias instability, rate random walk");
  cmd->add_option("--imu", o->imu, "The static IMU recording")->required()->expected(1, 2);
  cmd->add_option("--format", o->format, "The recording's format")
      ->check(CLI::IsMember(inputFormatNames()))
      ->capture_default_str();
  cmd->add_option("--octaves", o->octaves, "Averaging times 1, 2, 4, ... 2^(octaves-1) samples")
      ->check(finiteRange(std::size_t{2}, core::dsp::kMaxAllanOctaves))
      ->capture_default_str();
  cmd->add_option("--plot", o->plot, "Write the log-log plot as SVG");
  cmd->add_option("--csv", o->csv, "Write the deviations as CSV (axis,tau_s,adev,adev_low,adev_high)");
  cmd->add_option("--markdown", o->markdown, "Also write the tables to a file");
  cmd->footer("Exit codes: 0 done; 1 unreadable input, too few samples or a write failure; 2 bad usage.");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
