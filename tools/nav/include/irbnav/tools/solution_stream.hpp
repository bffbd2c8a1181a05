#pragma once
/// @file
/// The solution stream of `irbnav run` (issue 9 §3; docs/formats.md, "Solution stream"): one message per
/// published solution, as a JSON line (one UDP datagram each). Frames and units as everywhere: ENU metres,
/// q_nb body → ENU (w, x, y, z), velocity ENU m/s, yaw = heading of the body x axis from north, clockwise,
/// degrees. Times: t_s on the IMU's time base (the record's), t_mono_us on the rig's monotonic clock.
/// Tools layer: allocates the string.

#include <cstdint>
#include <string>

#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

struct SolutionMessage {
  std::uint64_t seq = 0;          ///< Per run, from 0, +1 per message: a listener sees losses.
  hal::TimeUs t_mono_us = 0;      ///< The solution's time on the rig's clock.
  TrajectoryRow row{};            ///< Position, attitude, velocity, fix age, status (t_us: IMU time base).
  std::uint64_t fixes_applied = 0;
  std::uint64_t fixes_rejected = 0;
  bool corrected = false;         ///< Sent at once because a fix was applied (else on the rate).
};

/// {"seq":…,"t_s":…,"t_mono_us":…,"status":"tracking","valid":true,"p_enu_m":[…],"v_enu_mps":[…],
///  "q_nb":[…],"yaw_deg":…,"fix_age_s":…,"fixes_applied":…,"fixes_rejected":…,"corrected":false}
/// Position, velocity and attitude are null while not valid; fix_age_s is null before the first fix.
std::string formatSolutionJson(const SolutionMessage& m);

}  // namespace irbnav::tools
