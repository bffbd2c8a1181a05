#include "irbnav/tools/tum_trajectory.hpp"

#include <array>

#include "irbnav/tools/csv_reader.hpp"

namespace irbnav::tools {

namespace {

constexpr std::array<std::string_view, 8> kTumColumns{"t", "x", "y", "z", "qx", "qy", "qz", "qw"};

}  // namespace

bool trajectoryFormatFromName(std::string_view name, std::string_view path, TrajectoryFormat& out) {
  if (name == "irbnav") {
    out = TrajectoryFormat::kIrbnav;
  } else if (name == "tum") {
    out = TrajectoryFormat::kTum;
  } else if (name == "auto") {
    out = path.size() >= 4 && path.substr(path.size() - 4) == ".tum" ? TrajectoryFormat::kTum : TrajectoryFormat::kIrbnav;
  } else {
    return false;
  }
  return true;
}

bool readTumPoses(const std::string& path, std::vector<ReferencePose>& out, std::string& error) {
  CsvReader r;
  out.clear();
  if (!r.openWithoutHeader(path, kTumColumns, ' ')) {
    error = r.error();
    return false;
  }
  if (!readPoseRows(r, true, out, error)) {
    if (r.text(0).find(',') != std::string_view::npos) error += " (a comma-separated line: irbnav's CSV form?)";
    return false;
  }
  if (out.empty()) {
    error = path + ": no pose (expected lines of 't x y z qx qy qz qw')";
    return false;
  }
  return true;
}

bool readTumTrajectory(const std::string& path, std::vector<TrajectoryRow>& out, std::string& error) {
  std::vector<ReferencePose> poses;
  if (!readTumPoses(path, poses, error)) return false;
  out.clear();
  out.reserve(poses.size());
  for (const ReferencePose& p : poses) {
    TrajectoryRow t;
    t.t_us = p.t_us;
    t.position_valid = true;
    t.p_n_m = p.p_n_m;
    t.q_nb = p.q_nb;
    out.push_back(t);
  }
  return true;
}

std::string formatTumRow(const TrajectoryRow& r) {
  if (!r.position_valid || !trajectoryRowIsFinite(r)) return {};
  std::string out = secondsText(r.t_us);
  out.reserve(112);
  for (int i = 0; i < 3; ++i) appendFixed(out, ' ', r.p_n_m(i), 6);
  for (int i = 0; i < 3; ++i) appendFixed(out, ' ', r.q_nb.vec()(i), 9);
  appendFixed(out, ' ', r.q_nb.w(), 9);
  return out;
}

void writeTumHeader(TextWriter& w, const std::string& comment) {
  writeHeader(w, comment, "# t x y z qx qy qz qw (TUM: seconds; E, N, U in m; q_nb body to ENU, scalar last)");
}

bool readReferenceAs(TrajectoryFormat f, const std::string& path, std::vector<ReferencePose>& out, std::string& error) {
  if (f == TrajectoryFormat::kIrbnav) return readReference(path, out, error);
  if (!readTumPoses(path, out, error)) return false;
  if (out.size() < 2) {
    error = path + ": 1 reference row, need at least 2";
    return false;
  }
  return true;
}

bool readTrajectoryAs(TrajectoryFormat f, const std::string& path, std::vector<TrajectoryRow>& out, std::string& error) {
  return f == TrajectoryFormat::kIrbnav ? readTrajectory(path, out, error) : readTumTrajectory(path, out, error);
}

}  // namespace irbnav::tools
