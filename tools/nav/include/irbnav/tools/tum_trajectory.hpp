#pragma once
/// @file
/// The TUM trajectory format (docs/formats.md, "TUM trajectories"), which evo, rpg_trajectory_evaluation and
/// most visual-inertial and SLAM tools read: one pose per line, `t x y z qx qy qz qw` separated by blanks, no
/// header, `#` comment lines. In irbnav's files x, y, z are E, N, U (m) of the navigation frame and the
/// quaternion is q_nb, body to ENU (Hamilton), scalar last as the format has it; t is seconds on the IMU's
/// time base, written with six decimals (µs exact). Rows carry no velocity, radius or status: a trajectory
/// written as TUM leaves out the rows without a position (initialising, lost).
/// Tools layer: allocates, never throws.

#include <string>
#include <string_view>
#include <vector>

#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

/// The two text forms of a trajectory (out of replay, into eval) and of a reference (into eval).
enum class TrajectoryFormat : std::uint8_t { kIrbnav, kTum };

/// "irbnav", "tum", or "auto": TUM when `path` ends in ".tum", else irbnav's CSV. False for another name.
bool trajectoryFormatFromName(std::string_view name, std::string_view path, TrajectoryFormat& out);

/// A TUM file as poses, checked as readReference checks its rows (times increasing, each axis within
/// ±hal::kMaxWorkingAreaM, unit quaternions, normalised). Errors name the file, line, column and field.
bool readTumPoses(const std::string& path, std::vector<ReferencePose>& out, std::string& error);
/// A TUM file as trajectory rows with a position, no velocity (zero), no fix age or radius (negative).
bool readTumTrajectory(const std::string& path, std::vector<TrajectoryRow>& out, std::string& error);

/// The row as a TUM line (the same digits as formatTrajectoryRow), or empty for a row without a valid, finite
/// position: such a row is left out.
std::string formatTumRow(const TrajectoryRow& r);
/// The comment lines a TUM file starts with: `comment`'s lines, then the columns named.
void writeTumHeader(TextWriter& w, const std::string& comment);

/// A reference or a trajectory in either form.
bool readReferenceAs(TrajectoryFormat f, const std::string& path, std::vector<ReferencePose>& out, std::string& error);
bool readTrajectoryAs(TrajectoryFormat f, const std::string& path, std::vector<TrajectoryRow>& out, std::string& error);

}  // namespace irbnav::tools
