#pragma once
// The options that shape IRB-like fixes, shared by `fixes`, `sim` and `table` (tools/nav/fix_generator.hpp):
// --latency, --jitter, --sigma-pos, --sigma-att-deg, --stated-scale, --no-attitude, --outliers, --outlier-m,
// --outlier-deg. The interval and the seed stay with each
// command (one takes an interval, another a list of them).
#include <cmath>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "finite_range.hpp"
#include "irbnav/hal/plausibility.hpp"
#include "irbnav/tools/fix_generator.hpp"

namespace irbnav::tools {

struct FixNoiseOptions {
  double sigma_att_deg = 0.0;
  bool no_attitude = false;
};

/// 0 (exact: no σ given) or a value in [lo, hi]: the fixes' plausibility limits (hal/plausibility.hpp), so every
/// fix a generator writes is one the readers take.
inline CLI::Validator zeroOrRange(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(text, v)) return "expected a number, found '" + text + "'";
        if (v == 0.0 || (v >= lo && v <= hi)) return {};
        return "expected 0 (exact) or " + CLI::detail::to_string(lo) + " to " + CLI::detail::to_string(hi) +
               " (the fixes' plausibility limits), found " + text;
      },
      "0 or [" + CLI::detail::to_string(lo) + " - " + CLI::detail::to_string(hi) + "]");
}

inline void addFixNoiseOptions(CLI::App* cmd, FixPlan& plan, FixNoiseOptions& extra, bool latency_required) {
  CLI::Option* latency = cmd->add_option("--latency", plan.latency_s, "Fix arrival after capture, s")
                             ->check(finiteRange(0.0, 600.0));
  if (latency_required) {
    latency->required();
  } else {
    latency->capture_default_str();
  }
  cmd->add_option("--jitter", plan.jitter_s, "Latency varies uniformly by ± this, s")
      ->check(finiteRange(0.0, 600.0))
      ->capture_default_str();
  const hal::FixLimits limits;
  cmd->add_option("--sigma-pos", plan.sigma_pos_m, "Fix position noise per axis, 1 sigma, m")
      ->check(zeroOrRange(limits.min_sigma_pos_m, limits.max_sigma_pos_m))
      ->capture_default_str();
  cmd->add_option("--sigma-att-deg", extra.sigma_att_deg, "Fix attitude noise per axis, 1 sigma, deg")
      ->check(zeroOrRange(limits.min_sigma_att_rad / hal::kRadPerDeg, limits.max_sigma_att_rad / hal::kRadPerDeg))
      ->capture_default_str();
  cmd->add_option("--stated-scale", plan.stated_scale,
                  "The sigma each fix states is this times the noise's (1: honest; 0.5: the service claims half its "
                  "noise)")
      ->check(finiteRange(0.1, 10.0))
      ->capture_default_str();
  cmd->add_flag("--no-attitude", extra.no_attitude, "Position-only fixes");
  cmd->add_option("--outliers", plan.outlier_fraction,
                  "Fraction of the fixes that are outliers (a wrong scene match), displaced by --outlier-m and "
                  "turned by --outlier-deg, their sigma unchanged")
      ->check(finiteRange(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--outlier-m", plan.outlier_pos_m, "An outlier's horizontal displacement, m")
      ->check(finiteRange(0.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--outlier-deg", plan.outlier_att_deg, "An outlier's attitude error, deg")
      ->check(finiteRange(0.0, 180.0))
      ->capture_default_str();
}

/// False, with the reason in err, when a stated σ (--stated-scale times the noise's) leaves the fixes'
/// plausibility limits: every fix a generator writes must be one the readers take.
inline bool applyFixNoiseOptions(const FixNoiseOptions& extra, FixPlan& plan, std::string& err) {
  plan.sigma_att_rad = extra.sigma_att_deg * M_PI / 180.0;
  plan.attitude = !extra.no_attitude;
  const hal::FixLimits limits;
  const double pos = plan.sigma_pos_m * plan.stated_scale;
  if (plan.sigma_pos_m > 0.0 && (pos < limits.min_sigma_pos_m || pos > limits.max_sigma_pos_m)) {
    err = fmt::format("--stated-scale {} states a position sigma of {} m, outside {} to {} m (the fixes' plausibility "
                      "limits)", plan.stated_scale, pos, limits.min_sigma_pos_m, limits.max_sigma_pos_m);
    return false;
  }
  const double att = plan.sigma_att_rad * plan.stated_scale;
  if (plan.attitude && plan.sigma_att_rad > 0.0 && (att < limits.min_sigma_att_rad || att > limits.max_sigma_att_rad)) {
    err = fmt::format("--stated-scale {} states an attitude sigma of {} deg, outside {} to {} deg (the fixes' "
                      "plausibility limits)", plan.stated_scale, att / hal::kRadPerDeg,
                      limits.min_sigma_att_rad / hal::kRadPerDeg, limits.max_sigma_att_rad / hal::kRadPerDeg);
    return false;
  }
  return true;
}

}  // namespace irbnav::tools
