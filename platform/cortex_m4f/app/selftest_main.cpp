// The Cortex-M4F self-test image: runs the float strapdown on closed-form synthetic motion, the paper's
// navigator, the fix link's HMAC and framing (fix_link_check.hpp), and the firmware's own composition
// (rig_navigators.hpp: the error-state filter beside the paper's navigator on one sample history, sized for
// a 7 s horizon) on the target's own FPU, and reports
// through semihosting. It also measures the stack's peak (painted before the checks) against the
// firmware's stack reserve. qemu-system-arm's exit code is main's return value: the number of failed
// checks. The strapdown bounds are those of the host tests (test/unit/core/strapdown_test.cpp), float.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "irbnav/core/fix_history.hpp"
#include "irbnav/core/fix_queue.hpp"
#include "irbnav/core/nav_loop.hpp"
#include "irbnav/core/navigator.hpp"
#include "irbnav/core/sample_history.hpp"
#include "irbnav/core/sensor_error_model.hpp"
#include "irbnav/core/so3.hpp"
#include "irbnav/core/strapdown_check.hpp"
#include "fix_link_check.hpp"
#include "rig_navigators.hpp"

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

// The firmware's composition, twice: fed on time, and 5 s / 1.5 s late in turn (fixes overtake each other,
// and the 5 s ones need the whole 7 s horizon), with IRB-like fixes (0.3 m, 1°). Both navigators of the
// late rig must end bit for bit where the on-time rig's do, the filter never start over for want of a
// checkpoint, and the filter's estimate be close to the truth.
// The synthetic gyro drift (0.027 rad/s) is far beyond a GX3-35's: the filter's initial gyro-bias σ is
// widened to it, as in the host tests (test/unit/core/filter_navigator_test.cpp, walkConfig).
irbnav::core::FilterNavigatorConfig rigFilterConfig() {
  irbnav::core::FilterNavigatorConfig c;
  c.filter.init_sigma_gyro_bias_radps = 0.05;
  return c;
}
irbnav::platform::cortex_m4f::RigNavigators g_rig_on_time(irbnav::core::NavigatorConfig{}, rigFilterConfig(),
                                                          irbnav::core::NavLoopConfig{10'000, 10'000, 1'000, 4});
irbnav::platform::cortex_m4f::RigNavigators g_rig_late(irbnav::core::NavigatorConfig{}, rigFilterConfig(),
                                                       irbnav::core::NavLoopConfig{10'000, 10'000, 1'000, 4});

template <typename S>
bool sameState(const irbnav::core::NavState<S>& a, const irbnav::core::NavState<S>& b) {
  return a.t_us == b.t_us && a.p_n_m == b.p_n_m && a.v_n_mps == b.v_n_mps && a.q_nb.coeffs() == b.q_nb.coeffs();
}

// The walk, the fixes and their delivery, outside the measured stack frames.
constexpr int kRigFixes = 24;  // captured at 0.5, 1.5, ... 23.5 s; the run goes to 30 s
constexpr std::int64_t kRigSamples = 3000;
irbnav::hal::AbsoluteFix g_rig_fixes[kRigFixes];
bool g_pushed_on[kRigFixes] = {};
bool g_pushed_late[kRigFixes] = {};
double g_rig_err_sum2 = 0.0;      // the late rig's filter
double g_rig_nav_err_sum2 = 0.0;  // the late rig's paper navigator
double g_rig_on_err_sum2 = 0.0;   // the on-time rig's filter
int g_rig_err_n = 0;

void makeRigFixes(const SyntheticMotion& m) {
  irbnav::core::Pcg32 rng(11);
  for (int i = 0; i < kRigFixes; ++i) {
    const irbnav::hal::TimeUs tc = 500'000 + 1'000'000 * i;
    const irbnav::core::MotionTruth tr = m.at(irbnav::hal::durationToSeconds(tc), irbnav::core::kStandardGravityMps2);
    irbnav::hal::AbsoluteFix& f = g_rig_fixes[i];
    f.t_meas_us = tc;
    f.p_n_m = {tr.p_n_m.x() + 0.3 * rng.gaussian(), tr.p_n_m.y() + 0.3 * rng.gaussian(),
               tr.p_n_m.z() + 0.3 * rng.gaussian()};
    const Eigen::Vector3d e(rng.gaussian(), rng.gaussian(), rng.gaussian());
    const Eigen::Quaterniond q = irbnav::core::expQuat<double>(e * 0.01745) * tr.q_nb;
    f.q_nb = {q.w(), q.x(), q.y(), q.z()};
    f.has_attitude = true;
    f.sigma_pos_m = 0.3;
    f.sigma_att_rad = 0.01745;
    f.sequence = static_cast<std::uint32_t>(i);
  }
}

/// One sample through both rigs, as the firmware's loop does it (measured for the stack).
__attribute__((noinline)) void rigStep(const irbnav::hal::ImuSample& s) {
  g_rig_on_time.onImu(s);
  g_rig_late.onImu(s);
  for (int i = 0; i < kRigFixes; ++i) {
    const irbnav::hal::DurationUs latency = i % 2 == 0 ? 5'000'000 : 1'500'000;
    irbnav::hal::AbsoluteFix f = g_rig_fixes[i];
    if (!g_pushed_on[i] && f.t_meas_us <= s.t_meas_us) {
      f.t_rx_us = f.t_meas_us;
      g_rig_on_time.pushFix(f);
      g_pushed_on[i] = true;
    }
    if (!g_pushed_late[i] && f.t_meas_us + latency <= s.t_meas_us) {
      f.t_rx_us = f.t_meas_us + latency;
      g_rig_late.pushFix(f);
      g_pushed_late[i] = true;
    }
  }
  g_rig_on_time.step(s.t_meas_us);
  g_rig_late.step(s.t_meas_us);
}

void runRigs() {
  const SyntheticMotion m = SyntheticMotion::handheldWalk();
  const SyntheticImu imu(m, 10'000, ImuKind::kRate, irbnav::core::kStandardGravityMps2);
  const float bias[3] = {0.05f, -0.03f, 0.08f};
  const float drift[3] = {0.01f, -0.02f, 0.015f};
  makeRigFixes(m);
  for (std::int64_t k = 0; k <= kRigSamples; ++k) {
    irbnav::hal::ImuSample s = imu.sample(k);
    for (unsigned i = 0; i < 3; ++i) {
      s.f_b_mps2[i] += bias[i];
      s.omega_b_radps[i] += drift[i];
    }
    rigStep(s);
    if (k >= 1500 && k <= 2400 && k % 10 == 0 && g_rig_late.filter().output().position_valid) {
      // The real-time error, horizontal, from 15 s (the drift learnt) to 24 s (the last fix's capture).
      const irbnav::core::MotionTruth tr = m.at(irbnav::hal::durationToSeconds(s.t_meas_us),
                                                irbnav::core::kStandardGravityMps2);
      const auto err2 = [&tr](const irbnav::core::NavOutput<float>& o) {
        return (o.state.p_n_m.cast<double>() - tr.p_n_m).head<2>().squaredNorm();
      };
      g_rig_err_sum2 += err2(g_rig_late.filter().output());
      g_rig_nav_err_sum2 += err2(g_rig_late.navigator().output());
      g_rig_on_err_sum2 += err2(g_rig_on_time.filter().output());
      ++g_rig_err_n;
    }
  }
}

// Measured 0.84 m on qemu (float; 0.46 m on time); the paper's navigator on the same late fixes: 4.1 m.
constexpr double kRigRmsBoundM = 1.2;

void checkRig() {
  using irbnav::platform::cortex_m4f::RigNavigators;
  const auto& fa = g_rig_on_time.filter();
  const auto& fb = g_rig_late.filter();
  const auto& na = g_rig_on_time.navigator();
  const auto& nb = g_rig_late.navigator();
  const bool filter_same = sameState(fa.output().state, fb.output().state) &&
                           fa.filter().covariance() == fb.filter().covariance();
  const bool nav_same = sameState(na.output().state, nb.output().state);
  const auto rms = [](double sum2) { return g_rig_err_n > 0 ? std::sqrt(sum2 / g_rig_err_n) : 1e9; };
  const double rms_m = rms(g_rig_err_sum2);
  const double nav_rms_m = rms(g_rig_nav_err_sum2);
  const double on_rms_m = rms(g_rig_on_err_sum2);
  const auto& d = fb.diagnostics();
  const bool ok = filter_same && nav_same && !g_rig_late.busy() && d.fixes_applied == kRigFixes &&
                  nb.diagnostics().fixes_applied == kRigFixes && d.fixes_out_of_order > 0 &&
                  d.filter_restarts == 0 && nb.diagnostics().windows_truncated == 0 && g_rig_err_n > 80 &&
                  rms_m < kRigRmsBoundM && rms_m < nav_rms_m && on_rms_m < rms_m &&
                  g_rig_late.feed().diagnostics().imu_recorded == static_cast<std::uint64_t>(kRigSamples + 1);
  (ok ? g_passed : g_failed) += 1;
  std::printf("%s rig (filter + navigator, one history): 5 s / 1.5 s late fixes %s (filter) and %s (navigator) the "
              "on-time states; %u fixes, %u out of order, %u filter restarts, %u windows truncated; real-time 2D rms "
              "from 15 to 24 s: filter %ld mm (bound %ld; on time %ld), paper's navigator %ld mm\n",
              ok ? "ok  " : "FAIL", filter_same ? "give bit for bit" : "DIFFER FROM",
              nav_same ? "give bit for bit" : "DIFFER FROM", static_cast<unsigned>(d.fixes_applied),
              static_cast<unsigned>(d.fixes_out_of_order), static_cast<unsigned>(d.filter_restarts),
              static_cast<unsigned>(nb.diagnostics().windows_truncated), micro(rms_m) / 1000,
              micro(kRigRmsBoundM) / 1000, micro(on_rms_m) / 1000, micro(nav_rms_m) / 1000);
  std::printf("     rig memory: samples %u B (%u), checkpoints %u B (%u), fixes %u B, queues %u B, whole %u B; "
              "worst replay %lu filter steps, %lu navigator steps\n",
              static_cast<unsigned>(RigNavigators::kSampleBytes), static_cast<unsigned>(RigNavigators::Sizing::kSamples),
              static_cast<unsigned>(RigNavigators::kCheckpointBytes),
              static_cast<unsigned>(RigNavigators::Sizing::kCheckpoints), static_cast<unsigned>(RigNavigators::kFixBytes),
              static_cast<unsigned>(RigNavigators::kQueueBytes), static_cast<unsigned>(sizeof(RigNavigators)),
              static_cast<unsigned long>(d.replay_steps_max),
              static_cast<unsigned long>(nb.diagnostics().replay_steps_max));
}

// Stack measurement: the words below main's frame are painted with a pattern before the checks; the
// lowest word that changed is the stack's peak. The window ends well above newlib's semihosting heap
// (which grows up from the end of .bss).
extern "C" std::uint32_t __StackTop;
constexpr std::uint32_t kPaint = 0xC0FFEE11u;
constexpr std::uint32_t kPaintWindowBytes = 64 * 1024;

std::uint32_t* paintBottom() {
  return reinterpret_cast<std::uint32_t*>(reinterpret_cast<std::uintptr_t>(&__StackTop) - kPaintWindowBytes);
}

__attribute__((noinline)) void paintStack() {
  std::uint32_t* const sp = static_cast<std::uint32_t*>(__builtin_frame_address(0));
  for (volatile std::uint32_t* p = paintBottom(); p < sp - 64; ++p) *p = kPaint;
}

std::uint32_t stackPeakBytes() {
  const volatile std::uint32_t* p = paintBottom();
  while (*p == kPaint) ++p;
  return static_cast<std::uint32_t>(reinterpret_cast<std::uintptr_t>(&__StackTop) - reinterpret_cast<std::uintptr_t>(p));
}

std::uint32_t g_stack_peak = 0;
const char* g_stack_peak_check = "";

/// Runs one check with the stack painted before it, and keeps the deepest, counted from the frame of
/// this function (what the check itself uses, not main's).
template <typename Check>
__attribute__((noinline)) void measured(const char* name, Check&& check) {
  paintStack();
  check();
  const auto base = reinterpret_cast<std::uintptr_t>(__builtin_frame_address(0));
  const std::uint32_t peak = stackPeakBytes() - static_cast<std::uint32_t>(
                                                    reinterpret_cast<std::uintptr_t>(&__StackTop) - base);
  if (peak > g_stack_peak) {
    g_stack_peak = peak;
    g_stack_peak_check = name;
  }
}

/// The firmware's loop runs the composition from main's small frame; besides the composition's own
/// measured peak the reserve must hold main's frame, the driver's poll and an exception frame (with the
/// FPU's registers, 104 B): kOtherStackBytes bounds those.
constexpr std::uint32_t kOtherStackBytes = 1024;

void checkStack(std::uint32_t rig_peak) {
  const bool ok = rig_peak + kOtherStackBytes <= IRBNAV_M4_STACK_RESERVE;
  (ok ? g_passed : g_failed) += 1;
  std::printf("%s stack: the firmware's composition (filter + navigator, late fixes) peaks at %lu B; + %lu B for "
              "main, the driver and an exception frame, within the firmware's reserve of %lu B (deepest check "
              "of this self-test: \"%s\", %lu B)\n",
              ok ? "ok  " : "FAIL", static_cast<unsigned long>(rig_peak), static_cast<unsigned long>(kOtherStackBytes),
              static_cast<unsigned long>(IRBNAV_M4_STACK_RESERVE), g_stack_peak_check,
              static_cast<unsigned long>(g_stack_peak));
}

}  // namespace

int main() {
  std::printf("irbnav Cortex-M4F self-test: float strapdown, 100 Hz synthetic IMU\n");
  measured("stationary", [] {
    check("stationary 60 s", SyntheticMotion::stationary(0.7, -0.35, 0.52, Eigen::Vector3d(3, -2, 1)),
          ImuKind::kRate, 60.0, 1e-2, 1e-5);
  });
  measured("yaw rate", [] { check("yaw rate 60 s", SyntheticMotion::constantYawRate(0.5), ImuKind::kRate, 60.0, 1e-3, 1e-4); });
  measured("circle", [] { check("circle lap", SyntheticMotion::circle(5.0, 1.0), ImuKind::kRate, 10.0 * kPi, 2e-3, 1e-3); });
  measured("coning", [] { check("coning 60 s", SyntheticMotion::coning(0.1, 2.0 * kPi), ImuKind::kRate, 60.0, 1.5, 3e-3); });
  measured("walk rates", [] {
    check("walk 60 s rates", SyntheticMotion::handheldWalk(), ImuKind::kRate, 60.0, 0.06, 3e-5);
  });
  measured("walk increments", [] {
    check("walk 60 s increments", SyntheticMotion::handheldWalk(), ImuKind::kIncrement, 60.0, 0.06, 3e-5);
  });
  measured("navigator", [] { checkNavigator(); });
  measured("fix link", [] { (irbnav::platform::cortex_m4f::checkFixLinkOnTarget() ? g_passed : g_failed) += 1; });
  const std::uint32_t before_rig = g_stack_peak;
  const char* const before_rig_check = g_stack_peak_check;
  g_stack_peak = 0;
  measured("rig", [] { runRigs(); });
  const std::uint32_t rig_peak = g_stack_peak;
  if (before_rig > g_stack_peak) {
    g_stack_peak = before_rig;
    g_stack_peak_check = before_rig_check;
  }
  checkRig();
  checkStack(rig_peak);
  std::printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed;
}
