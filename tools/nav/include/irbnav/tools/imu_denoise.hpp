#pragma once
/// @file
/// Wavelet denoising of a whole IMU recording (core/dsp/wavelet_denoise.hpp), the paper's offline procedure:
/// each of the six channels (specific force and angular rate per axis; increments as rates over their dt,
/// then back) is denoised over the whole recording at once, as Matlab's wden on the logged series. It is
/// non-causal: a sample is smoothed with later ones, which a real-time loop cannot do (the loop has the
/// bounded block mode of core/dsp/block_denoiser.hpp). Device attitudes pass through unchanged. The samples are
/// taken as evenly spaced (the wavelet transform's premise); `spec` is "db4:7" (wavelet:level) or "none".
/// Tools layer: allocates.

#include <string>
#include <vector>

#include "irbnav/core/dsp/wavelet_denoise.hpp"
#include "irbnav/tools/imu_input.hpp"

namespace irbnav::tools {

/// Parses "none" (false, no error) or "dbN:L" (true). False with `error` for anything else.
bool parseDenoiseSpec(const std::string& spec, core::dsp::DenoiseConfig& out, std::string& error);

/// Denoises the IMU samples of `events` in place. False with `error` (too few samples for the level).
bool denoiseEvents(std::vector<InputEvent>& events, const core::dsp::DenoiseConfig& config, std::string& error);

}  // namespace irbnav::tools
