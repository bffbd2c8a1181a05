// `irbnav denoise`: wavelet denoising of a whole IMU recording (core/dsp/wavelet_denoise.hpp, the paper's
// offline procedure), written as irbnav IMU CSV.
#include <memory>
#include <string>

#include <fmt/format.h>

#include "finite_range.hpp"
#include "commands.hpp"
#include "irbnav/tools/imu_denoise.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

namespace {

struct DenoiseOptions {
  std::vector<std::string> imu;
  std::string format = "auto", out, wavelet = "db4", mode = "symmetric", threshold = "soft", rule = "sqtwolog",
              scaling = "sln";
  int level = 7;
  double fixed = 0.0;
};

int run(const DenoiseOptions& o) {
  core::dsp::DenoiseConfig c;
  c.wavelet = core::dsp::findWavelet(o.wavelet.c_str());
  c.levels = o.level;
  c.mode = o.mode == "symmetric" ? core::dsp::ExtensionMode::kSymmetric : core::dsp::ExtensionMode::kPeriodization;
  c.threshold = o.threshold == "soft" ? core::dsp::ThresholdMode::kSoft : core::dsp::ThresholdMode::kHard;
  c.rule = o.rule == "sqtwolog" ? core::dsp::ThresholdRule::kUniversal : core::dsp::ThresholdRule::kFixed;
  c.scaling = o.scaling == "sln"   ? core::dsp::NoiseScaling::kFinestLevel
              : o.scaling == "mln" ? core::dsp::NoiseScaling::kPerLevel
                                   : core::dsp::NoiseScaling::kNone;
  c.fixed_threshold = o.fixed;
  if (c.rule == core::dsp::ThresholdRule::kFixed && !(o.fixed > 0.0)) {
    fmt::print(stderr, "irbnav denoise: --rule fixed needs --fixed-threshold > 0\n");
    return 2;
  }
  std::string err;
  std::unique_ptr<ImuInput> in = openImuInput(InputOptions{o.imu, o.format, false}, err);
  std::vector<InputEvent> events;
  if (!in || !readAllEvents(*in, events, err) || !denoiseEvents(events, c, err)) {
    fmt::print(stderr, "irbnav denoise: {}\n", err);
    return 1;
  }
  TextWriter w;
  if (!w.open(o.out, err)) {
    fmt::print(stderr, "irbnav denoise: {}\n", err);
    return 1;
  }
  writeHeader(w,
              fmt::format("irbnav {} denoise {} ({}): {} level {}, {} extension, {} {} thresholds, {} noise scaling",
                          IRBNAV_VERSION, fmt::join(o.imu, " "), in->formatName(), o.wavelet, o.level, o.mode,
                          o.rule, o.threshold, o.scaling),
              kImuCsvHeader);
  std::size_t n = 0;
  for (const InputEvent& e : events) {
    if (e.kind != InputEvent::Kind::kImu) continue;
    w.line(formatImuRow(e.imu));
    ++n;
  }
  if (!w.close(err)) {
    fmt::print(stderr, "irbnav denoise: {}\n", err);
    return 1;
  }
  const int max_level = core::dsp::maxLevel(n, c.wavelet->length);
  if (o.out != "-") {
    fmt::print("irbnav denoise: {} samples, {} level {} ({}, {} {}, {}) -> {}\n", n, o.wavelet, o.level, o.mode, o.rule,
               o.threshold, o.scaling, o.out);
  }
  if (o.level > max_level) {
    fmt::print(stderr, "irbnav denoise: note: level {} is deeper than the {} useful for {} samples with {} (as "
                       "PyWavelets warns)\n", o.level, max_level, n, o.wavelet);
  }
  return 0;
}

}  // namespace

CommandAction addDenoiseCommand(CLI::App& app) {
  auto o = std::make_shared<DenoiseOptions>();
  CLI::App* cmd = app.add_subcommand("denoise", "Wavelet-denoise a whole IMU recording (Daubechies, as Matlab's wden)");
  cmd->add_option("--imu", o->imu, "The IMU recording")->required()->expected(1, 2);
  cmd->add_option("--format", o->format, "The recording's format")
      ->check(CLI::IsMember(inputFormatNames()))
      ->capture_default_str();
  cmd->add_option("--wavelet", o->wavelet, "Daubechies wavelet")
      ->check(CLI::IsMember({"db1", "db2", "db3", "db4", "db5", "db6", "db7", "db8", "haar"}))
      ->capture_default_str();
  cmd->add_option("--level", o->level, "Decomposition levels")->check(finiteRange(1, core::dsp::kMaxLevels))->capture_default_str();
  cmd->add_option("--mode", o->mode, "Boundary extension")
      ->check(CLI::IsMember({"symmetric", "periodization"}))
      ->capture_default_str();
  cmd->add_option("--threshold", o->threshold, "Thresholding")->check(CLI::IsMember({"soft", "hard"}))->capture_default_str();
  cmd->add_option("--rule", o->rule, "Threshold rule: universal sqrt(2 ln n), or fixed")
      ->check(CLI::IsMember({"sqtwolog", "fixed"}))
      ->capture_default_str();
  cmd->add_option("--scaling", o->scaling, "Noise scaling of sqtwolog: by the finest level, level by level, none")
      ->check(CLI::IsMember({"sln", "mln", "one"}))
      ->capture_default_str();
  cmd->add_option("--fixed-threshold", o->fixed, "The threshold of --rule fixed (units of the signal)");
  cmd->add_option("--out", o->out, "IMU CSV to write (- for standard output)")->required();
  cmd->footer("Offline: every channel is denoised over the whole recording at once (non-causal).\n"
              "Exit codes: 0 written; 1 unreadable input, too short a recording or a write failure; 2 bad usage.");
  return [o]() { return run(*o); };
}

}  // namespace irbnav::tools
