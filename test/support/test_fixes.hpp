#pragma once
// A plausible IRB fix for the tests of the fix doors (the queue, the plausibility contract): position, attitude
// and sigmas well inside every limit of hal/plausibility.hpp; a test changes the one field it is about.
#include "irbnav/hal/absolute_fix.hpp"

namespace irbnav::test {

inline hal::AbsoluteFix plausibleFix(hal::TimeUs t_capture_us, hal::DurationUs latency_us = 1'000'000) {
  hal::AbsoluteFix f;
  f.t_meas_us = t_capture_us;
  f.t_rx_us = t_capture_us + latency_us;
  f.p_n_m = {1.0, 2.0, 0.5};
  f.has_attitude = true;
  f.q_nb = {1.0, 0.0, 0.0, 0.0};
  f.sigma_pos_m = 0.3;
  f.sigma_att_rad = 0.02;
  return f;
}

}  // namespace irbnav::test
