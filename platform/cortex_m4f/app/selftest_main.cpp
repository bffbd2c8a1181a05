// The Cortex-M4F self-test image: runs the float strapdown on closed-form synthetic motion, on the target's
// own FPU, and reports through semihosting. qemu-system-arm's exit code is main's return value: the number
// of failed checks. The bounds are those of the host tests (test/unit/core/strapdown_test.cpp), float.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/fix_queue.hpp"
#include "irbnav/core/nav_loop.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/strapdown_check.hpp"

extern "C" void initialise_monitor_handles(void);
extern "C" void irbnavBoardEarlyInit(void) { initialise_monitor_handles(); }
extern "C" void irbnavBoardExit(int code) { std::exit(code); }

namespace {

using irbnav::core::StrapdownErrors;
using irbnav::core::SyntheticImu;
using irbnav::core::SyntheticMotion;
using irbnav::hal::ImuKind;

constexpr double kPi = 3.14159265358979323846;
int g_passed = 0;
int g_failed = 0;

// newlib-nano's printf has no %f (and its float printing allocates): print micro-units as integers.
long micro(double x) { return static_cast<long>(x * 1e6 + 0.5); }

void check(const char* name, const SyntheticMotion& m, ImuKind kind, double duration_s, double pos_bound_m,
           double att_bound_rad) {
  const SyntheticImu imu(m, 10'000, kind, irbnav::core::kStandardGravityMps2);
  const StrapdownErrors e = irbnav::core::runStrapdownCheck<float>(imu, duration_s, irbnav::core::StrapdownConfig{});
  const bool ok = e.rejected == 0 && e.pos_max_m < pos_bound_m && e.att_max_rad < att_bound_rad;
  (ok ? g_passed : g_failed) += 1;
  std::printf("%s %s: %ld steps, pos max %ld um (bound %ld), att max %ld urad (bound %ld)\n", ok ? "ok  " : "FAIL",
              name, static_cast<long>(e.steps), micro(e.pos_max_m), micro(pos_bound_m), micro(e.att_max_rad),
              micro(att_bound_rad));
}

// One navigator fed on time and one fed 0.7-2.5 s late with overtaking fixes, on the same biased samples:
// their final states must be bitwise equal on the target too, and the estimates close to the truth.
struct NavBench {
  irbnav::core::SampleHistory<float, 1024> samples;
  irbnav::core::FixHistory<float, 16> fixes;
  irbnav::core::FixQueue<8> queue;
  irbnav::core::Navigator<float> nav{irbnav::core::NavigatorConfig{}, samples, fixes};
  irbnav::core::NavLoop<float> loop{nav, queue, irbnav::core::NavLoopConfig{}};
};
NavBench g_on_time;
NavBench g_late;

void checkNavigator() {
  const SyntheticMotion m = SyntheticMotion::handheldWalk();
  const SyntheticImu imu(m, 10'000, ImuKind::kRate, irbnav::core::kStandardGravityMps2);
  const float bias[3] = {0.05f, -0.03f, 0.08f};
  const float drift[3] = {0.01f, -0.02f, 0.015f};
  constexpr int kFixes = 10;  // captured at 0.5, 1.5, ... 9.5 s
  irbnav::hal::AbsoluteFix fixes[kFixes];
  for (int i = 0; i < kFixes; ++i) {
    const irbnav::hal::TimeUs tc = 500'000 + 1'000'000 * i;
    const irbnav::core::MotionTruth tr = m.at(irbnav::hal::durationToSeconds(tc), irbnav::core::kStandardGravityMps2);
    fixes[i].t_meas_us = tc;
    fixes[i].p_n_m = {tr.p_n_m.x(), tr.p_n_m.y(), tr.p_n_m.z()};
    fixes[i].q_nb = {tr.q_nb.w(), tr.q_nb.x(), tr.q_nb.y(), tr.q_nb.z()};
    fixes[i].has_attitude = true;
  }
  g_on_time.queue.setHorizon(8 * irbnav::hal::kUsPerS);
  g_late.queue.setHorizon(8 * irbnav::hal::kUsPerS);
  bool pushed_on[kFixes] = {};
  bool pushed_late[kFixes] = {};
  for (std::int64_t k = 0; k <= 1200; ++k) {
    irbnav::hal::ImuSample s = imu.sample(k);
    for (unsigned i = 0; i < 3; ++i) {
      s.f_b_mps2[i] += bias[i];
      s.omega_b_radps[i] += drift[i];
    }
    g_on_time.nav.onImu(s);
    g_late.nav.onImu(s);
    for (int i = 0; i < kFixes; ++i) {
      const irbnav::hal::DurationUs latency = i % 2 == 0 ? 2'500'000 : 700'000;
      irbnav::hal::AbsoluteFix f = fixes[i];
      if (!pushed_on[i] && f.t_meas_us <= s.t_meas_us) {
        f.t_rx_us = f.t_meas_us;
        g_on_time.queue.push(f);
        pushed_on[i] = true;
      }
      if (!pushed_late[i] && f.t_meas_us + latency <= s.t_meas_us) {
        f.t_rx_us = f.t_meas_us + latency;
        g_late.queue.push(f);
        pushed_late[i] = true;
      }
    }
    g_on_time.loop.step(s.t_meas_us);
    g_late.loop.step(s.t_meas_us);
  }
  const auto& a = g_on_time.nav.output().state;
  const auto& b = g_late.nav.output().state;
  const bool identical = a.t_us == b.t_us && a.p_n_m == b.p_n_m && a.v_n_mps == b.v_n_mps &&
                         a.q_nb.coeffs() == b.q_nb.coeffs();
  const auto& c = g_on_time.nav.output().corrections;
  const double bias_err = (c.accel_bias_b_mps2 - Eigen::Vector3f(bias[0], bias[1], bias[2])).cast<double>().norm();
  const double drift_err = (c.gyro_drift_b_radps - Eigen::Vector3f(drift[0], drift[1], drift[2])).cast<double>().norm();
  const bool ok = identical && g_late.nav.diagnostics().fixes_applied == kFixes &&
                  g_late.nav.diagnostics().fixes_out_of_order > 0 && bias_err < 2e-3 && drift_err < 2e-4;
  (ok ? g_passed : g_failed) += 1;
  std::printf("%s navigator: late and out-of-order fixes %s the on-time state; %u fixes, %u out of order; "
              "bias err %ld um/s2, drift err %ld urad/s\n",
              ok ? "ok  " : "FAIL", identical ? "give bit for bit" : "DIFFER FROM",
              static_cast<unsigned>(g_late.nav.diagnostics().fixes_applied),
              static_cast<unsigned>(g_late.nav.diagnostics().fixes_out_of_order), micro(bias_err), micro(drift_err));
}

}  // namespace

int main() {
  std::printf("irbnav Cortex-M4F self-test: float strapdown, 100 Hz synthetic IMU\n");
  check("stationary 60 s", SyntheticMotion::stationary(0.7, -0.35, 0.52, Eigen::Vector3d(3, -2, 1)), ImuKind::kRate,
        60.0, 1e-2, 1e-5);
  check("yaw rate 60 s", SyntheticMotion::constantYawRate(0.5), ImuKind::kRate, 60.0, 1e-3, 1e-4);
  check("circle lap", SyntheticMotion::circle(5.0, 1.0), ImuKind::kRate, 10.0 * kPi, 2e-3, 1e-3);
  check("coning 60 s", SyntheticMotion::coning(0.1, 2.0 * kPi), ImuKind::kRate, 60.0, 1.5, 3e-3);
  check("walk 60 s rates", SyntheticMotion::handheldWalk(), ImuKind::kRate, 60.0, 0.06, 3e-5);
  check("walk 60 s increments", SyntheticMotion::handheldWalk(), ImuKind::kIncrement, 60.0, 0.06, 3e-5);
  checkNavigator();
  std::printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed;
}
