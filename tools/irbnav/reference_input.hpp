#pragma once
// A recording and a reference trajectory on its clock, the inputs of the estimators against a reference
// (`stream-lags`, `lever-arm`): their options (--imu, --format, --truth, the stream lags) and their reading.
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "finite_range.hpp"
#include "stream_lag_options.hpp"
#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

struct ReferenceInputOptions {
  InputOptions input;
  std::string truth;
};

inline void addReferenceInputOptions(CLI::App* cmd, ReferenceInputOptions& o) {
  cmd->add_option("--imu", o.input.files, "The recording (Sensor Logger: its two files)")->required()->expected(1, 2);
  cmd->add_option("--format", o.input.format, "The recording's format")
      ->check(CLI::IsMember(inputFormatNames()))
      ->capture_default_str();
  cmd->add_option("--truth", o.truth, "Reference trajectory CSV on the recording's clock (e.g. import-tyrex's)")
      ->required();
  addStreamLagOptions(cmd, o.input);
}

/// --stencil-frames: the reference's accelerations and rates are differences over ± this many frames.
inline void addStencilFramesOption(CLI::App* cmd, int& stencil_frames) {
  cmd->add_option("--stencil-frames", stencil_frames,
                  "The reference's accelerations and rates are differences over ± this many frames")
      ->check(finiteRange(1, 50))
      ->capture_default_str();
}

/// The recording's rate samples and the reference; false with `error` (a missing file, a broken input).
/// `format` is the recording's detected format.
inline bool readReferenceInput(const ReferenceInputOptions& o, std::vector<hal::ImuSample>& imu,
                               std::vector<ReferencePose>& ref, std::string& format, std::string& error) {
  std::unique_ptr<ImuInput> in = openImuInput(o.input, error);
  if (!in || !readRateSamples(*in, imu, error) || !readReference(o.truth, ref, error)) return false;
  format = in->formatName();
  return true;
}

}  // namespace irbnav::tools
