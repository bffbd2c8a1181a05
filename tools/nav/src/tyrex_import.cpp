#include "irbnav/tools/tyrex_import.hpp"

#include <filesystem>

#include <fmt/format.h>

#include "irbnav/platform/phone/phone_recording_source.hpp"
#include "irbnav/platform/posix/input_file.hpp"
#include "irbnav/tools/nav_files.hpp"

namespace irbnav::tools {

namespace {

std::vector<ReferencePose> truthOf(const platform::phone::TyrexMocap& mocap) {
  std::vector<ReferencePose> truth;
  for (const platform::phone::TyrexMocapFrame& f : mocap.frames) {
    if (!f.valid) continue;
    Eigen::Matrix3d r_wb;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) r_wb(i, j) = f.r_wb[static_cast<std::size_t>(3 * i + j)];
    }
    // Re-orthonormalise (the export has 6 digits): the nearest rotation by SVD.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(r_wb.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Matrix3d r_nb = svd.matrixU() * svd.matrixV().transpose();
    Eigen::Quaterniond q(r_nb);
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    truth.push_back({f.t_us, Eigen::Vector3d(f.p_m[0], f.p_m[1], f.p_m[2]), q.normalized()});
  }
  return truth;
}

}  // namespace

bool importTyrex(const std::string& run_dir, const std::string& mocap_path, const std::string& out_dir,
                 platform::phone::TyrexGyro gyro, TyrexImport& out, std::string& error, bool estimate_lags) {
  namespace pp = platform::phone;
  out = TyrexImport{};
  pp::PhoneSourceConfig cfg;
  if (!pp::tyrexConfig(run_dir, gyro, cfg, error)) return false;
  pp::TyrexMocap mocap;
  if (!pp::readTyrexMocap(mocap_path, mocap, error)) return false;
  const std::vector<ReferencePose> truth = truthOf(mocap);
  if (truth.size() < 2) {
    error = fmt::format("{}: fewer than two valid motion-capture frames", mocap_path);
    return false;
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    error = fmt::format("{}: cannot create the folder: {}", out_dir, ec.message());
    return false;
  }
  out.imu_csv = (std::filesystem::path(out_dir) / "imu.csv").string();
  out.truth_csv = (std::filesystem::path(out_dir) / "truth.csv").string();
  out.body = platform::posix::printableText(mocap.body);  // from the file: never a terminal escape
  out.mocap_frames = mocap.frames.size();
  out.dropouts = mocap.dropouts;

  hal::ImuSample s;
  hal::Status st;
  if (estimate_lags) {
    pp::PhoneRecordingSource first;
    if (!first.open(cfg)) {
      error = first.error();
      return false;
    }
    std::vector<hal::ImuSample> samples;
    while ((st = first.poll(s)) == hal::Status::kOk) samples.push_back(s);
    if (st == hal::Status::kIoError) {
      error = first.error();
      return false;
    }
    out.lags = estimateStreamLags(samples, truth);
    if (!out.lags.accel.ok || !out.lags.gyro.ok) {
      error = fmt::format("{}: the stream lags cannot be estimated: accelerometer {}; gyroscope {}", run_dir,
                          describeLag(out.lags.accel), describeLag(out.lags.gyro));
      return false;
    }
    cfg.accel_lag_us = out.lags.accel.lag_us;
    cfg.gyro_lag_us = out.lags.gyro.lag_us;
    out.lags_estimated = true;
  }

  pp::PhoneRecordingSource src;
  if (!src.open(cfg)) {
    error = src.error();
    return false;
  }
  const std::string lags =
      estimate_lags ? fmt::format("\nstream lags taken off (estimated against the motion capture, irbnav stream-lags): "
                                  "accelerometer {}; gyroscope {}",
                                  describeLag(out.lags.accel), describeLag(out.lags.gyro))
                    : std::string("\nstream lags: none taken off");
  const std::string comment =
      fmt::format("irbnav {} import-tyrex {} ({} gyroscope)\ntime base: the motion capture's (t = 0 at its first "
                  "frame), via the recording's timeAlignment.txt{}",
                  IRBNAV_VERSION, run_dir, gyro == pp::TyrexGyro::kRaw ? "raw" : "calibrated", lags);
  TextWriter imu;
  if (!imu.open(out.imu_csv, error)) return false;
  writeHeader(imu, comment, kImuCsvHeader);
  while ((st = src.poll(s)) == hal::Status::kOk) {
    if (out.imu_samples == 0) out.imu_first_s = hal::durationToSeconds(s.t_meas_us);
    out.imu_last_s = hal::durationToSeconds(s.t_meas_us);
    imu.line(formatImuRow(s));
    ++out.imu_samples;
  }
  if (st == hal::Status::kIoError) {
    error = src.error();
    return false;
  }
  if (!imu.close(error)) return false;
  out.truth_last_s = hal::durationToSeconds(truth.back().t_us);
  return writeReference(out.truth_csv, truth,
                        fmt::format("irbnav {} import-tyrex {}: rigid body '{}', {:.0f} Hz, {} dropout frames left "
                                    "out\nframe: the motion-capture room as ENU; q_nb from the stored rotation "
                                    "(row-major world->body) transposed",
                                    IRBNAV_VERSION, mocap_path, out.body, mocap.frame_rate_hz, mocap.dropouts),
                        error);
}

}  // namespace irbnav::tools
