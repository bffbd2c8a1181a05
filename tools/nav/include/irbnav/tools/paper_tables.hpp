#pragma once
/// @file
/// The paper's Tables 3-7 in one run (`irbnav table`, the demo): for each fix interval, fixes are sampled from
/// the reference (tools/nav/fix_generator.hpp, the same plan otherwise), the recording is replayed in each
/// configuration, and the trajectory is measured against the reference (tools/nav/error_stats.hpp).
/// Configurations (Dabove, Ghinamo, Lingua 2015):
///   table-3  without bias estimation, with wavelet denoising (db4, level 7, the whole recording offline as
///            the paper did: imu_denoise.hpp)
///   table-4  drift estimated from the fixes' attitudes, bias estimated
///   table-5  drift from the device's own attitude (GX3-35 AHRS), bias estimated (needs a MIP input)
///   table-6  without bias estimation or denoising, drift from the fixes
///   table-7  without drift estimation, bias estimated
///   eskf     the error-state filter (core/error_state_filter.hpp): each fix weighed by its sigma.
///   hold, constant-velocity: the two baselines that use no IMU.
/// TableSpec::case_ids picks and orders them (`irbnav table --methods`); the Markdown opens with the 2D
/// 67 % error of every chosen case side by side.
/// A configuration that cannot run on this input is reported with the reason, never silently left out.
/// The input is read once into memory. Tools layer: allocates, never throws.

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "irbnav/core/dsp/wavelet_denoise.hpp"
#include "irbnav/tools/error_stats.hpp"
#include "irbnav/tools/fix_generator.hpp"
#include "irbnav/tools/imu_input.hpp"
#include "irbnav/tools/replay_runner.hpp"

namespace irbnav::tools {

struct TableCase {
  const char* id;
  const char* title;
  ReplayMethod method;
  core::BiasMode bias;
  core::DriftMode drift;
  bool needs_denoise;
};
std::span<const TableCase> paperCases();
/// The case with this id, or nullptr.
const TableCase* findTableCase(const std::string& id);

struct TableSpec {
  InputOptions input;
  std::string truth_path;
  std::vector<double> intervals_s{1.0, 2.0, 5.0};
  FixPlan fixes{};          ///< interval_s is replaced by each interval.
  double after_s = 0.0;     ///< Rows before reference start + after_s are not measured.
  /// Rows before the arrival of this many fixes (reference start + first capture + (n - 1) intervals +
  /// latency, per interval) are not measured either: the error once the estimator has fixes to work with.
  int after_fixes = 0;
  bool use_float = false;
  core::dsp::DenoiseConfig denoise{};  ///< table-3's denoiser (db4, level 7, wden's sqtwolog/soft/sln).
  std::vector<std::string> case_ids;   ///< Empty: every case, in paperCases() order.
  core::FilterNavigatorConfig filter{};  ///< The eskf case's.
};

struct TableCell {
  bool ran = false;
  std::string why_not;      ///< When not run.
  EvalResult eval;
  ReplaySummary summary;
};

struct TableResult {
  std::string input_format;
  std::size_t samples = 0;
  double span_s = 0.0;
  std::vector<TableCase> cases;               ///< The cases run, in order.
  std::vector<std::vector<TableCell>> cells;  ///< [case][interval]
};

/// `progress(done, total)` after each replay. False with error on unreadable input or an unknown case id.
bool runTables(const TableSpec& spec, TableResult& out, const std::function<void(int, int)>& progress,
               std::string& error);

std::string tablesMarkdown(const TableSpec& spec, const TableResult& r);
/// One row per case, interval and error (E, N, 2D): case,interval_s,error,mean_m,p67_m,p95_m,rows,within_r95,status.
std::string tablesCsv(const TableSpec& spec, const TableResult& r);

}  // namespace irbnav::tools
