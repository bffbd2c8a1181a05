#pragma once
/// @file
/// The `irbnav eval --plot` figure, as a self-contained SVG: left, the plan view (East, North) of the
/// reference, the trajectory and the fixes' positions, equal scales; right, the 2D error over time with the
/// fix captures marked. Tools layer: allocates.

#include <string>
#include <string_view>
#include <vector>

#include "irbnav/tools/error_stats.hpp"

namespace irbnav::tools {

struct PlotData {
  std::string title;
  const std::vector<ReferencePose>* reference = nullptr;
  const std::vector<TrajectoryRow>* trajectory = nullptr;
  const std::vector<hal::AbsoluteFix>* fixes = nullptr;  ///< May be null.
  const EvalResult* eval = nullptr;
};

std::string renderSvg(const PlotData& d);

/// Round tick values for an axis over [lo, hi]: multiples of a step of 1, 2 or 5 × 10^k, the smallest such
/// step giving at most `max_ticks` ticks inside the range (at least 2 when the range is finite and lo < hi).
/// `decimals` is what its labels need (0 for steps of 1 and above).
struct AxisTicks {
  std::vector<double> values;
  double step = 0.0;
  int decimals = 0;
};
AxisTicks niceTicks(double lo, double hi, int max_ticks = 6);

/// The default title of `irbnav eval --plot`: the walk, named by the reference's file without its folder and
/// extension or, for a file named truth or reference, by its folder; then the trajectory's file name.
std::string plotTitle(std::string_view trajectory_path, std::string_view reference_path);

}  // namespace irbnav::tools
