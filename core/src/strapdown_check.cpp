#include "irbnav/core/strapdown_check.hpp"

#include <algorithm>
#include <cmath>

#include "irbnav/core/gravity.hpp"
#include "irbnav/core/so3.hpp"

namespace irbnav::core {

template <typename S>
StrapdownErrors runStrapdownCheck(const SyntheticImu& imu, double duration_s, const StrapdownConfig& config) {
  StrapdownErrors err;
  const MotionTruth t0 = imu.truth(0);
  NavState<S> s0;
  s0.t_us = imu.timeOf(0);
  s0.q_nb = t0.q_nb.cast<S>();
  s0.v_n_mps = t0.v_n_mps.cast<S>();
  s0.p_n_m = t0.p_n_m.cast<S>();
  Strapdown<S> sd(config);
  sd.reset(s0);
  const auto n = static_cast<std::int64_t>(std::llround(duration_s * 1e6 / static_cast<double>(imu.periodUs())));
  const std::int64_t first = imu.kind() == hal::ImuKind::kRate ? 0 : 1;
  for (std::int64_t k = first; k <= n; ++k) {
    const hal::Status st = sd.step(imu.sample(k));
    if (st != hal::Status::kOk && st != hal::Status::kPrimed) ++err.rejected;
    if (st == hal::Status::kOk) ++err.steps;
    const MotionTruth tr = imu.truth(k);
    const NavState<S>& s = sd.state();
    err.pos_final_m = (s.p_n_m.template cast<double>() - tr.p_n_m).norm();
    err.vel_final_mps = (s.v_n_mps.template cast<double>() - tr.v_n_mps).norm();
    err.att_final_rad = angleBetween<double>(tr.q_nb, s.q_nb.template cast<double>());
    err.pos_max_m = std::max(err.pos_max_m, err.pos_final_m);
    err.vel_max_mps = std::max(err.vel_max_mps, err.vel_final_mps);
    err.att_max_rad = std::max(err.att_max_rad, err.att_final_rad);
  }
  return err;
}

template StrapdownErrors runStrapdownCheck<float>(const SyntheticImu&, double, const StrapdownConfig&);
template StrapdownErrors runStrapdownCheck<double>(const SyntheticImu&, double, const StrapdownConfig&);

}  // namespace irbnav::core
