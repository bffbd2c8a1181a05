// The Cortex-M4F self-test image: runs the float strapdown on closed-form synthetic motion, on the target's
// own FPU, and reports through semihosting. qemu-system-arm's exit code is main's return value: the number
// of failed checks. The bounds are those of the host tests (test/unit/core/strapdown_test.cpp), float.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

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
  std::printf("%d passed, %d failed\n", g_passed, g_failed);
  return g_failed;
}
