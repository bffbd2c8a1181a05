#include "irbnav/tools/lever_arm.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <fmt/format.h>

namespace irbnav::tools {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// The body rate over frames a..b (b after a), rad/s: the rotation vector of q_a⁻¹ ⊗ q_b over its time.
Eigen::Vector3d bodyRate(const ReferencePose& a, const ReferencePose& b) {
  const Eigen::AngleAxisd aa(a.q_nb.conjugate() * b.q_nb);
  const double dt_s = static_cast<double>(b.t_us - a.t_us) * 1e-6;
  return aa.axis() * (aa.angle() / dt_s);
}

/// True when frames k−n..k+n exist and are evenly spaced (no dropout inside).
bool evenAround(const std::vector<ReferencePose>& ref, std::size_t k, std::size_t n) {
  if (k < n || k + n >= ref.size()) return false;
  const double h_us = static_cast<double>(ref[k + n].t_us - ref[k - n].t_us) / static_cast<double>(2 * n);
  if (h_us <= 0.0) return false;
  for (std::size_t j = k - n; j < k + n; ++j) {
    if (std::fabs(static_cast<double>(ref[j + 1].t_us - ref[j].t_us) - h_us) >= 0.25 * h_us) return false;
  }
  return true;
}

/// The IMU's specific force at t, weighted by a triangle of half-width half_us; false when none falls in it.
bool imuForceAt(const std::vector<hal::ImuSample>& imu, std::size_t& lo, hal::TimeUs t, hal::DurationUs half_us,
                Eigen::Vector3d& f) {
  while (lo < imu.size() && imu[lo].t_meas_us <= t - half_us) ++lo;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double wsum = 0.0;
  for (std::size_t j = lo; j < imu.size() && imu[j].t_meas_us < t + half_us; ++j) {
    const double w = 1.0 - std::fabs(static_cast<double>(imu[j].t_meas_us - t)) / static_cast<double>(half_us);
    sum += w * Eigen::Vector3d(imu[j].f_b_mps2[0], imu[j].f_b_mps2[1], imu[j].f_b_mps2[2]);
    wsum += w;
  }
  if (wsum <= 0.0) return false;
  f = sum / wsum;
  return true;
}

struct Row {
  Eigen::Matrix<double, 3, 6> a;
  Eigen::Vector3d y;
};

/// The least-squares solution over rows [first, last).
struct Fit {
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
  bool ok = false;
};
Fit fit(const std::vector<Row>& rows, std::size_t first, std::size_t last) {
  Eigen::Matrix<double, 6, 6> n = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t i = first; i < last; ++i) {
    n += rows[i].a.transpose() * rows[i].a;
    b += rows[i].a.transpose() * rows[i].y;
  }
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(n);
  Fit f;
  f.x = ldlt.solve(b);
  f.ok = ldlt.info() == Eigen::Success && ldlt.isPositive() && f.x.allFinite() && n.diagonal().minCoeff() > 0.0;
  return f;
}

constexpr std::size_t kBatches = 10;

}  // namespace

LeverArmEstimate estimateLeverArm(const std::vector<hal::ImuSample>& imu, const std::vector<ReferencePose>& ref,
                                  const LeverArmOptions& o) {
  LeverArmEstimate e;
  const auto m = static_cast<std::size_t>(std::max(1, o.stencil_frames));
  std::vector<Row> rows;
  rows.reserve(ref.size());
  std::size_t lo = 0;
  for (std::size_t k = 2 * m; k + 2 * m < ref.size(); ++k) {
    if (!evenAround(ref, k, 2 * m)) continue;
    const double span_s = static_cast<double>(ref[k + m].t_us - ref[k].t_us) * 1e-6;
    Eigen::Vector3d f_b;
    if (!imuForceAt(imu, lo, ref[k].t_us, ref[k + m].t_us - ref[k].t_us, f_b)) continue;
    const Eigen::Vector3d a_n = (ref[k + m].p_n_m - 2.0 * ref[k].p_n_m + ref[k - m].p_n_m) / (span_s * span_s);
    const Eigen::Vector3d f_ref_n = a_n + Eigen::Vector3d(0.0, 0.0, o.gravity_mps2);  // ENU: g_n = (0, 0, −g)
    const Eigen::Vector3d w = bodyRate(ref[k - m], ref[k + m]);
    const Eigen::Vector3d w_dot =
        (bodyRate(ref[k], ref[k + 2 * m]) - bodyRate(ref[k - 2 * m], ref[k])) / (2.0 * span_s);
    Row r;
    r.a.leftCols<3>() = skew(w_dot) + skew(w) * skew(w);
    r.a.rightCols<3>() = Eigen::Matrix3d::Identity();
    r.y = f_b - ref[k].q_nb.toRotationMatrix().transpose() * f_ref_n;
    if (r.a.allFinite() && r.y.allFinite()) rows.push_back(r);
  }
  e.frames = rows.size();
  if (rows.size() < o.min_frames) {
    e.why = fmt::format("{} usable reference frames overlap the IMU, {} needed", rows.size(), o.min_frames);
    return e;
  }
  const Fit all = fit(rows, 0, rows.size());
  const Eigen::Matrix<double, 6, 1>& x = all.x;
  Eigen::Vector3d mean_y = Eigen::Vector3d::Zero();
  for (const Row& r : rows) mean_y += r.y;
  mean_y /= static_cast<double>(rows.size());
  double ss0 = 0.0, ss1 = 0.0;
  for (const Row& r : rows) {
    ss0 += (r.y - mean_y).squaredNorm();
    ss1 += (r.y - r.a * x).squaredNorm();
  }
  e.rms_without_mps2 = std::sqrt(ss0 / static_cast<double>(3 * rows.size()));
  e.rms_with_mps2 = std::sqrt(ss1 / static_cast<double>(3 * rows.size()));
  // The standard error from batch means: the lever arm fitted on each of kBatches consecutive stretches of the
  // walk; their scatter over √kBatches. It sees the residuals' correlation and what the model leaves out.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sum2 = Eigen::Vector3d::Zero();
  bool batches_ok = true;
  for (std::size_t i = 0; i < kBatches; ++i) {
    const Fit f = fit(rows, i * rows.size() / kBatches, (i + 1) * rows.size() / kBatches);
    batches_ok = batches_ok && f.ok;
    sum += f.x.head<3>();
    sum2 += f.x.head<3>().cwiseProduct(f.x.head<3>());
  }
  const double nb = static_cast<double>(kBatches);
  const Eigen::Vector3d var = (sum2 - sum.cwiseProduct(sum) / nb) / (nb - 1.0);
  e.std_error_m = (var.cwiseMax(0.0) / nb).cwiseSqrt();
  e.reference_from_imu_b_m = -x.head<3>();
  e.accel_bias_b_mps2 = x.tail<3>();
  if (!all.ok || !batches_ok || !e.std_error_m.allFinite()) {
    e.why = "the fit is singular: the walk does not rotate enough to observe a lever arm";
    return e;
  }
  if (e.std_error_m.maxCoeff() > o.max_std_error_m) {
    e.why = fmt::format("its standard error reaches {:.1f} cm (at most {:.1f} accepted): the walk rotates too little",
                        e.std_error_m.maxCoeff() * 100.0, o.max_std_error_m * 100.0);
    return e;
  }
  e.ok = true;
  return e;
}

}  // namespace irbnav::tools
