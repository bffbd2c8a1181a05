#pragma once
/// @file
/// irbnav's own text files (docs/formats.md, exact): reference trajectories, fixes, trajectories out and
/// IMU CSV. Frames: ENU navigation, body = sensor axes, q_nb body → ENU (Hamilton, scalar first). Times are
/// seconds in the files (written with 6 decimals, so µs are exact) and int64 µs in memory, all on the IMU's
/// time base. Readers give "<file>:<line>: column <n> '<name>': expected …" errors; writers check every
/// write and report a full disk or a closed pipe as an error, never silently.
/// Tools layer: allocates (vectors of rows), never throws.

#include <cstdio>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

#include "irbnav/core/types.hpp"
#include "irbnav/hal/absolute_fix.hpp"
#include "irbnav/hal/imu_sample.hpp"
#include "irbnav/hal/plausibility.hpp"

namespace irbnav::tools {

/// One row of a reference trajectory: `t_s,e_m,n_m,u_m,qw,qx,qy,qz`.
struct ReferencePose {
  hal::TimeUs t_us = 0;
  Eigen::Vector3d p_n_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
};

/// Reads a reference; times must increase strictly, each position axis be within ±hal::kMaxWorkingAreaM of
/// the origin, quaternions within hal::kQuatNormTolerance of unit norm (normalised).
bool readReference(const std::string& path, std::vector<ReferencePose>& out, std::string& error);
bool writeReference(const std::string& path, const std::vector<ReferencePose>& poses, const std::string& comment,
                    std::string& error);
class CsvReader;
/// Every remaining row of the opened `r` as a pose: time (column 0), E, N, U (1-3), a quaternion (4-7: w, x,
/// y, z, or x, y, z, w when `scalar_last`), each checked as readReference says. False with `error` (r's,
/// naming the line and column) at the first row refused.
bool readPoseRows(CsvReader& r, bool scalar_last, std::vector<ReferencePose>& out, std::string& error);
/// Seconds with six decimals, exact for integer µs (never through a double).
std::string secondsText(hal::TimeUs t_us);
/// The reference at t: position linear, attitude slerp between the two rows around t. False outside the
/// reference's span. `hint` (an index, updated) makes monotone queries O(1).
bool interpolateReference(const std::vector<ReferencePose>& ref, hal::TimeUs t_us, ReferencePose& out,
                          std::size_t* hint = nullptr);

/// Fixes: `t_capture_s,t_arrival_s,e_m,n_m,u_m,qw,qx,qy,qz,sigma_pos_m,sigma_att_rad`; the quaternion (all four
/// or none) and the sigmas may be empty (position-only fix; sigma not given = 0). Each fix is judged by the
/// one plausibility check of every fix door (hal::checkFix against `limits`, through fixAsRead): a fix no IRB
/// service can produce (outside the working area, an absurd sigma, a quaternion off unit norm) is an error
/// naming the file, line and column, like a bad number. Arrival before capture, the latency and duplicates are
/// the fix queue's to count (core/fix_queue.hpp). Sequence numbers are the row order.
bool readFixes(const std::string& path, std::vector<hal::AbsoluteFix>& out, std::string& error,
               const hal::FixLimits& limits = hal::FixLimits{});
bool writeFixes(const std::string& path, const std::vector<hal::AbsoluteFix>& fixes, const std::string& comment,
                std::string& error);
inline constexpr const char* kFixesHeader = "t_capture_s,t_arrival_s,e_m,n_m,u_m,qw,qx,qy,qz,sigma_pos_m,sigma_att_rad";
/// kPrinted: 6 decimals of metres, 9 of the quaternion (writeFixes, `irbnav fixes`); kExact: the shortest
/// text that reads back to the same doubles (a live run's record, replayed bit for bit).
enum class FixPrecision : std::uint8_t { kPrinted, kExact };
std::string formatFixRow(const hal::AbsoluteFix& f, FixPrecision precision);
/// What readFixes makes of a fix's values: a position-only fix with the identity and no attitude σ; then
/// hal::checkFix against `limits`; the quaternion normalised. False with the 0-based `column` of the fixes CSV
/// and `why` (what was expected) for a refusal. A live run applies it to each fix before navigating, so its
/// record replays to the same bits.
bool fixAsRead(hal::AbsoluteFix& f, const hal::FixLimits& limits, std::size_t& column, std::string& why);
/// The quaternion rule alone (w, x, y, z).
bool unitQuaternionAsRead(Eigen::Vector4d& wxyz, std::string& why);

/// One row of a trajectory out: `t_s,e_m,n_m,u_m,qw,qx,qy,qz,ve_mps,vn_mps,vu_mps,fix_age_s,r95_m,status`
/// (files without `r95_m`, of earlier versions, are read too).
struct TrajectoryRow {
  hal::TimeUs t_us = 0;
  bool position_valid = false;  ///< False while initialising: the position, attitude and velocity cells are empty.
  Eigen::Vector3d p_n_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_n_mps = Eigen::Vector3d::Zero();
  double fix_age_s = -1.0;      ///< Negative (an empty cell) before any fix.
  /// The horizontal 95 % radius, m; negative (an empty cell) without a covariance or a valid position.
  double r95_m = -1.0;
  std::string status;           ///< initialising, tracking, coasting, or hold / constant-velocity baselines.
};

bool readTrajectory(const std::string& path, std::vector<TrajectoryRow>& out, std::string& error);

/// A text file written row by row; close() reports any failed write (ENOSPC, EPIPE) with the path.
class TextWriter {
 public:
  TextWriter() = default;
  ~TextWriter();
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;
  /// "-" writes to standard output.
  bool open(const std::string& path, std::string& error);
  void line(const std::string& text);
  bool close(std::string& error);
  bool isOpen() const { return f_ != nullptr; }
  /// A write has failed (the file is still open until close(), which reports it): stop producing rows.
  bool failed() const { return failed_; }
  /// "<path>: writing failed …: <reason>" (for a failed writer).
  std::string failure() const;

 private:
  std::FILE* f_ = nullptr;
  std::string path_;
  bool failed_ = false, is_stdout_ = false;
  int errno_ = 0;  // of the first failed write
};

/// Where a command's report goes: standard error when any of its outputs is standard output ("-"), so standard
/// output carries the data only; else standard output.
std::FILE* reportStream(std::initializer_list<std::string_view> outputs);

/// A whole text (a table, a plot) to a file; false with "<path>: ..." on any failure.
bool writeTextFile(const std::string& path, const std::string& text, std::string& error);

/// `# comment` lines then the header; empty comment lines are left out.
void writeHeader(TextWriter& w, const std::string& comment, const char* header);

inline constexpr const char* kTrajectoryHeader = "t_s,e_m,n_m,u_m,qw,qx,qy,qz,ve_mps,vn_mps,vu_mps,fix_age_s,r95_m,status";
inline constexpr const char* kImuCsvHeader = "t_s,ax_mps2,ay_mps2,az_mps2,gx_radps,gy_radps,gz_radps";

/// `separator`, then `v` in fixed notation with `precision` decimals (std::to_chars: correctly rounded).
void appendFixed(std::string& out, char separator, double v, int precision);
/// Every number of the row is finite.
bool trajectoryRowIsFinite(const TrajectoryRow& r);
/// The row as text. Never writes a non-finite number: a valid row that is not finite is written as `lost`
/// with its cells empty (the estimators' integrity checks make that unreachable; this is the last guard).
std::string formatTrajectoryRow(const TrajectoryRow& r);
/// A rate sample as an IMU CSV row (increments are divided by their dt).
std::string formatImuRow(const hal::ImuSample& s);
/// A rate sample with the shortest text that reads back to the same doubles (a live run's record).
std::string formatImuRowExact(const hal::ImuSample& s);

}  // namespace irbnav::tools
