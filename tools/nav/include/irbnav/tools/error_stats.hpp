#pragma once
/// @file
/// The paper's accuracy figures (Dabove, Ghinamo, Lingua 2015, Tables 3-7): for the absolute East and North
/// errors and the 2D error of a trajectory against a reference, the mean, the 67th and the 95th percentile.
/// Percentiles are of the absolute errors, by linear interpolation between order statistics (rank
/// p·(n−1), Hyndman and Fan's type 7, numpy's default). The reference is interpolated at each trajectory
/// time (position linear); rows before `after`, still initialising, or outside the reference's span are
/// not used and are counted by reason. Tools layer: allocates.

#include <cstddef>
#include <string>
#include <vector>

#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

struct ErrorStats {
  double mean_m = 0.0, p67_m = 0.0, p95_m = 0.0, max_m = 0.0;
};

/// Of a set of absolute values (sorted in place).
ErrorStats errorStats(std::vector<double>& abs_values);
/// The p-th quantile (0..1) of sorted values by type-7 interpolation.
double quantileSorted(const std::vector<double>& sorted, double p);

struct ErrorSample {
  hal::TimeUs t_us = 0;
  double e_m = 0.0, n_m = 0.0;  ///< Signed: estimate − reference.
  double fix_age_s = -1.0;      ///< The row's fix age; negative when it has none (before any fix, TUM rows).
};

/// The 2D error of the rows whose fix age lies in [from_s, to_s): how the error grows between fixes.
struct FixAgeBin {
  double from_s = 0.0, to_s = 0.0;
  std::size_t rows = 0;
  ErrorStats horizontal;
};

struct EvalResult {
  ErrorStats east, north, horizontal;
  std::size_t rows_used = 0;
  std::size_t rows_initialising = 0;   ///< No position yet.
  std::size_t rows_lost = 0;           ///< No position: the estimate failed its integrity checks.
  std::size_t rows_before_after = 0;   ///< Before the --after time.
  std::size_t rows_outside = 0;        ///< Outside the reference's span.
  /// Of the used rows: those with a 95 % radius, and of those the rows whose 2D error is within it.
  std::size_t rows_with_radius = 0;
  std::size_t rows_within_radius = 0;
  /// rows_within_radius / rows_with_radius, or negative when no row has a radius.
  double withinRadius() const {
    return rows_with_radius == 0 ? -1.0 : static_cast<double>(rows_within_radius) / static_cast<double>(rows_with_radius);
  }
  std::vector<ErrorSample> series;     ///< Every used row (for plots).
};

/// The used rows with a fix age in bins of width_s (> 0) from 0: one bin per width up to the largest age seen, the
/// last bin holding every age from (max_bins − 1) × width_s on (to_s infinite). Empty bins are left out.
std::vector<FixAgeBin> errorByFixAge(const EvalResult& r, double width_s, std::size_t max_bins);

/// False with error when no row can be used.
bool evaluate(const std::vector<ReferencePose>& reference, const std::vector<TrajectoryRow>& trajectory,
              hal::TimeUs after_us, EvalResult& out, std::string& error);

}  // namespace irbnav::tools
