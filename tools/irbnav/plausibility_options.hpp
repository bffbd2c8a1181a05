#pragma once
// The plausibility limits a user may widen (docs/formats.md, "Plausibility limits"), shared by `replay` and
// `run`: --working-area-km (the fixes' working area around the ENU origin) and --range-margin (the factor on
// each sensor's range beyond which a reading is skipped). A live run writes them into its session.txt, so its
// record replays under the same limits.
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "finite_range.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::tools {

struct PlausibilityOptions {
  double working_area_km = hal::FixLimits{}.max_position_m / 1000.0;
  double range_margin = hal::kDefaultRangeMargin;
};

inline void addPlausibilityOptions(CLI::App* cmd, PlausibilityOptions& o) {
  cmd->add_option("--working-area-km", o.working_area_km,
                  "Fixes: each ENU axis within ± this of the origin, km; a fix beyond is refused")
      ->check(finiteRange(0.001, hal::kMaxWorkingAreaM / 1000.0))
      ->capture_default_str();
  cmd->add_option("--range-margin", o.range_margin,
                  "IMU: readings beyond the sensor's range times this are skipped and counted (GX3-35: 18 g, "
                  "1200 deg/s; a phone: 16 g, 35 rad/s)")
      ->check(finiteRange(1.0, 10.0))
      ->capture_default_str();
}

inline hal::FixLimits fixLimits(const PlausibilityOptions& o) {
  hal::FixLimits l;
  l.max_position_m = o.working_area_km * 1000.0;
  return l;
}

/// The options as `irbnav replay` arguments (" --working-area-km …"), empty for the defaults.
inline std::string plausibilityArguments(const PlausibilityOptions& o) {
  const PlausibilityOptions d;
  std::string s;
  if (o.working_area_km != d.working_area_km) s += fmt::format(" --working-area-km {}", o.working_area_km);
  if (o.range_margin != d.range_margin) s += fmt::format(" --range-margin {}", o.range_margin);
  return s;
}

}  // namespace irbnav::tools
