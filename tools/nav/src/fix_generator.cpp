#include "irbnav/tools/fix_generator.hpp"

#include <algorithm>
#include <cmath>

#include "irbnav/core/sensor_error_model.hpp"

namespace irbnav::tools {

namespace {

void makeOutlier(hal::AbsoluteFix& f, const FixPlan& plan, core::Pcg32& rng) {
  const double heading = 2.0 * M_PI * rng.uniform();
  f.p_n_m[0] += plan.outlier_pos_m * std::cos(heading);
  f.p_n_m[1] += plan.outlier_pos_m * std::sin(heading);
  if (f.has_attitude && plan.outlier_att_deg > 0.0) {
    Eigen::Vector3d axis(rng.gaussian(), rng.gaussian(), rng.gaussian());
    if (axis.norm() == 0.0) axis = Eigen::Vector3d::UnitZ();
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(plan.outlier_att_deg * M_PI / 180.0, axis.normalized()));
    Eigen::Quaterniond q = Eigen::Quaterniond(f.q_nb[0], f.q_nb[1], f.q_nb[2], f.q_nb[3]) * turn;
    q.normalize();
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    f.q_nb = {q.w(), q.x(), q.y(), q.z()};
  }
}

}  // namespace

std::vector<hal::AbsoluteFix> generateFixes(const std::vector<ReferencePose>& reference, const FixPlan& plan) {
  std::vector<hal::AbsoluteFix> out;
  if (reference.size() < 2 || plan.interval_s <= 0.0) return out;
  core::Pcg32 rng(plan.seed, 0x1eb5u);
  core::Pcg32 outliers(plan.seed, 0x0d1eu);
  const hal::TimeUs t0 = reference.front().t_us + hal::secondsToDuration(plan.first_s);
  const hal::DurationUs step = hal::secondsToDuration(plan.interval_s);
  std::size_t hint = 0;
  for (hal::TimeUs t = t0; t <= reference.back().t_us; t += step) {
    ReferencePose ref;
    if (!interpolateReference(reference, t, ref, &hint)) continue;
    hal::AbsoluteFix f;
    f.t_meas_us = t;
    const double jitter = plan.jitter_s > 0.0 ? plan.jitter_s * (2.0 * rng.uniform() - 1.0) : 0.0;
    f.t_rx_us = t + std::max<hal::DurationUs>(0, hal::secondsToDuration(plan.latency_s + jitter));
    for (int i = 0; i < 3; ++i) {
      const double noise = plan.sigma_pos_m > 0.0 ? plan.sigma_pos_m * rng.gaussian() : 0.0;
      f.p_n_m[static_cast<std::size_t>(i)] = ref.p_n_m(i) + noise;
    }
    f.sigma_pos_m = plan.sigma_pos_m * plan.stated_scale;
    f.has_attitude = plan.attitude;
    if (plan.attitude) {
      Eigen::Quaterniond q = ref.q_nb;
      if (plan.sigma_att_rad > 0.0) {
        const Eigen::Vector3d dtheta(plan.sigma_att_rad * rng.gaussian(), plan.sigma_att_rad * rng.gaussian(),
                                     plan.sigma_att_rad * rng.gaussian());
        const double angle = dtheta.norm();
        if (angle > 0.0) q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, dtheta / angle))).normalized();
      }
      if (q.w() < 0.0) q.coeffs() = -q.coeffs();
      f.q_nb = {q.w(), q.x(), q.y(), q.z()};
      f.sigma_att_rad = plan.sigma_att_rad * plan.stated_scale;
    }
    if (plan.outlier_fraction > 0.0 && outliers.uniform() < plan.outlier_fraction) makeOutlier(f, plan, outliers);
    f.sequence = static_cast<std::uint32_t>(out.size());
    out.push_back(f);
  }
  return out;
}

}  // namespace irbnav::tools
