#pragma once
/// @file
/// IRB-like fixes sampled from a reference trajectory (`irbnav fixes`, the simulator, `irbnav table`).
/// Capture times: reference start + first_s, then every interval_s while inside the reference. Position:
/// the reference (linear interpolation) plus N(0, σ_pos²) per axis; attitude: the reference (slerp) turned
/// by a body-frame rotation vector drawn N(0, σ_att²) per axis (q_fix = q_ref ⊗ exp(δθ/2)). Arrival:
/// capture + latency + jitter·U(−1, 1), never before the capture. The fix's sigma fields are the σ used
/// times stated_scale (1: the truth; a service that misjudges its own noise: ≠ 1).
/// Outliers (a wrong scene match): each fix with probability outlier_fraction is displaced horizontally by
/// outlier_pos_m in a uniformly random direction and turned by outlier_att_deg about a uniformly random
/// axis, its stated σ unchanged; drawn from a stream of their own, so the other fixes' noise stays the same.
/// Deterministic: the same seed gives the same fixes on every platform (core's PCG32).
/// Tools layer: allocates.

#include <cstdint>
#include <vector>

#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

struct FixPlan {
  double interval_s = 1.0;
  double latency_s = 0.0;
  double jitter_s = 0.0;
  double first_s = 0.0;        ///< Offset of the first capture from the reference's start.
  double sigma_pos_m = 0.0;
  double sigma_att_rad = 0.0;
  bool attitude = true;        ///< False: position-only fixes.
  double outlier_fraction = 0.0;
  double outlier_pos_m = 0.0;
  double outlier_att_deg = 0.0;
  double stated_scale = 1.0;   ///< The stated σ over the σ of the noise drawn.
  std::uint64_t seed = 1;
};

std::vector<hal::AbsoluteFix> generateFixes(const std::vector<ReferencePose>& reference, const FixPlan& plan);

}  // namespace irbnav::tools
